// JSON Lines -> log (jsonl.h). Every line is checked completely before its event reaches the
// writer; the first bad line stops the conversion, and the half-written temporary file is removed,
// so a failed convert leaves nothing behind.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "cramq/log/format.h"
#include "cramq/log/jsonl.h"
#include "json_scan.h"

namespace cramq::log {
namespace {

using Json = nlohmann::ordered_json;

// Field access with messages that name the field; the first failure is kept in error_.
class Fields {
 public:
  Fields(const Json& j, Writer& w) : j_(j), w_(w) {}
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  const Json* get(const char* name) {
    if (!ok()) return nullptr;
    auto it = j_.find(name);
    if (it == j_.end()) {
      fail(std::string("missing field \"") + name + "\"");
      return nullptr;
    }
    return &*it;
  }
  std::uint64_t id(const char* name) {
    const Json* v = get(name);
    if (v == nullptr) return 0;
    if (!v->is_number_unsigned())
      return fail(std::string("\"") + name + "\" must be a non-negative integer"), 0;
    return v->get<std::uint64_t>();
  }
  // #14 item 21: an entity's own id; 0 means "none" in the format (docs/log-format.md, "Ids").
  std::uint64_t nonzero_id(const char* name) {
    std::uint64_t id_value = id(name);
    if (ok() && id_value == 0) fail(std::string("\"") + name + "\" must not be 0 (0 means none)");
    return id_value;
  }
  TimeNs time() {
    const Json* v = get("t");
    if (v == nullptr) return 0;
    if (!v->is_number_integer() ||
        (v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))) {
      return fail("\"t\" must be an integer (nanoseconds)"), 0;
    }
    return v->get<std::int64_t>();
  }
  SymbolId symbol(const char* name) {
    const Json* v = get(name);
    if (v == nullptr) return 0;
    if (!v->is_string()) return fail(std::string("\"") + name + "\" must be a string"), 0;
    return w_.symbol(v->get_ref<const std::string&>());
  }
  std::string text(const char* name) {
    const Json* v = get(name);
    if (v == nullptr) return {};
    if (!v->is_string()) return fail(std::string("\"") + name + "\" must be a string"), std::string();
    return v->get<std::string>();
  }
  bool boolean(const char* name) {
    const Json* v = get(name);
    if (v == nullptr) return false;
    if (!v->is_boolean()) return fail(std::string("\"") + name + "\" must be true or false"), false;
    return v->get<bool>();
  }
  TermId term_json(const Json& v, const std::string& what, bool nullable) {
    if (v.is_null()) {
      if (!nullable) fail(what + " must not be null");
      return kNoTerm;
    }
    auto t = term_from_json(v);
    if (!t.is_ok()) return fail(what + ": " + t.status().message()), kNoTerm;
    TermId id = w_.term(*t);
    if (id == kNoTerm) {
      fail(what +
           ": term too deep or too large for the log format, or a pose with a NaN or infinite component");
    }
    return id;
  }
  TermId term(const char* name, bool nullable = false) {
    const Json* v = get(name);
    if (v == nullptr) return kNoTerm;
    return term_json(*v, std::string("\"") + name + "\"", nullable);
  }
  TaskStatus status(const char* name, bool final_only) {
    std::string s = text(name);
    if (!ok()) return TaskStatus::kDone;
    for (int k = 1; k <= 5; ++k) {
      auto st = static_cast<TaskStatus>(k);
      if (s == task_status_name(st)) {
        if (final_only && k < 3) break;
        return st;
      }
    }
    fail(std::string("\"") + name + "\" must be one of " +
         (final_only ? "Done, Failed, Evaporated" : "Created, Active, Done, Failed, Evaporated") +
         ", not \"" + s + "\"");
    return TaskStatus::kDone;
  }
  const Json* array(const char* name) {
    const Json* v = get(name);
    if (v != nullptr && !v->is_array()) {
      fail(std::string("\"") + name + "\" must be an array");
      return nullptr;
    }
    return v;
  }
  void fail(std::string message) {
    if (error_.empty()) error_ = std::move(message);
  }

 private:
  const Json& j_;
  Writer& w_;
  std::string error_;
};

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

// Emits the event `j` through `w`; returns an error message, or "" when it was written.
std::string emit_event(const Json& j, Writer& w) {
  Fields f(j, w);
  std::string type = f.text("type");
  if (!f.ok()) return f.error();
  if (type == "header") return "a header line is only allowed as the first line";
  TimeNs t = f.time();
  if (type == "task_begin") {
    TaskId task = f.nonzero_id("task"), parent = f.id("parent");
    SymbolId name = f.symbol("name");
    TermId goal = f.term("goal", true);
    if (f.ok()) w.task_begin(task, parent, name, goal, t);
  } else if (type == "task_status") {
    TaskId task = f.nonzero_id("task");
    TaskStatus s = f.status("status", false);
    if (f.ok()) w.task_status(task, s, t);
  } else if (type == "task_end") {
    TaskId task = f.nonzero_id("task");
    TaskStatus s = f.status("outcome", true);
    TermId result = f.term("result", true);
    if (f.ok()) w.task_end(task, s, result, t);
  } else if (type == "failure") {
    FailureId failure = f.nonzero_id("failure");
    TaskId task = f.id("task");
    SymbolId cls = f.symbol("class");
    std::vector<FailureAttribute> attrs;
    if (const Json* a = f.array("attributes")) {
      for (const Json& item : *a) {
        if (!item.is_object()) {
          f.fail("\"attributes\" entries must be objects {\"name\": ..., \"value\": ...}");
          break;
        }
        Fields af(item, w);
        SymbolId n = af.symbol("name");
        TermId v = af.term("value");
        if (!af.ok()) {
          f.fail("attribute: " + af.error());
          break;
        }
        attrs.push_back({n, v});
      }
    }
    if (f.ok()) w.failure(failure, task, cls, attrs, t);
  } else if (type == "fluent") {
    SymbolId fluent = f.symbol("fluent");
    TermId value = f.term("value");
    if (f.ok()) w.fluent(fluent, value, t);
  } else if (type == "designator_create") {
    DesignatorId d = f.nonzero_id("designator");
    std::string dt = f.text("designator_type");
    DesignatorType dtype = DesignatorType::kObject;
    if (dt == "location") {
      dtype = DesignatorType::kLocation;
    } else if (dt == "action") {
      dtype = DesignatorType::kAction;
    } else if (dt != "object" && f.ok()) {
      f.fail("\"designator_type\" must be object, location or action, not \"" + dt + "\"");
    }
    std::vector<TermId> props;
    if (const Json* a = f.array("properties")) {
      for (const Json& item : *a) {
        TermId p = f.term_json(item, "\"properties\" entry", false);
        if (!f.ok()) break;
        props.push_back(p);
      }
    }
    if (f.ok()) w.designator_create(d, dtype, props, t);
  } else if (type == "designator_property") {
    DesignatorId d = f.nonzero_id("designator");
    TermId p = f.term("property");
    bool asserted = f.boolean("asserted");
    if (f.ok()) w.designator_property(d, p, asserted, t);
  } else if (type == "designator_equate") {
    DesignatorId d = f.nonzero_id("designator"), prev = f.nonzero_id("previous");
    if (f.ok()) w.designator_equate(d, prev, t);
  } else if (type == "designator_resolve") {
    DesignatorId d = f.nonzero_id("designator");
    TermId v = f.term("value");
    if (f.ok()) w.designator_resolve(d, v, t);
  } else if (type == "occasion_begin" || type == "occasion_end") {
    TermId o = f.term("occasion");
    if (f.ok()) type == "occasion_begin" ? w.occasion_begin(o, t) : w.occasion_end(o, t);
  } else if (type == "event") {
    TermId e = f.term("event");
    if (f.ok()) w.event(e, t);
  } else if (type == "pose") {
    SymbolId frame = f.symbol("frame");
    const Json* p = f.get("pose");
    if (p != nullptr) {
      auto term = term_from_json(Json{{"pose", *p}});
      if (!term.is_ok()) {
        f.fail("\"pose\": " + term.status().message());
      } else if (const Pose& pose = term->pose_value();
                 !pose.position.allFinite() || !pose.orientation.coeffs().allFinite()) {
        f.fail("\"pose\": a component is NaN or infinite; a pose sample must be finite");  // #14 item 3
      } else if (f.ok()) {
        w.pose(frame, t, pose.position, pose.orientation);
      }
    }
  } else if (type == "annotation") {
    SymbolId key = f.symbol("key");
    std::string text = f.text("text");
    if (f.ok()) w.annotation(key, text, t);
  } else {
    f.fail("unknown event type \"" + type + "\"");
  }
  return f.error();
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
  auto where = [&](const std::string& what) {
    return Status::invalid_argument(in_name + ":" + std::to_string(line_no) + ": " + what);
  };
  std::uint64_t first_line = 0;  // the first non-empty line, the only one that may be a header
  auto parse = [&](const std::string& text) -> Result<Json> {
    // #14 items 1 and 21: bounded nesting (the term and metadata walks recurse), integers that fit 64
    // bits (the parser would make a float of them), each key once per object (the parser keeps the last).
    if (std::size_t col = detail::json_integer_out_of_range(text); col != 0) {
      return where("column " + std::to_string(col) + ": integer out of the 64-bit range");
    }
    bool too_deep = false;
    std::string duplicate;
    std::vector<std::vector<std::string>> keys;
    auto callback = [&](int depth, nlohmann::json::parse_event_t event, Json& parsed) {
      using Event = nlohmann::json::parse_event_t;
      if (static_cast<std::size_t>(depth) > detail::kMaxJsonLineDepth) {
        too_deep = true;
        return false;
      }
      if (event == Event::object_start) {
        keys.emplace_back();
      } else if (event == Event::object_end && !keys.empty()) {
        keys.pop_back();
      } else if (event == Event::key && !keys.empty()) {
        const auto& key = parsed.get_ref<const std::string&>();
        auto& seen = keys.back();
        if (duplicate.empty() && std::find(seen.begin(), seen.end(), key) != seen.end()) duplicate = key;
        seen.push_back(key);
      }
      return true;
    };
    Json j = Json::parse(text, callback, /*allow_exceptions=*/false);
    if (too_deep) {
      bool header = line_no == first_line && text.find("\"header\"") != std::string::npos;
      return where(std::string(header ? "metadata" : "line") + " nested too deeply (more than " +
                   std::to_string(header ? detail::kMaxMetadataDepth : detail::kMaxJsonLineDepth) +
                   " levels)");
    }
    if (j.is_discarded()) return where("not valid JSON");
    if (!duplicate.empty()) return where("duplicate key \"" + duplicate + "\"");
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
        if (!(*j)["uuid"].is_string()) return where("\"uuid\" must be a string");
        auto u = parse_uuid((*j)["uuid"].get<std::string>());
        if (!u) return where("\"uuid\" is not a UUID (8-4-4-4-12 hex digits)");
        info.uuid = *u;
      }
      if (j->contains("wall_clock_start_ns")) {
        if (!(*j)["wall_clock_start_ns"].is_number_integer())
          return where("\"wall_clock_start_ns\" must be an integer");
        info.wall_clock_start_ns = (*j)["wall_clock_start_ns"].get<std::int64_t>();
      }
      if (j->contains("metadata")) {
        if (!(*j)["metadata"].is_object()) return where("\"metadata\" must be a JSON object");
        info.metadata_json = (*j)["metadata"].dump();
        if (detail::json_depth(info.metadata_json, detail::kMaxMetadataDepth) > detail::kMaxMetadataDepth) {
          return where("metadata nested too deeply (more than " + std::to_string(detail::kMaxMetadataDepth) +
                       " levels)");
        }
      }
      if (j->contains("format")) {
        const Json& fv = (*j)["format"];
        if (!fv.is_string()) return where("\"format\" must be a string like \"1.0\"");
        int major = std::atoi(fv.get<std::string>().c_str());
        if (major > static_cast<int>(format::kMajorVersion)) {
          return where("format " + fv.get<std::string>() + " is newer than this cramq supports");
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
    std::string err = emit_event(*first_event, w);
    if (!err.empty()) return fail(where(err));
    ++stats.events;
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    ++stats.lines;
    auto j = parse(line);
    if (!j.is_ok()) return fail(j.status());
    std::string err = emit_event(*j, w);
    if (!err.empty()) return fail(where(err));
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
