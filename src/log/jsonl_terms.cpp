// Term <-> JSON (jsonl.h). Floats keep every bit: nlohmann writes the shortest representation that
// reads back to the same double and always marks it as a float, so an integer term and a float term
// never collapse into one another.
#include <cmath>
#include <limits>

#include "cramq/log/jsonl.h"
#include "json_scan.h"

namespace cramq::log {
namespace {

using Json = nlohmann::ordered_json;

Json float_to_json(double v) {
  if (std::isnan(v)) return Json{{"float", "nan"}};
  if (std::isinf(v)) return Json{{"float", v > 0 ? "inf" : "-inf"}};
  return Json(v);
}

Result<double> float_from_json(const Json& j, const char* what) {
  if (j.is_number()) return j.get<double>();
  if (j.is_object() && j.size() == 1 && j.contains("float") && j["float"].is_string()) {
    const std::string& s = j["float"].get_ref<const std::string&>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return Status::invalid_argument(std::string(what) + " is not a number");
}

Result<Term> from_json(const Json& j, int depth) {
  if (depth > 256) return Status::invalid_argument("term nested deeper than 256");
  if (j.is_string()) return Term::atom(j.get_ref<const std::string&>());
  if (j.is_number_integer()) {
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
      return Status::invalid_argument(detail::integer_out_of_range(j.dump()));  // #14 item 21
    }
    return Term::integer(j.get<std::int64_t>());
  }
  if (j.is_number_float()) return Term::real(j.get<double>());
  if (!j.is_object())
    return Status::invalid_argument("a term must be a string, a number or an object, not " +
                                    std::string(j.type_name()));
  if (j.contains("functor")) {
    if (!j["functor"].is_string()) return Status::invalid_argument("\"functor\" must be a string");
    if (!j.contains("args") || !j["args"].is_array()) {
      return Status::invalid_argument("compound term needs an \"args\" array");
    }
    std::vector<Term> args;
    for (const Json& a : j["args"]) {
      auto t = from_json(a, depth + 1);
      if (!t.is_ok()) return t.status();
      args.push_back(std::move(t).value());
    }
    return Term::compound(j["functor"].get_ref<const std::string&>(), std::move(args));
  }
  if (j.size() != 1) return Status::invalid_argument("unknown term object " + j.dump());
  if (j.contains("string")) {
    if (!j["string"].is_string()) return Status::invalid_argument("\"string\" must be a JSON string");
    return Term::string(j["string"].get_ref<const std::string&>());
  }
  if (j.contains("float")) {
    auto v = float_from_json(j, "float term");
    if (!v.is_ok()) return v.status();
    return Term::real(*v);
  }
  if (j.contains("designator")) {
    if (!j["designator"].is_number_unsigned()) {
      return Status::invalid_argument("\"designator\" must be a non-negative integer");
    }
    return Term::designator(j["designator"].get<std::uint64_t>());
  }
  if (j.contains("pose")) {
    const Json& p = j["pose"];
    if (!p.is_array() || p.size() != 7)
      return Status::invalid_argument("\"pose\" must be an array of 7 numbers");
    double v[7];
    for (std::size_t i = 0; i < 7; ++i) {
      auto d = float_from_json(p[i], "pose component");
      if (!d.is_ok()) return d.status();
      v[i] = *d;
    }
    Pose pose;
    pose.position = {v[0], v[1], v[2]};
    pose.orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
    return Term::pose(pose);
  }
  return Status::invalid_argument("unknown term object " + j.dump());
}

}  // namespace

Json term_to_json(const Term& term) {
  switch (term.kind()) {
    case TermKind::kAtom:
      return Json(term.name());
    case TermKind::kInteger:
      return Json(term.int_value());
    case TermKind::kFloat: {
      double v = term.float_value();
      if (std::isfinite(v)) return Json(v);
      return float_to_json(v);
    }
    case TermKind::kString:
      return Json{{"string", term.name()}};
    case TermKind::kDesignator:
      return Json{{"designator", term.designator_id()}};
    case TermKind::kPose: {
      const Pose& p = term.pose_value();
      Json a = Json::array();
      for (double v : {p.position.x(), p.position.y(), p.position.z(), p.orientation.w(), p.orientation.x(),
                       p.orientation.y(), p.orientation.z()}) {
        a.push_back(float_to_json(v));
      }
      return Json{{"pose", std::move(a)}};
    }
    case TermKind::kCompound: {
      Json args = Json::array();
      for (const Term& a : term.args()) args.push_back(term_to_json(a));
      return Json{{"functor", term.name()}, {"args", std::move(args)}};
    }
  }
  return Json();
}

Result<Term> term_from_json(const Json& json) {
  return from_json(json, 0);
}

}  // namespace cramq::log
