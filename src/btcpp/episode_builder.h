// Behaviour-tree transitions -> the records of one episode (the mapping of docs/btcpp.md), and the
// log::Reader that hands them to the importer. Internal to src/btcpp.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "cramq/log/reader.h"
#include "mapping.h"
#include "tree_xml.h"

namespace cramq::btcpp {

// BT::NodeStatus.
enum class NodeStatus : std::uint8_t { kIdle = 0, kRunning = 1, kSuccess = 2, kFailure = 3, kSkipped = 4 };

struct BuiltEpisode {
  log::EpisodeHeader header;
  std::vector<std::string> symbols;  // by SymbolId (0 unused)
  std::vector<log::TermDef> terms;   // by TermId (0 unused)
  std::vector<log::Record> records;
  log::ReadStats stats;
  std::vector<std::string> notes;                                  // import summary lines
  std::vector<std::pair<std::uint64_t, std::string>> truncations;  // (offset, reason) for the Reporter
  std::uint64_t tasks = 0;                                         // activations
  std::uint64_t tasks_open = 0;  // activations that never reached SUCCESS, FAILURE, SKIPPED or a halt
};

class EpisodeBuilder {
 public:
  EpisodeBuilder(const Tree& tree, const Mapping* mapping);

  // One transition at `t` ns since the episode's start. `extra` is SqliteLogger's extra_data ("" for a
  // .btlog). Transitions must come in file order.
  void transition(TimeNs t, std::uint16_t uid, NodeStatus status, std::string_view extra);

  // Ends the episode: counts what is left open, fills stats and notes. `torn` marks a file that ended
  // inside a transition (or lost its last ones) even when every task ended.
  BuiltEpisode finish(bool torn);

  BuiltEpisode& episode() { return out_; }

 private:
  struct Activation {
    log::TaskId task = 0;
    bool open = false;   // between leaving IDLE and the reset to IDLE
    bool ended = false;  // reached an outcome (a TaskEnd was emitted)
    NodeStatus status = NodeStatus::kIdle;
    // This activation's input port values when extra_data changed them; else the node's (ports_of).
    bool own_ports = false;
    std::vector<PortValue> ports;
  };
  // Heterogeneous lookup: interning a name does not build a string to look it up.
  struct TextHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view text) const { return std::hash<std::string_view>{}(text); }
  };
  using TextMap = std::unordered_map<std::string, std::uint32_t, TextHash, std::equal_to<>>;
  // A ground term built from a template: kept as text key + TermId, with its structure for matching.
  struct Ground {
    TermTemplate::Kind kind = TermTemplate::Kind::kAtom;  // kAtom, kInteger, kString or kCompound
    std::string text;
    std::int64_t integer = 0;
    std::vector<Ground> args;
  };

  const std::vector<PortValue>& ports_of(std::size_t node, const Activation& a) const {
    return a.own_ports ? a.ports : tree_.nodes[node].ports;
  }
  log::SymbolId symbol(std::string_view text);
  log::TermId term(const Ground& g);
  log::TermId atom(std::string_view text);
  bool instantiate(const TermTemplate& t, const std::vector<PortValue>& ports, Ground& out);
  static bool matches(const TermTemplate& pattern, const std::vector<PortValue>& ports, const Ground& g,
                      const EpisodeBuilder& self);
  static Ground value_term(const std::string& value);
  void begin(std::size_t node, Activation& a, TimeNs t, std::string_view extra);
  void end(std::size_t node, Activation& a, log::TaskStatus outcome, TimeNs t, std::string_view extra);
  void apply_effects(std::size_t node, const Activation& a, TimeNs t);

  const Tree& tree_;
  const Mapping* mapping_;
  BuiltEpisode out_;
  std::vector<Activation> state_;            // by node index
  std::vector<std::uint32_t> activations_;   // by node index: activations so far
  std::vector<log::SymbolId> node_symbols_;  // by node index: its registration ID's symbol, 0 until used
  std::vector<const NodeMapping*> node_mappings_;  // by node index: its mapping entry, or null
  TextMap symbol_ids_;
  TextMap term_ids_;                    // by a key of the term's kind and parts (term())
  std::string key_;                     // term()'s key, reused
  std::vector<log::TermId> arg_stack_;  // term()'s argument ids, a frame per level of its recursion
  std::vector<std::pair<Ground, log::TermId>> open_occasions_;
  std::vector<char> unresolved_seen_;  // by node index * ports: counted once per node and port
  std::uint64_t unresolved_ = 0;
  std::string unresolved_example_;
  std::uint64_t unknown_uids_ = 0;
  std::uint64_t events_ = 0;
  TimeNs last_t_ = 0;
};

// The episode as a log::Reader (records from memory; the reporter hears the truncations).
std::unique_ptr<log::Reader> make_reader(BuiltEpisode episode, log::Reporter* reporter);

// A version-8 name-based UUID from the key that is `parts` one after the other (two FNV-1a hashes).
log::Uuid name_uuid(std::initializer_list<std::string_view> parts);

}  // namespace cramq::btcpp
