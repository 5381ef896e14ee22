// Log -> JSON Lines (jsonl.h). Field names and order are the schema of docs/log-format.md: those of
// the record layouts (record_codec.h), the type and the time first.
#include <type_traits>

#include "cramq/log/format.h"
#include "cramq/log/jsonl.h"
#include "record_codec.h"

namespace cramq::log {
namespace {

using Json = nlohmann::ordered_json;

Json term_or_null(const Reader& reader, TermId id) {
  if (id == kNoTerm) return Json();
  return term_to_json(reader.term(id));
}

// The JSON Lines side of record_codec.h's layouts: writes each field under the name its layout gives
// it, ids resolved through the reader's tables. A field named nullptr is the value itself (a list
// element).
class JsonEncoder {
 public:
  JsonEncoder(Json& j, const Reader& reader) : j_(j), reader_(reader) {}

  void id(const char* name, std::uint64_t v) { set(name, v); }
  void id_or_none(const char* name, std::uint64_t v) { set(name, v); }
  void symbol(const char* name, SymbolId v) { set(name, std::string(reader_.symbol(v))); }
  void term(const char* name, TermId v) { set(name, term_or_null(reader_, v)); }
  void term_or_none(const char* name, TermId v) { set(name, term_or_null(reader_, v)); }
  void status(const char* name, TaskStatus v) { set(name, task_status_name(v)); }
  void outcome(const char* name, TaskStatus v) { set(name, task_status_name(v)); }
  void designator_type(const char* name, DesignatorType v) { set(name, designator_type_name(v)); }
  void flag(const char* name, bool v) { set(name, v); }
  template <typename Items, typename F>
  void list(const char* name, const Items& items, F item) {
    Json array = Json::array();
    for (const auto& x : items) {
      Json element;
      JsonEncoder sub(element, reader_);
      item(sub, x);
      array.push_back(std::move(element));
    }
    set(name, std::move(array));
  }
  void pose_residuals(const char* name, SymbolId, const Pose& pose) {
    // The same encoding as a pose term's components.
    set(name, term_to_json(Term::pose(pose))["pose"]);
  }
  void text(const char* name, const std::string& v) { set(name, v); }

 private:
  void set(const char* name, Json value) {
    if (name == nullptr) {
      j_ = std::move(value);
    } else {
      j_[name] = std::move(value);
    }
  }

  Json& j_;
  const Reader& reader_;
};

}  // namespace

Json header_to_json(const EpisodeHeader& header) {
  Json j;
  j["type"] = "header";
  j["format"] = std::to_string(header.format_major) + "." + std::to_string(header.format_minor);
  j["uuid"] = uuid_to_string(header.uuid);
  j["wall_clock_start_ns"] = header.wall_clock_start_ns;
  Json meta = Json::parse(header.metadata_json, nullptr, /*allow_exceptions=*/false);
  if (meta.is_discarded()) meta = Json{{"unparsed", header.metadata_json}};
  j["metadata"] = std::move(meta);
  return j;
}

Json event_to_json(const Reader& reader, const Record& record) {
  Json j;
  std::visit(
      [&](const auto& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (detail::kIsEvent<T>) {
          j["type"] = record_type_name(record);
          j["t"] = r.t;
          JsonEncoder io(j, reader);
          detail::Layout<T>::fields(io, r);
        }
      },
      record);
  return j;
}

Result<DumpStats> dump_jsonl(Reader& reader, std::ostream& out) {
  DumpStats stats;
  // Invalid UTF-8 in a symbol or string is replaced (U+FFFD) rather than failing the whole dump.
  auto line = [&](const Json& j) {
    out << j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << '\n';
    ++stats.lines;
  };
  line(header_to_json(reader.header()));
  Record record;
  for (;;) {
    auto more = reader.next(record);
    if (!more.is_ok()) return more.status();
    if (!*more) break;
    Json j = event_to_json(reader, record);
    if (!j.is_null()) line(j);
    if (!out) return Status::io_error("dump: cannot write output");
  }
  out.flush();
  if (!out) return Status::io_error("dump: cannot write output");
  return stats;
}

}  // namespace cramq::log
