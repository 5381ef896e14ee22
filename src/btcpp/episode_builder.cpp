#include "episode_builder.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <span>
#include <utility>

#include <nlohmann/json.hpp>

namespace cramq::btcpp {

namespace {

// Activation k of node uid u is task (u << 32) | k: the log id names the node and the activation.
log::TaskId task_id(std::uint16_t uid, std::uint32_t activation) {
  return (static_cast<log::TaskId>(uid) << 32) | activation;
}

}  // namespace

log::Uuid name_uuid(std::initializer_list<std::string_view> parts) {
  // FNV-1a from two offset bases, in one pass over the parts: the key holds the whole tree XML.
  constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  std::uint64_t h[2] = {0xcbf29ce484222325ULL, 0x84222325cbf29ce4ULL};
  for (std::string_view part : parts) {
    const auto* p = reinterpret_cast<const unsigned char*>(part.data());
    const std::size_t n = part.size();
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      for (std::size_t j = 0; j < 4; ++j) {
        h[0] = (h[0] ^ p[i + j]) * kPrime;
        h[1] = (h[1] ^ p[i + j]) * kPrime;
      }
    }
    for (; i < n; ++i) {
      h[0] = (h[0] ^ p[i]) * kPrime;
      h[1] = (h[1] ^ p[i]) * kPrime;
    }
  }
  log::Uuid uuid{};
  for (std::size_t b = 0; b < 16; ++b) uuid[b] = static_cast<std::uint8_t>(h[b / 8] >> (8 * (b % 8)));
  uuid[6] = static_cast<std::uint8_t>((uuid[6] & 0x0f) | 0x80);
  uuid[8] = static_cast<std::uint8_t>((uuid[8] & 0x3f) | 0x80);
  return uuid;
}

EpisodeBuilder::EpisodeBuilder(const Tree& tree, const Mapping* mapping)
    : tree_(tree),
      mapping_(mapping),
      state_(tree.nodes.size()),
      activations_(tree.nodes.size(), 0),
      node_symbols_(tree.nodes.size(), 0),
      node_mappings_(tree.nodes.size(), nullptr) {
  if (mapping != nullptr) {
    for (std::size_t n = 0; n < tree.nodes.size(); ++n) {
      auto it = mapping->nodes.find(tree.nodes[n].id);
      if (it != mapping->nodes.end()) node_mappings_[n] = &it->second;
    }
  }
  out_.symbols.emplace_back();
  out_.terms.emplace_back();
  std::size_t ports = 0;
  for (const TreeNode& node : tree.nodes) ports = std::max(ports, node.ports.size());
  unresolved_seen_.assign(tree.nodes.size() * (ports + 1), 0);
}

log::SymbolId EpisodeBuilder::symbol(std::string_view text) {
  auto it = symbol_ids_.find(text);
  if (it != symbol_ids_.end()) return it->second;
  const auto id = static_cast<log::SymbolId>(out_.symbols.size());
  symbol_ids_.emplace(std::string(text), id);
  out_.symbols.emplace_back(text);
  out_.records.emplace_back(log::SymbolDef{id, std::string(text)});
  return id;
}

namespace {

// Fixed-width parts after a kind letter: the key of a term is unique to it (term()).
template <typename T>
void append_bytes(std::string& key, T value) {
  key.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// extra_data as SqliteLogger users attach it: an object whose values are strings, "ports" an object
// of strings. parse_flat reads that much without building a json value; it returns false for anything
// else (a number, an escape, a byte outside ASCII, nesting, a repeated key, bad JSON), which then goes
// to nlohmann::json, so that every text reads as nlohmann::json reads it. Fields come sorted by key,
// as nlohmann::json's std::map hands them out.
using Fields = std::vector<std::pair<std::string_view, std::string_view>>;
struct FlatObject {
  Fields fields;  // "ports", when an object, is here with an empty value
  bool has_ports = false;
  Fields ports;
};

class FlatParser {
 public:
  explicit FlatParser(std::string_view text) : text_(text) {}

  bool object(FlatObject& out) {
    if (!members(out.fields, &out)) return false;
    space();
    return at_ == text_.size() && sorted_unique(out.fields) && sorted_unique(out.ports);
  }

 private:
  void space() {
    while (at_ < text_.size() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r'))
      ++at_;
  }
  bool take(char c) {
    space();
    if (at_ >= text_.size() || text_[at_] != c) return false;
    ++at_;
    return true;
  }
  bool peek(char c) {
    space();
    return at_ < text_.size() && text_[at_] == c;
  }
  bool string(std::string_view& out) {
    if (!take('"')) return false;
    const std::size_t begin = at_;
    for (; at_ < text_.size(); ++at_) {
      const auto c = static_cast<unsigned char>(text_[at_]);
      if (c == '"') {
        out = text_.substr(begin, at_ - begin);
        ++at_;
        return true;
      }
      if (c == '\\' || c < 0x20 || c >= 0x80) return false;
    }
    return false;
  }
  // `{ "k": "v", ... }`; with `top`, a "ports" member may be an object of strings.
  bool members(Fields& fields, FlatObject* top) {
    if (!take('{')) return false;
    if (take('}')) return true;
    do {
      std::string_view key, value;
      if (!string(key) || !take(':')) return false;
      if (top != nullptr && key == "ports" && peek('{')) {
        if (!members(top->ports, nullptr)) return false;
        top->has_ports = true;
      } else if (!string(value)) {
        return false;
      }
      fields.emplace_back(key, value);
    } while (take(','));
    return take('}');
  }
  static bool sorted_unique(Fields& fields) {
    std::sort(fields.begin(), fields.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 1; i < fields.size(); ++i) {
      if (fields[i - 1].first == fields[i].first) return false;
    }
    return true;
  }

  std::string_view text_;
  std::size_t at_ = 0;
};

// Sets port `name` of an activation's values (a value from extra_data is resolved).
void set_port(std::vector<PortValue>& ports, const std::string& name, std::string text) {
  auto it = std::find_if(ports.begin(), ports.end(), [&name](const PortValue& p) { return p.name == name; });
  if (it == ports.end()) {
    ports.push_back(PortValue{name, std::move(text), false});
  } else {
    it->value = std::move(text);
    it->unresolved = false;
  }
}

}  // namespace

log::TermId EpisodeBuilder::atom(std::string_view text) {
  Ground g;
  g.text = std::string(text);
  return term(g);
}

log::TermId EpisodeBuilder::term(const Ground& g) {
  // The functor's symbol, then the arguments' terms (the order of their definitions in the log), then
  // the key: the arguments' own keys reuse key_.
  log::SymbolId sym = 0;
  if (g.kind == TermTemplate::Kind::kCompound || g.kind == TermTemplate::Kind::kAtom) sym = symbol(g.text);
  // The arguments' ids on a stack shared by the recursion: no allocation per compound.
  const std::size_t base = arg_stack_.size();
  if (g.kind == TermTemplate::Kind::kCompound) {
    for (const Ground& arg : g.args) {
      const log::TermId id = term(arg);
      arg_stack_.push_back(id);
    }
  }
  const auto args = std::span<const log::TermId>(arg_stack_).subspan(base);
  key_.clear();
  switch (g.kind) {
    case TermTemplate::Kind::kInteger:
      key_.push_back('i');
      append_bytes(key_, g.integer);
      break;
    case TermTemplate::Kind::kString:
      key_.push_back('s');
      key_ += g.text;
      break;
    case TermTemplate::Kind::kCompound:
      key_.push_back('c');
      append_bytes(key_, sym);
      for (log::TermId id : args) append_bytes(key_, id);
      break;
    default:
      key_.push_back('a');
      append_bytes(key_, sym);
      break;
  }
  auto it = term_ids_.find(std::string_view(key_));
  if (it != term_ids_.end()) {
    arg_stack_.resize(base);
    return it->second;
  }
  log::TermDef def{};
  def.id = static_cast<log::TermId>(out_.terms.size());
  switch (g.kind) {
    case TermTemplate::Kind::kInteger:
      def.kind = TermKind::kInteger;
      def.int_value = g.integer;
      break;
    case TermTemplate::Kind::kString:
      def.kind = TermKind::kString;
      def.text = g.text;
      break;
    case TermTemplate::Kind::kCompound:
      def.kind = TermKind::kCompound;
      def.symbol = sym;
      def.args.assign(args.begin(), args.end());
      break;
    default:
      def.kind = TermKind::kAtom;
      def.symbol = sym;
      break;
  }
  arg_stack_.resize(base);
  term_ids_.emplace(key_, def.id);
  out_.terms.push_back(def);
  out_.records.emplace_back(std::move(def));
  return out_.terms.back().id;
}

// A port value as a term: an integer when it reads as one, otherwise an atom of its text (object and
// place names are what ports carry); an unresolved reference stays the atom "{key}".
EpisodeBuilder::Ground EpisodeBuilder::value_term(const std::string& value) {
  Ground g;
  std::int64_t number = 0;
  const char* end = value.data() + value.size();
  auto [ptr, ec] = std::from_chars(value.data(), end, number);
  if (!value.empty() && ec == std::errc() && ptr == end) {
    g.kind = TermTemplate::Kind::kInteger;
    g.integer = number;
  } else {
    g.text = value;
  }
  return g;
}

bool EpisodeBuilder::instantiate(const TermTemplate& t, const std::vector<PortValue>& ports, Ground& out) {
  switch (t.kind) {
    case TermTemplate::Kind::kPort: {
      for (const PortValue& port : ports) {
        if (port.name == t.text) {
          out = value_term(port.value);
          return true;
        }
      }
      out = value_term("{" + t.text + "}");  // the node has no such port: kept as the reference
      return true;
    }
    case TermTemplate::Kind::kAny:
      return false;
    case TermTemplate::Kind::kCompound:
      out.kind = t.kind;
      out.text = t.text;
      out.args.resize(t.args.size());
      for (std::size_t i = 0; i < t.args.size(); ++i) {
        if (!instantiate(t.args[i], ports, out.args[i])) return false;
      }
      return true;
    default:
      out.kind = t.kind;
      out.text = t.text;
      out.integer = t.integer;
      return true;
  }
}

bool EpisodeBuilder::matches(const TermTemplate& pattern, const std::vector<PortValue>& ports,
                             const Ground& g, const EpisodeBuilder& self) {
  switch (pattern.kind) {
    case TermTemplate::Kind::kAny:
      return true;
    case TermTemplate::Kind::kPort: {
      Ground value;
      const_cast<EpisodeBuilder&>(self).instantiate(pattern, ports, value);
      return value.kind == g.kind && value.text == g.text && value.integer == g.integer;
    }
    case TermTemplate::Kind::kCompound:
      if (g.kind != pattern.kind || g.text != pattern.text || g.args.size() != pattern.args.size())
        return false;
      for (std::size_t i = 0; i < g.args.size(); ++i) {
        if (!matches(pattern.args[i], ports, g.args[i], self)) return false;
      }
      return true;
    default:
      return g.kind == pattern.kind && g.text == pattern.text && g.integer == pattern.integer;
  }
}

void EpisodeBuilder::begin(std::size_t n, Activation& a, TimeNs t, std::string_view extra) {
  const TreeNode& node = tree_.nodes[n];
  a = Activation{};
  a.task = task_id(node.uid, ++activations_[n]);
  a.open = true;
  ++out_.tasks;
  // Port values: SqliteLogger's extra_data "ports" when the user attached them, else the XML's (not
  // copied: most activations keep them).
  if (!extra.empty() && extra.find("\"ports\"") != std::string_view::npos) {
    FlatObject flat;
    if (FlatParser(extra).object(flat)) {
      if (flat.has_ports) {
        a.own_ports = true;
        a.ports = node.ports;
        for (const auto& [name, text] : flat.ports) set_port(a.ports, std::string(name), std::string(text));
      }
    } else {
      nlohmann::json json = nlohmann::json::parse(extra, nullptr, /*allow_exceptions=*/false);
      if (!json.is_discarded() && json.is_object() && json.contains("ports") && json["ports"].is_object()) {
        a.own_ports = true;
        a.ports = node.ports;
        for (auto& [name, value] : json["ports"].items()) {
          set_port(a.ports, name, value.is_string() ? value.get<std::string>() : value.dump());
        }
      }
    }
  }
  const std::vector<PortValue>& ports = ports_of(n, a);
  for (std::size_t p = 0; p < ports.size() && p < node.ports.size(); ++p) {
    if (!ports[p].unresolved) continue;
    char& seen = unresolved_seen_[n * (unresolved_seen_.size() / tree_.nodes.size()) + p];
    if (seen) continue;
    seen = 1;
    if (unresolved_++ == 0) unresolved_example_ = node.path + " " + ports[p].name + "=" + ports[p].value;
  }

  log::TaskId parent = log::kNoTask;
  if (node.parent >= 0) {
    const Activation& up = state_[static_cast<std::size_t>(node.parent)];
    if (up.open) parent = up.task;
  }
  log::TermId goal = log::kNoTerm;
  const NodeMapping* mapped = node_mappings_[n];
  if (mapped != nullptr && mapped->goal) {
    Ground g;
    if (instantiate(*mapped->goal, ports, g)) goal = term(g);
  }
  log::SymbolId& name = node_symbols_[n];
  if (name == 0) name = symbol(node.id);
  out_.records.emplace_back(log::TaskBegin{a.task, parent, name, goal, t});
}

void EpisodeBuilder::apply_effects(std::size_t n, const Activation& a, TimeNs t) {
  const NodeMapping* mapped = node_mappings_[n];
  if (mapped == nullptr) return;
  // Deletes first, then adds: "-Loc(Robot, _)" and "+Loc(Robot, {goal})" in either order move the robot.
  const std::vector<PortValue>& ports = ports_of(n, a);
  for (const Effect& effect : mapped->effects) {
    if (effect.add) continue;
    for (std::size_t i = 0; i < open_occasions_.size();) {
      if (matches(effect.term, ports, open_occasions_[i].first, *this)) {
        out_.records.emplace_back(log::OccasionEnd{open_occasions_[i].second, t});
        open_occasions_.erase(open_occasions_.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
  }
  for (const Effect& effect : mapped->effects) {
    if (!effect.add) continue;
    Ground g;
    if (!instantiate(effect.term, ports, g)) continue;
    const log::TermId id = term(g);
    bool held = false;
    for (const auto& open : open_occasions_) held = held || open.second == id;
    if (held) continue;
    out_.records.emplace_back(log::OccasionBegin{id, t});
    open_occasions_.emplace_back(std::move(g), id);
  }
}

void EpisodeBuilder::end(std::size_t n, Activation& a, log::TaskStatus outcome, TimeNs t,
                         std::string_view extra) {
  a.ended = true;
  if (outcome == log::TaskStatus::kFailed) {
    const std::string& error_key = mapping_ != nullptr ? mapping_->error_key : std::string("error");
    log::Failure failure;
    failure.failure = a.task;  // one failure per activation at most
    failure.task = a.task;
    failure.t = t;
    std::string cls = "Failure";
    std::vector<std::pair<std::string, Ground>> attributes;
    FlatObject flat;
    if (!extra.empty() && FlatParser(extra).object(flat)) {
      for (const auto& [key, value] : flat.fields) {
        if (key == "ports") continue;
        if (key == error_key) {
          cls = std::string(value);
          continue;
        }
        Ground g;
        g.text = std::string(value);
        attributes.emplace_back(std::string(key), std::move(g));
      }
    } else if (!extra.empty()) {
      nlohmann::json json = nlohmann::json::parse(extra, nullptr, /*allow_exceptions=*/false);
      if (!json.is_discarded() && json.is_object()) {
        for (auto& [key, value] : json.items()) {
          if (key == "ports") continue;
          if (key == error_key && value.is_string()) {
            cls = value.get<std::string>();
            continue;
          }
          Ground g;
          if (value.is_string()) {
            g.text = value.get<std::string>();
          } else if (value.is_number_integer()) {
            g.kind = TermTemplate::Kind::kInteger;
            g.integer = value.get<std::int64_t>();
          } else {
            g.kind = TermTemplate::Kind::kString;
            g.text = value.dump();
          }
          attributes.emplace_back(key, std::move(g));
        }
      }
    }
    // The failing activation's port values are attributes too (FailureAttribute(e, object, Cup1)).
    for (const PortValue& port : ports_of(n, a)) {
      bool taken = false;
      for (const auto& attribute : attributes) taken = taken || attribute.first == port.name;
      if (!taken) attributes.emplace_back(port.name, value_term(port.value));
    }
    failure.class_name = symbol(cls);
    for (const auto& [name, value] : attributes) {
      const log::SymbolId name_id = symbol(name);
      failure.attributes.push_back(log::FailureAttribute{name_id, term(value)});
    }
    out_.records.emplace_back(std::move(failure));
  }
  if (outcome == log::TaskStatus::kDone) apply_effects(n, a, t);
  out_.records.emplace_back(log::TaskEnd{a.task, outcome, log::kNoTerm, t});
}

void EpisodeBuilder::transition(TimeNs t, std::uint16_t uid, NodeStatus status, std::string_view extra) {
  const int index = tree_.index(uid);
  if (index < 0) {
    ++unknown_uids_;
    return;
  }
  last_t_ = std::max(last_t_, t);
  const auto n = static_cast<std::size_t>(index);
  Activation& a = state_[n];
  if (status == NodeStatus::kIdle) {
    if (!a.open) return;
    // A reset: after an outcome it only closes the activation; a RUNNING node reset is a halt.
    if (!a.ended) end(n, a, log::TaskStatus::kEvaporated, t, {});
    a.open = false;
    a.status = status;
    return;
  }
  if (!a.open || a.ended) {
    if (a.open && a.ended && status == a.status) return;  // the same outcome reported again
    begin(n, a, t, extra);
  }
  switch (status) {
    case NodeStatus::kRunning:
      if (a.status != NodeStatus::kRunning) {
        out_.records.emplace_back(log::TaskStatusChange{a.task, log::TaskStatus::kActive, t});
      }
      break;
    case NodeStatus::kSuccess:
      end(n, a, log::TaskStatus::kDone, t, extra);
      break;
    case NodeStatus::kFailure:
      end(n, a, log::TaskStatus::kFailed, t, extra);
      break;
    default:
      end(n, a, log::TaskStatus::kSkipped, t, extra);
      break;
  }
  a.status = status;
}

BuiltEpisode EpisodeBuilder::finish(bool torn) {
  for (const Activation& a : state_) {
    if (a.open && !a.ended) ++out_.tasks_open;
  }
  if (out_.tasks_open > 0) {
    out_.notes.push_back(std::to_string(out_.tasks_open) + " of " + std::to_string(out_.tasks) +
                         " tasks left open: the file ends before they did (no outcome, no halt)");
  }
  if (unresolved_ > 0) {
    out_.notes.push_back(std::to_string(unresolved_) +
                         " port values imported as the blackboard references the tree XML leaves unresolved "
                         "(first: " +
                         unresolved_example_ + ")");
  }
  if (unknown_uids_ > 0) {
    out_.notes.push_back(std::to_string(unknown_uids_) +
                         " transitions of node uids not in the tree XML skipped");
  }
  std::uint64_t events = 0;
  for (const log::Record& r : out_.records) {
    if (!std::holds_alternative<log::SymbolDef>(r) && !std::holds_alternative<log::TermDef>(r)) ++events;
  }
  out_.stats.integrity = torn || out_.tasks_open > 0 ? log::Integrity::kTruncated : log::Integrity::kComplete;
  out_.stats.records = out_.records.size();
  out_.stats.events = events;
  out_.stats.chunks_read = 1;
  out_.stats.last_time = last_t_;
  return std::move(out_);
}

namespace {

class MemoryReader : public log::Reader {
 public:
  MemoryReader(BuiltEpisode episode, log::Reporter* reporter) : e_(std::move(episode)), reporter_(reporter) {}

  const log::EpisodeHeader& header() const override { return e_.header; }

  Result<bool> next(log::Record& record) override {
    if (next_ == 0 && reporter_ != nullptr) {
      for (const auto& [offset, reason] : e_.truncations) reporter_->truncated(offset, reason);
    }
    if (next_ >= e_.records.size()) return false;
    record = std::move(e_.records[next_++]);
    return true;
  }

  std::string_view symbol(log::SymbolId id) const override {
    return id < e_.symbols.size() ? std::string_view(e_.symbols[id]) : std::string_view();
  }

  Term term(log::TermId id) const override {
    if (id == 0 || id >= e_.terms.size()) return Term::atom("");
    const log::TermDef& def = e_.terms[id];
    switch (def.kind) {
      case TermKind::kInteger:
        return Term::integer(def.int_value);
      case TermKind::kString:
        return Term::string(def.text);
      case TermKind::kCompound: {
        std::vector<Term> args;
        for (log::TermId arg : def.args) args.push_back(term(arg));
        return Term::compound(symbol(def.symbol), std::move(args));
      }
      default:
        return Term::atom(symbol(def.symbol));
    }
  }

  const log::TermDef* term_def(log::TermId id) const override {
    return id > 0 && id < e_.terms.size() ? &e_.terms[id] : nullptr;
  }

  const log::ReadStats& stats() const override { return e_.stats; }

 private:
  BuiltEpisode e_;
  log::Reporter* reporter_;
  std::size_t next_ = 0;
};

}  // namespace

std::unique_ptr<log::Reader> make_reader(BuiltEpisode episode, log::Reporter* reporter) {
  return std::make_unique<MemoryReader>(std::move(episode), reporter);
}

}  // namespace cramq::btcpp
