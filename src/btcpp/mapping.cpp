#include "mapping.h"

#include <cctype>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cramq/core/caret_excerpt.h"

namespace cramq::btcpp {

namespace {

class TemplateParser {
 public:
  TemplateParser(const std::string& text, bool allow_any) : s_(text), allow_any_(allow_any) {}

  bool parse(TermTemplate& out) {
    if (!term(out)) return false;
    skip_space();
    if (pos_ != s_.size()) return fail("unexpected '" + std::string(1, s_[pos_]) + "' after the term");
    return true;
  }
  const std::string& error() const { return error_; }
  std::size_t offset() const { return pos_; }

 private:
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool fail(std::string message) {
    error_ = std::move(message);
    return false;
  }
  static bool ident_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  }

  bool term(TermTemplate& out) {
    skip_space();
    if (pos_ >= s_.size()) return fail("a term expected");
    const char c = s_[pos_];
    if (c == '{') {
      const std::size_t close = s_.find('}', pos_);
      if (close == std::string::npos) return fail("'{' without '}'");
      out.kind = TermTemplate::Kind::kPort;
      out.text = s_.substr(pos_ + 1, close - pos_ - 1);
      if (out.text.empty()) return fail("an empty port name");
      pos_ = close + 1;
      return true;
    }
    if (c == '"') {
      const std::size_t close = s_.find('"', pos_ + 1);
      if (close == std::string::npos) return fail("a string without its closing '\"'");
      out.kind = TermTemplate::Kind::kString;
      out.text = s_.substr(pos_ + 1, close - pos_ - 1);
      pos_ = close + 1;
      return true;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '-' && pos_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_ + 1])))) {
      const std::size_t start = pos_++;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      out.kind = TermTemplate::Kind::kInteger;
      out.integer = std::stoll(s_.substr(start, pos_ - start));
      return true;
    }
    if (!ident_char(c)) return fail("unexpected '" + std::string(1, c) + "'");
    const std::size_t start = pos_;
    while (pos_ < s_.size() && ident_char(s_[pos_])) ++pos_;
    out.text = s_.substr(start, pos_ - start);
    if (out.text == "_") {
      if (!allow_any_) {
        pos_ = start;
        return fail("'_' (any) is only allowed in delete effects");
      }
      out.kind = TermTemplate::Kind::kAny;
      return true;
    }
    skip_space();
    if (pos_ >= s_.size() || s_[pos_] != '(') {
      out.kind = TermTemplate::Kind::kAtom;
      return true;
    }
    ++pos_;
    out.kind = TermTemplate::Kind::kCompound;
    for (;;) {
      TermTemplate arg;
      if (!term(arg)) return false;
      out.args.push_back(std::move(arg));
      skip_space();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == ')') {
        ++pos_;
        return true;
      }
      return fail("',' or ')' expected");
    }
  }

  const std::string& s_;
  bool allow_any_;
  std::size_t pos_ = 0;
  std::string error_;
};

// "NAME:LINE:COL: message" and the line with a caret under COL.
Status located(const std::string& name, std::string_view text, std::size_t offset,
               const std::string& message) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  std::size_t line_end = text.find('\n', line_start);
  if (line_end == std::string_view::npos) line_end = text.size();
  const std::size_t column = offset - line_start + 1;
  std::string excerpt = caret_excerpt(text.substr(line_start, line_end - line_start), column);
  excerpt.pop_back();  // a Status message ends without a newline
  return Status::invalid_argument(name + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                                  message + "\n" + excerpt);
}

// Finds JSON text `needle` (a key or string value, as JSON writes it) at or after `cursor`: values are
// visited in document order (ordered_json), so the cursor locates each one.
std::size_t locate(std::string_view text, const std::string& needle, std::size_t& cursor) {
  const std::size_t at = text.find(needle, cursor);
  if (at == std::string_view::npos) return cursor;
  cursor = at + needle.size();
  return at;
}

}  // namespace

bool parse_template(const std::string& text, bool allow_any, TermTemplate& out, std::string& error,
                    std::size_t& offset) {
  TemplateParser parser(text, allow_any);
  if (parser.parse(out)) return true;
  error = parser.error();
  offset = parser.offset();
  return false;
}

Result<std::shared_ptr<const Mapping>> parse_mapping(std::string_view text, const std::string& name) {
  nlohmann::ordered_json json;
  try {
    json = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based: the byte after the last one read.
    const std::size_t at = e.byte > 0 ? static_cast<std::size_t>(e.byte - 1) : 0;
    std::string what = e.what();
    const std::size_t colon = what.rfind(": ");
    return located(name, text, at,
                   "bad JSON: " + (colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  auto mapping = std::make_shared<Mapping>();
  std::size_t cursor = 0;
  if (!json.is_object()) return located(name, text, 0, "a mapping file is a JSON object {\"nodes\": {...}}");
  for (auto& entry : json.items()) {
    // Not structured bindings: clang before 16 cannot capture them in a lambda.
    const std::string key = entry.key();
    auto& value = entry.value();
    const std::size_t key_at = locate(text, nlohmann::json(key).dump(), cursor);
    if (key == "error_key") {
      if (!value.is_string()) return located(name, text, key_at, "\"error_key\" must be a string");
      mapping->error_key = value.get<std::string>();
      locate(text, value.dump(), cursor);
      continue;
    }
    if (key != "nodes") {
      return located(name, text, key_at, "unknown key \"" + key + "\" (expected \"nodes\" or \"error_key\")");
    }
    if (!value.is_object()) return located(name, text, key_at, "\"nodes\" must be an object of node IDs");
    for (auto& node_entry : value.items()) {
      // Not structured bindings: clang before 16 cannot capture them in a lambda.
      const std::string id = node_entry.key();
      auto& spec = node_entry.value();
      const std::size_t id_at = locate(text, nlohmann::json(id).dump(), cursor);
      if (!spec.is_object()) {
        return located(name, text, id_at,
                       "node \"" + id + "\" must map to {\"goal\": ..., \"effects\": [...]}");
      }
      NodeMapping node;
      for (auto& field_entry : spec.items()) {
        // Not structured bindings: clang before 16 cannot capture them in a lambda.
        const std::string field = field_entry.key();
        auto& item = field_entry.value();
        const std::size_t field_at = locate(text, nlohmann::json(field).dump(), cursor);
        auto parse_one = [&](const nlohmann::ordered_json& v, bool effect, TermTemplate& out,
                             bool& add) -> Status {
          if (!v.is_string()) return located(name, text, field_at, "\"" + field + "\" takes term strings");
          std::string s = v.get<std::string>();
          const std::size_t at = locate(text, v.dump(), cursor) + 1;  // after the opening quote
          std::size_t skip = 0;
          if (effect) {
            if (s.empty() || (s[0] != '+' && s[0] != '-')) {
              return located(name, text, at, "an effect starts with '+' (add) or '-' (delete)");
            }
            add = s[0] == '+';
            skip = 1;
          }
          std::string error;
          std::size_t offset = 0;
          if (!parse_template(s.substr(skip), effect && !add, out, error, offset)) {
            return located(name, text, at + skip + offset, error);
          }
          return Status::ok();
        };
        if (field == "goal") {
          TermTemplate goal;
          bool add = true;
          CRAMQ_RETURN_IF_ERROR(parse_one(item, false, goal, add));
          node.goal = std::move(goal);
        } else if (field == "effects") {
          if (!item.is_array())
            return located(name, text, field_at, "\"effects\" must be an array of strings");
          for (const auto& e : item) {
            Effect effect;
            CRAMQ_RETURN_IF_ERROR(parse_one(e, true, effect.term, effect.add));
            node.effects.push_back(std::move(effect));
          }
        } else {
          return located(name, text, field_at,
                         "unknown key \"" + field + "\" (expected \"goal\" or \"effects\")");
        }
      }
      mapping->nodes[id] = std::move(node);
    }
  }
  return std::shared_ptr<const Mapping>(std::move(mapping));
}

Result<std::shared_ptr<const Mapping>> load_mapping(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::not_found(path + ": cannot open the mapping file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_mapping(buffer.str(), path);
}

}  // namespace cramq::btcpp
