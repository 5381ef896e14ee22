// Log -> JSON Lines (jsonl.h). Field names and order are the schema of docs/log-format.md.
#include <type_traits>

#include "cramq/log/format.h"
#include "cramq/log/jsonl.h"

namespace cramq::log {
namespace {

using Json = nlohmann::ordered_json;

Json term_or_null(const Reader& reader, TermId id) {
  if (id == kNoTerm) return Json();
  return term_to_json(reader.term(id));
}

Json pose_array(const Pose& p) {
  // The same encoding as a pose term's components.
  Json t = term_to_json(Term::pose(p));
  return t["pose"];
}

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
        if constexpr (std::is_same_v<T, SymbolDef> || std::is_same_v<T, TermDef>) {
          return;
        } else {
          j["type"] = record_type_name(record);
          j["t"] = r.t;
          auto sym = [&](SymbolId id) { return std::string(reader.symbol(id)); };
          if constexpr (std::is_same_v<T, TaskBegin>) {
            j["task"] = r.task;
            j["parent"] = r.parent;
            j["name"] = sym(r.name);
            j["goal"] = term_or_null(reader, r.goal);
          } else if constexpr (std::is_same_v<T, TaskStatusChange>) {
            j["task"] = r.task;
            j["status"] = task_status_name(r.status);
          } else if constexpr (std::is_same_v<T, TaskEnd>) {
            j["task"] = r.task;
            j["outcome"] = task_status_name(r.outcome);
            j["result"] = term_or_null(reader, r.result);
          } else if constexpr (std::is_same_v<T, Failure>) {
            j["failure"] = r.failure;
            j["task"] = r.task;
            j["class"] = sym(r.class_name);
            Json attrs = Json::array();
            for (const FailureAttribute& a : r.attributes) {
              attrs.push_back(Json{{"name", sym(a.name)}, {"value", term_or_null(reader, a.value)}});
            }
            j["attributes"] = std::move(attrs);
          } else if constexpr (std::is_same_v<T, FluentChange>) {
            j["fluent"] = sym(r.fluent);
            j["value"] = term_or_null(reader, r.value);
          } else if constexpr (std::is_same_v<T, DesignatorCreate>) {
            j["designator"] = r.designator;
            j["designator_type"] = designator_type_name(r.type);
            Json props = Json::array();
            for (TermId p : r.properties) props.push_back(term_or_null(reader, p));
            j["properties"] = std::move(props);
          } else if constexpr (std::is_same_v<T, DesignatorProperty>) {
            j["designator"] = r.designator;
            j["property"] = term_or_null(reader, r.property);
            j["asserted"] = r.asserted;
          } else if constexpr (std::is_same_v<T, DesignatorEquate>) {
            j["designator"] = r.designator;
            j["previous"] = r.previous;
          } else if constexpr (std::is_same_v<T, DesignatorResolve>) {
            j["designator"] = r.designator;
            j["value"] = term_or_null(reader, r.value);
          } else if constexpr (std::is_same_v<T, OccasionBegin> || std::is_same_v<T, OccasionEnd>) {
            j["occasion"] = term_or_null(reader, r.occasion);
          } else if constexpr (std::is_same_v<T, EventOccurred>) {
            j["event"] = term_or_null(reader, r.event);
          } else if constexpr (std::is_same_v<T, PoseSample>) {
            j["frame"] = sym(r.frame);
            j["pose"] = pose_array(r.pose);
          } else if constexpr (std::is_same_v<T, Annotation>) {
            j["key"] = sym(r.key);
            j["text"] = r.text;
          }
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
