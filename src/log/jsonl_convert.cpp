// JSON Lines -> log (jsonl.h). Every line is checked completely before its event reaches the
// writer; the first bad line stops the conversion, and the half-written temporary file is removed,
// so a failed convert leaves nothing behind.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <variant>
#include <vector>

#include "cramq/log/format.h"
#include "cramq/log/jsonl.h"
#include "json_scan.h"
#include "record_codec.h"

namespace cramq::log {
namespace {

using Json = nlohmann::ordered_json;

// A bad line: what is wrong, and where (the field it is about, to give its column).
struct LineError {
  std::string message;
  std::vector<detail::JsonStep> path;  // empty: the line as a whole (no column)
  bool at_key = false;                 // the column of the last key itself, its `occurrence`-th
  std::size_t occurrence = 1;
};

// The JSON Lines side of record_codec.h's layouts: reads each field of an event by the name its layout
// gives it, interning symbols and terms through the writer, and keeps the first error with the field's
// path. `path` is where the object this reads is in the line; a field named nullptr is that value
// itself (a list element).
class JsonDecoder {
 public:
  JsonDecoder(const Json& j, Writer& w, LineError& error, std::vector<detail::JsonStep> path = {})
      : j_(j), w_(w), error_(error), path_(std::move(path)) {}
  bool ok() const { return error_.message.empty(); }

  void id(const char* name, std::uint64_t& v) {
    v = unsigned_id(name);
    if (ok() && v == 0) fail(name, shown(name) + " must not be 0 (0 means none)");
  }
  void id_or_none(const char* name, std::uint64_t& v) { v = unsigned_id(name); }
  void symbol(const char* name, SymbolId& v) {
    const Json* x = string_field(name);
    if (x != nullptr) v = w_.symbol(x->get_ref<const std::string&>());
  }
  void term(const char* name, TermId& v) { v = term_field(name, false); }
  void term_or_none(const char* name, TermId& v) { v = term_field(name, true); }
  void status(const char* name, TaskStatus& v) { v = status_field(name, false); }
  void outcome(const char* name, TaskStatus& v) { v = status_field(name, true); }
  void designator_type(const char* name, DesignatorType& v) {
    const Json* x = string_field(name);
    if (x == nullptr) return;
    const std::string& text = x->get_ref<const std::string&>();
    for (auto type : {DesignatorType::kObject, DesignatorType::kLocation, DesignatorType::kAction}) {
      if (text == designator_type_name(type)) {
        v = type;
        return;
      }
    }
    fail(name, shown(name) + " must be object, location or action, not \"" + text + "\"");
  }
  void flag(const char* name, bool& v) {
    const Json* x = get(name);
    if (x == nullptr) return;
    if (!x->is_boolean()) return fail(name, shown(name) + " must be true or false");
    v = x->get<bool>();
  }
  template <typename Item, typename F>
  void list(const char* name, std::vector<Item>& items, F item) {
    const Json* a = get(name);
    if (a == nullptr) return;
    if (!a->is_array()) return fail(name, shown(name) + " must be an array");
    items.clear();
    std::size_t i = 0;
    for (const Json& x : *a) {
      std::vector<detail::JsonStep> element = path_;
      element.push_back({name, 0, false});
      element.push_back({"", i++, true});
      JsonDecoder sub(x, w_, error_, std::move(element));
      item(sub, items.emplace_back());
      if (!ok()) return;
    }
  }
  void pose_residuals(const char* name, SymbolId, Pose& pose) {
    const Json* x = get(name);
    if (x == nullptr) return;
    auto term = term_from_json(Json{{"pose", *x}});
    if (!term.is_ok()) return fail(name, shown(name) + ": " + term.status().message());
    if (!detail::pose_is_finite(term->pose_value())) {  // #14 item 3
      return fail(name, shown(name) + ": a component is NaN or infinite; a pose sample must be finite");
    }
    pose = term->pose_value();
  }
  void text(const char* name, std::string& v) {
    const Json* x = string_field(name);
    if (x != nullptr) v = x->get<std::string>();
  }

  // The fields every event has: its type name and its time.
  std::string type() {
    const Json* x = string_field("type");
    return x != nullptr ? x->get<std::string>() : std::string();
  }
  TimeNs time() {
    const Json* x = get("t");
    if (x == nullptr) return 0;
    if (!x->is_number_integer()) return fail("t", "\"t\" must be an integer (nanoseconds)"), 0;
    if (x->is_number_unsigned() && x->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
      return fail("t", "\"t\": " + detail::integer_out_of_range(x->dump())), 0;  // #14 item 21
    }
    return x->get<std::int64_t>();
  }

  // The first error wins; `name` is the field it is about (nullptr: this value itself).
  void fail(const char* name, std::string message) {
    if (!ok()) return;
    error_.message = std::move(message);
    error_.path = path_;
    if (name != nullptr) error_.path.push_back({name, 0, false});
  }
  void fail_line(std::string message) {
    if (ok()) error_ = {std::move(message), {}, false, 1};
  }

 private:
  // The field as messages show it: "task", or "attributes"[0]."name" inside a list.
  std::string shown(const char* name) const {
    std::string out;
    for (const detail::JsonStep& step : path_) {
      if (step.is_index) {
        out += "[" + std::to_string(step.index) + "]";
      } else {
        out += (out.empty() ? "\"" : ".\"") + step.key + "\"";
      }
    }
    if (name != nullptr) out += (out.empty() ? "\"" : ".\"") + std::string(name) + "\"";
    return out;
  }
  const Json* get(const char* name) {
    if (!ok()) return nullptr;
    if (name == nullptr) return &j_;
    if (!j_.is_object()) return fail(nullptr, shown(nullptr) + " must be an object"), nullptr;
    auto it = j_.find(name);
    if (it == j_.end()) return fail_line("missing field " + shown(name)), nullptr;
    return &*it;
  }
  const Json* string_field(const char* name) {
    const Json* x = get(name);
    if (x != nullptr && !x->is_string()) return fail(name, shown(name) + " must be a string"), nullptr;
    return x;
  }
  std::uint64_t unsigned_id(const char* name) {
    const Json* x = get(name);
    if (x == nullptr) return 0;
    if (!x->is_number_unsigned()) return fail(name, shown(name) + " must be a non-negative integer"), 0;
    return x->get<std::uint64_t>();
  }
  TermId term_field(const char* name, bool nullable) {
    const Json* x = get(name);
    if (x == nullptr) return kNoTerm;
    if (x->is_null()) {
      if (!nullable) fail(name, shown(name) + " must not be null");
      return kNoTerm;
    }
    auto t = term_from_json(*x);
    if (!t.is_ok()) return fail(name, shown(name) + ": " + t.status().message()), kNoTerm;
    TermId id = w_.term(*t);
    if (id == kNoTerm) {
      fail(name, shown(name) +
                     ": term too deep or too large for the log format, or a pose with a NaN or infinite "
                     "component");
    }
    return id;
  }
  TaskStatus status_field(const char* name, bool final_only) {
    const Json* x = string_field(name);
    if (x == nullptr) return TaskStatus::kDone;
    const std::string& s = x->get_ref<const std::string&>();
    for (int k = final_only ? 3 : 1; k <= 5; ++k) {
      if (s == task_status_name(static_cast<TaskStatus>(k))) return static_cast<TaskStatus>(k);
    }
    fail(name, shown(name) + " must be one of " +
                   (final_only ? "Done, Failed, Evaporated" : "Created, Active, Done, Failed, Evaporated") +
                   ", not \"" + s + "\"");
    return TaskStatus::kDone;
  }

  const Json& j_;
  Writer& w_;
  LineError& error_;
  std::vector<detail::JsonStep> path_;
};

// What convert hands the writer: one call of its API per record type.
void log_event(Writer& w, const TaskBegin& e) {
  w.task_begin(e.task, e.parent, e.name, e.goal, e.t);
}
void log_event(Writer& w, const TaskStatusChange& e) {
  w.task_status(e.task, e.status, e.t);
}
void log_event(Writer& w, const TaskEnd& e) {
  w.task_end(e.task, e.outcome, e.result, e.t);
}
void log_event(Writer& w, const Failure& e) {
  w.failure(e.failure, e.task, e.class_name, e.attributes, e.t);
}
void log_event(Writer& w, const FluentChange& e) {
  w.fluent(e.fluent, e.value, e.t);
}
void log_event(Writer& w, const DesignatorCreate& e) {
  w.designator_create(e.designator, e.type, e.properties, e.t);
}
void log_event(Writer& w, const DesignatorProperty& e) {
  w.designator_property(e.designator, e.property, e.asserted, e.t);
}
void log_event(Writer& w, const DesignatorEquate& e) {
  w.designator_equate(e.designator, e.previous, e.t);
}
void log_event(Writer& w, const DesignatorResolve& e) {
  w.designator_resolve(e.designator, e.value, e.t);
}
void log_event(Writer& w, const OccasionBegin& e) {
  w.occasion_begin(e.occasion, e.t);
}
void log_event(Writer& w, const OccasionEnd& e) {
  w.occasion_end(e.occasion, e.t);
}
void log_event(Writer& w, const EventOccurred& e) {
  w.event(e.event, e.t);
}
void log_event(Writer& w, const PoseSample& e) {
  w.pose(e.frame, e.t, e.pose.position, e.pose.orientation);
}
void log_event(Writer& w, const Annotation& e) {
  w.annotation(e.key, e.text, e.t);
}

template <typename T>
void convert_as(JsonDecoder& io, Writer& w, TimeNs t) {
  if constexpr (detail::kIsEvent<T>) {
    T e{};
    e.t = t;
    detail::Layout<T>::fields(io, e);
    if (io.ok()) log_event(w, e);
  }
}

using ConvertFn = void (*)(JsonDecoder&, Writer&, TimeNs);
template <std::size_t... I>
constexpr std::array<ConvertFn, sizeof...(I)> converters(std::index_sequence<I...>) {
  return {&convert_as<std::variant_alternative_t<I, Record>>...};
}

std::optional<Uuid> parse_uuid(const std::string& s) {
  Uuid u{};
  std::size_t k = 0;
  auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < s.size();) {
    if (s[i] == '-') {
      ++i;
      continue;
    }
    if (i + 1 >= s.size() || k >= 16) return std::nullopt;
    int hi = hex(s[i]), lo = hex(s[i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    u[k++] = static_cast<std::uint8_t>(hi * 16 + lo);
    i += 2;
  }
  if (k != 16 || s.size() != 36) return std::nullopt;
  return u;
}

// Emits the event `j` through `w`; false (and `error` says why) when the line is not one.
bool emit_event(const Json& j, Writer& w, LineError& error) {
  JsonDecoder io(j, w, error);
  const std::string type = io.type();
  if (!io.ok()) return false;
  if (type == "header") {
    io.fail("type", "a header line is only allowed as the first line");
    return false;
  }
  const TimeNs t = io.time();
  static constexpr auto kConverters = converters(std::make_index_sequence<std::variant_size_v<Record>>{});
  for (std::size_t i = format::kFirstEventType - format::kRecordTypeOfVariantIndexOffset;
       i < kConverters.size(); ++i) {
    if (type == record_type_name(i)) {
      kConverters[i](io, w, t);
      return io.ok();
    }
  }
  io.fail("type", "unknown event type \"" + type + "\"");
  return false;
}

std::string temp_path_for(const std::string& out_path) {
  std::random_device rd;
  return out_path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
}

}  // namespace

Result<ConvertStats> convert_jsonl(std::istream& in, const std::string& in_name, const std::string& out_path,
                                   const ConvertOptions& options) {
  ConvertStats stats;
  std::string line;
  std::uint64_t line_no = 0;
  // `file:line:column: what` (byte column, 1-based), or `file:line: what` for the line as a whole.
  auto where = [&](const std::string& what, std::size_t column = 0) {
    return Status::invalid_argument(in_name + ":" + std::to_string(line_no) + ":" +
                                    (column != 0 ? std::to_string(column) + ":" : std::string()) + " " +
                                    what);
  };
  auto located = [&](const LineError& e) {
    return where(e.message, e.path.empty() ? 0 : detail::json_column(line, e.path, e.occurrence, e.at_key));
  };
  auto at_field = [&](const char* name, const std::string& what) {
    return where(what, detail::json_column(line, {{name, 0, false}}));
  };
  std::uint64_t first_line = 0;  // the first non-empty line, the only one that may be a header
  auto parse = [&](const std::string& text) -> Result<Json> {
    // #14 items 1 and 21: bounded nesting (the term and metadata walks recurse), integers that fit 64
    // bits (the parser would make a float of them), each key once per object (the parser keeps the last).
    if (std::size_t col = detail::json_integer_out_of_range(text); col != 0) {
      std::size_t end = text.find_first_not_of("-0123456789", col);
      return where(
          detail::integer_out_of_range(text.substr(col - 1, end == std::string::npos ? end : end - col + 1)),
          col);
    }
    bool too_deep = false;
    std::optional<LineError> duplicate;
    // Where the parser is, to locate a duplicate key: the open objects and arrays. The path to the
    // innermost one is only built for a duplicate.
    struct Open {
      bool object;
      std::vector<std::string> keys;  // an object's keys so far; the last is the value being read
      std::size_t next = 0;           // an array's next element index
    };
    std::vector<Open> open;
    auto callback = [&](int depth, nlohmann::json::parse_event_t event, Json& parsed) {
      using Event = nlohmann::json::parse_event_t;
      if (too_deep || static_cast<std::size_t>(depth) > detail::kMaxJsonLineDepth) {
        too_deep = true;
        return false;
      }
      switch (event) {
        case Event::object_start:
        case Event::array_start:
          if (!open.empty() && !open.back().object) ++open.back().next;
          open.push_back({event == Event::object_start, {}, 0});
          break;
        case Event::object_end:
        case Event::array_end:
          if (!open.empty()) open.pop_back();
          break;
        case Event::key:
          if (!open.empty()) {
            const auto& key = parsed.get_ref<const std::string&>();
            auto& keys = open.back().keys;
            auto times = static_cast<std::size_t>(std::count(keys.begin(), keys.end(), key));
            if (!duplicate && times > 0) {
              std::vector<detail::JsonStep> at;
              for (std::size_t i = 0; i + 1 < open.size(); ++i) {
                if (open[i].object) {
                  at.push_back({open[i].keys.empty() ? std::string() : open[i].keys.back(), 0, false});
                } else {
                  at.push_back({std::string(), open[i].next - 1, true});
                }
              }
              at.push_back({key, 0, false});
              duplicate = LineError{"duplicate key \"" + key + "\"", std::move(at), true, times + 1};
            }
            keys.push_back(key);
          }
          break;
        case Event::value:
          if (!open.empty() && !open.back().object) ++open.back().next;
          break;
      }
      return true;
    };
    Json j;
    std::size_t syntax_error_at = 0;
    bool syntax_error = false;
    try {
      j = Json::parse(text, callback, /*allow_exceptions=*/true);
    } catch (const nlohmann::json::parse_error& e) {
      syntax_error = true;
      syntax_error_at = e.byte;
    } catch (const nlohmann::json::exception&) {
      syntax_error = true;
    }
    if (too_deep) {
      bool header = line_no == first_line && text.find("\"header\"") != std::string::npos;
      return where(std::string(header ? "metadata" : "line") + " nested too deeply (more than " +
                   std::to_string(header ? detail::kMaxMetadataDepth : detail::kMaxJsonLineDepth) +
                   " levels)");
    }
    if (syntax_error || j.is_discarded()) return where("not valid JSON", syntax_error_at);
    if (duplicate) {
      return where(duplicate->message,
                   detail::json_column(text, duplicate->path, duplicate->occurrence, true));
    }
    if (!j.is_object()) return where("a line must be a JSON object");
    return j;
  };

  // The header, when the first non-empty line is one.
  EpisodeInfo info;
  std::optional<Json> first_event;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    first_line = line_no;
    auto j = parse(line);
    if (!j.is_ok()) return j.status();
    if (j->value("type", "") == "header") {
      if (j->contains("uuid")) {
        if (!(*j)["uuid"].is_string()) return at_field("uuid", "\"uuid\" must be a string");
        auto u = parse_uuid((*j)["uuid"].get<std::string>());
        if (!u) return at_field("uuid", "\"uuid\" is not a UUID (8-4-4-4-12 hex digits)");
        info.uuid = *u;
      }
      if (j->contains("wall_clock_start_ns")) {
        if (!(*j)["wall_clock_start_ns"].is_number_integer())
          return at_field("wall_clock_start_ns", "\"wall_clock_start_ns\" must be an integer");
        info.wall_clock_start_ns = (*j)["wall_clock_start_ns"].get<std::int64_t>();
      }
      if (j->contains("metadata")) {
        if (!(*j)["metadata"].is_object()) return at_field("metadata", "\"metadata\" must be a JSON object");
        info.metadata_json = (*j)["metadata"].dump();
        if (detail::json_depth(info.metadata_json, detail::kMaxMetadataDepth) > detail::kMaxMetadataDepth) {
          return where("metadata nested too deeply (more than " + std::to_string(detail::kMaxMetadataDepth) +
                       " levels)");
        }
      }
      if (j->contains("format")) {
        const Json& fv = (*j)["format"];
        if (!fv.is_string()) return at_field("format", "\"format\" must be a string like \"1.0\"");
        int major = std::atoi(fv.get<std::string>().c_str());
        if (major > static_cast<int>(format::kMajorVersion)) {
          return at_field("format", "format " + fv.get<std::string>() + " is newer than this cramq supports");
        }
      }
    } else {
      first_event = std::move(j).value();
    }
    ++stats.lines;
    break;
  }

  const std::string tmp = temp_path_for(out_path);
  WriterOptions wo;
  wo.path = tmp;
  wo.compression = options.compression;
  wo.flush_interval = std::chrono::milliseconds(1000);
  // The same input gives the same bytes (the header's UUID and wall clock come from the input).
  wo.chunk_boundaries = ChunkBoundaries::kContent;
  auto writer = Writer::open(wo, info);
  if (!writer.is_ok()) return writer.status();
  Writer& w = **writer;
  auto fail = [&](Status s) {
    (void)w.close();
    std::remove(tmp.c_str());
    return s;
  };
  if (first_event) {
    LineError error;
    if (!emit_event(*first_event, w, error)) return fail(located(error));
    ++stats.events;
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    ++stats.lines;
    auto j = parse(line);
    if (!j.is_ok()) return fail(j.status());
    LineError error;
    if (!emit_event(*j, w, error)) return fail(located(error));
    ++stats.events;
  }
  if (in.bad()) return fail(Status::io_error(in_name + ": read error"));
  Status s = w.close();
  if (!s.is_ok()) return fail(s);
  if (std::rename(tmp.c_str(), out_path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Status::io_error(out_path + ": cannot rename the converted log into place");
  }
  return stats;
}

Result<ConvertStats> convert_jsonl_file(const std::string& in_path, const std::string& out_path,
                                        const ConvertOptions& options) {
  std::ifstream in(in_path);
  if (!in) return Status::not_found(in_path + ": cannot open");
  return convert_jsonl(in, in_path, out_path, options);
}

}  // namespace cramq::log
