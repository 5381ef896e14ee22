// The mapping file of `cramq import --map` (docs/btcpp.md): per node registration ID a goal template
// and STRIPS-style effect templates over the node's port values. Internal to src/btcpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "cramq/btcpp/btcpp.h"

namespace cramq::btcpp {

// A term with holes: `{port}` is the node's port value, `_` (deletes only) matches anything.
struct TermTemplate {
  enum class Kind : std::uint8_t { kAtom, kInteger, kString, kCompound, kPort, kAny };
  Kind kind = Kind::kAtom;
  std::string text;  // atom name, functor, string contents, port name
  std::int64_t integer = 0;
  std::vector<TermTemplate> args;
};

struct Effect {
  bool add = true;  // "+T" adds occasion T when the node succeeds, "-T" ends every open match of T
  TermTemplate term;
};

struct NodeMapping {
  std::optional<TermTemplate> goal;
  std::vector<Effect> effects;
};

struct Mapping {
  std::string error_key = "error";  // the extra_data field that names a failure's class
  std::unordered_map<std::string, NodeMapping> nodes;
};

// Parses "Achieve(Loc(Robot, {goal}))". On error returns false with `error` and the offset in `text`.
bool parse_template(const std::string& text, bool allow_any, TermTemplate& out, std::string& error,
                    std::size_t& offset);

}  // namespace cramq::btcpp
