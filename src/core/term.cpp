#include "cramq/core/term.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "cramq/core/quote.h"

namespace cramq {

const char* term_kind_name(TermKind kind) {
  switch (kind) {
    case TermKind::kAtom:
      return "atom";
    case TermKind::kInteger:
      return "integer";
    case TermKind::kFloat:
      return "float";
    case TermKind::kString:
      return "string";
    case TermKind::kCompound:
      return "compound";
    case TermKind::kDesignator:
      return "designator";
    case TermKind::kPose:
      return "pose";
  }
  return "unknown";
}

Pose Pose::from_isometry(const Eigen::Isometry3d& iso) {
  Pose p;
  p.position = iso.translation();
  p.orientation = Eigen::Quaterniond(iso.rotation()).normalized();
  return p;
}

Eigen::Isometry3d Pose::to_isometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.translate(position);
  iso.rotate(orientation.normalized());
  return iso;
}

bool Pose::operator==(const Pose& other) const {
  return position == other.position && orientation.coeffs() == other.orientation.coeffs();
}

Term Term::atom(std::string_view name) {
  Term t;
  t.kind_ = TermKind::kAtom;
  t.name_ = name;
  return t;
}

Term Term::integer(std::int64_t value) {
  Term t;
  t.kind_ = TermKind::kInteger;
  t.int_ = value;
  return t;
}

Term Term::real(double value) {
  Term t;
  t.kind_ = TermKind::kFloat;
  t.float_ = value;
  return t;
}

Term Term::string(std::string_view value) {
  Term t;
  t.kind_ = TermKind::kString;
  t.name_ = value;
  return t;
}

Term Term::compound(std::string_view functor, std::vector<Term> args) {
  Term t;
  t.kind_ = TermKind::kCompound;
  t.name_ = functor;
  t.args_ = std::move(args);
  return t;
}

Term Term::designator(std::uint64_t id) {
  Term t;
  t.kind_ = TermKind::kDesignator;
  t.int_ = static_cast<std::int64_t>(id);
  return t;
}

Term Term::pose(const Pose& pose) {
  Term t;
  t.kind_ = TermKind::kPose;
  t.pose_ = pose;
  return t;
}

std::string format_float(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "nan";
  std::string text(buffer, end);
  // Keep floats visibly floats so that they read back as floats, not integers.
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

namespace {

// `value` between two `quote` characters: how the query language reads strings ("...") and quoted
// atoms ('...').
std::string quoted(std::string_view value, char quote) {
  std::string out(1, quote);
  append_escaped(out, value, quote, ControlChars::kAsIs);
  out += quote;
  return out;
}

}  // namespace

void append_escaped(std::string& out, std::string_view text, char quote, ControlChars control) {
  for (char c : text) {
    if (c == quote || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (control == ControlChars::kHexEscape && (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x\\", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buffer;
    } else {
      out += c;  // UTF-8 bytes pass through
    }
  }
}

std::string quote_string(std::string_view value) {
  return quoted(value, '"');
}

bool is_bare_atom(std::string_view name) {
  if (name.empty() || name[0] < 'A' || name[0] > 'Z') return false;
  for (char c : name) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

std::string quote_atom(std::string_view name) {
  if (is_bare_atom(name)) return std::string(name);
  return quoted(name, '\'');
}

namespace {

void render(const Term& term, std::string& out) {
  switch (term.kind()) {
    case TermKind::kAtom:
      out += quote_atom(term.name());
      return;
    case TermKind::kInteger:
      out += std::to_string(term.int_value());
      return;
    case TermKind::kFloat:
      out += format_float(term.float_value());
      return;
    case TermKind::kString:
      out += quote_string(term.name());
      return;
    case TermKind::kDesignator:
      out += "Desig#" + std::to_string(term.designator_id());
      return;
    case TermKind::kPose: {
      const Pose& p = term.pose_value();
      out += "Pose(";
      const double numbers[] = {p.position.x(),    p.position.y(),    p.position.z(),   p.orientation.w(),
                                p.orientation.x(), p.orientation.y(), p.orientation.z()};
      for (int i = 0; i < 7; ++i) {
        if (i) out += ", ";
        out += format_float(numbers[i]);
      }
      out += ")";
      return;
    }
    case TermKind::kCompound: {
      out += quote_atom(term.name());
      out += '(';
      for (std::size_t i = 0; i < term.args().size(); ++i) {
        if (i) out += ", ";
        render(term.args()[i], out);
      }
      out += ')';
      return;
    }
  }
}

}  // namespace

std::string Term::to_string() const {
  std::string out;
  render(*this, out);
  return out;
}

bool Term::operator==(const Term& other) const {
  if (kind_ != other.kind_) return false;
  switch (kind_) {
    case TermKind::kAtom:
    case TermKind::kString:
      return name_ == other.name_;
    case TermKind::kInteger:
    case TermKind::kDesignator:
      return int_ == other.int_;
    case TermKind::kFloat:
      return float_ == other.float_ || (std::isnan(float_) && std::isnan(other.float_));
    case TermKind::kPose:
      return pose_ == other.pose_;
    case TermKind::kCompound:
      return name_ == other.name_ && args_ == other.args_;
  }
  return false;
}

}  // namespace cramq
