#include "episode_builder.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <utility>

#include <nlohmann/json.hpp>

namespace cramq::btcpp {

namespace {

// Activation k of node uid u is task (u << 32) | k: the log id names the node and the activation.
log::TaskId task_id(std::uint16_t uid, std::uint32_t activation) {
  return (static_cast<log::TaskId>(uid) << 32) | activation;
}

std::uint64_t fnv1a(std::string_view text, std::uint64_t h) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace

log::Uuid name_uuid(std::string_view key) {
  const std::uint64_t h[2] = {fnv1a(key, 0xcbf29ce484222325ULL), fnv1a(key, 0x84222325cbf29ce4ULL)};
  log::Uuid uuid{};
  for (std::size_t i = 0; i < 16; ++i) uuid[i] = static_cast<std::uint8_t>(h[i / 8] >> (8 * (i % 8)));
  uuid[6] = static_cast<std::uint8_t>((uuid[6] & 0x0f) | 0x80);
  uuid[8] = static_cast<std::uint8_t>((uuid[8] & 0x3f) | 0x80);
  return uuid;
}

EpisodeBuilder::EpisodeBuilder(const Tree& tree, const Mapping* mapping)
    : tree_(tree), mapping_(mapping), state_(tree.nodes.size()), activations_(tree.nodes.size(), 0) {
  out_.symbols.emplace_back();
  out_.terms.emplace_back();
  std::size_t ports = 0;
  for (const TreeNode& node : tree.nodes) ports = std::max(ports, node.ports.size());
  unresolved_seen_.assign(tree.nodes.size() * (ports + 1), 0);
}

log::SymbolId EpisodeBuilder::symbol(std::string_view text) {
  auto [it, inserted] = symbol_ids_.try_emplace(std::string(text), 0);
  if (inserted) {
    it->second = static_cast<log::SymbolId>(out_.symbols.size());
    out_.symbols.emplace_back(text);
    out_.records.emplace_back(log::SymbolDef{it->second, std::string(text)});
  }
  return it->second;
}

log::TermId EpisodeBuilder::atom(std::string_view text) {
  Ground g;
  g.text = std::string(text);
  return term(g);
}

log::TermId EpisodeBuilder::term(const Ground& g) {
  log::TermDef def{};
  std::string key;
  switch (g.kind) {
    case TermTemplate::Kind::kInteger:
      def.kind = TermKind::kInteger;
      def.int_value = g.integer;
      key = "i" + std::to_string(g.integer);
      break;
    case TermTemplate::Kind::kString:
      def.kind = TermKind::kString;
      def.text = g.text;
      key = "s" + g.text;
      break;
    case TermTemplate::Kind::kCompound: {
      def.kind = TermKind::kCompound;
      def.symbol = symbol(g.text);
      key = "c" + std::to_string(def.symbol);
      for (const Ground& arg : g.args) {
        const log::TermId id = term(arg);
        def.args.push_back(id);
        key += "," + std::to_string(id);
      }
      break;
    }
    default:
      def.kind = TermKind::kAtom;
      def.symbol = symbol(g.text);
      key = "a" + std::to_string(def.symbol);
      break;
  }
  auto [it, inserted] = term_ids_.try_emplace(std::move(key), 0);
  if (inserted) {
    it->second = static_cast<log::TermId>(out_.terms.size());
    def.id = it->second;
    out_.terms.push_back(def);
    out_.records.emplace_back(std::move(def));
  }
  return it->second;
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
  // Port values: SqliteLogger's extra_data "ports" when the user attached them, else the XML's.
  a.ports = node.ports;
  if (!extra.empty() && extra.find("\"ports\"") != std::string_view::npos) {
    nlohmann::json json = nlohmann::json::parse(extra, nullptr, /*allow_exceptions=*/false);
    if (!json.is_discarded() && json.is_object() && json.contains("ports") && json["ports"].is_object()) {
      for (auto& item : json["ports"].items()) {
        // Not a structured binding: clang before 16 cannot capture one in the lambda below.
        const std::string name = item.key();
        const nlohmann::json& value = item.value();
        const std::string text = value.is_string() ? value.get<std::string>() : value.dump();
        auto it =
            std::find_if(a.ports.begin(), a.ports.end(), [&](const PortValue& p) { return p.name == name; });
        if (it == a.ports.end()) {
          a.ports.push_back(PortValue{name, text, false});
        } else {
          it->value = text;
          it->unresolved = false;
        }
      }
    }
  }
  for (std::size_t p = 0; p < a.ports.size() && p < node.ports.size(); ++p) {
    if (!a.ports[p].unresolved) continue;
    char& seen = unresolved_seen_[n * (unresolved_seen_.size() / tree_.nodes.size()) + p];
    if (seen) continue;
    seen = 1;
    if (unresolved_++ == 0) unresolved_example_ = node.path + " " + a.ports[p].name + "=" + a.ports[p].value;
  }

  log::TaskId parent = log::kNoTask;
  if (node.parent >= 0) {
    const Activation& up = state_[static_cast<std::size_t>(node.parent)];
    if (up.open) parent = up.task;
  }
  log::TermId goal = log::kNoTerm;
  if (mapping_ != nullptr) {
    auto it = mapping_->nodes.find(node.id);
    if (it != mapping_->nodes.end() && it->second.goal) {
      Ground g;
      if (instantiate(*it->second.goal, a.ports, g)) goal = term(g);
    }
  }
  out_.records.emplace_back(log::TaskBegin{a.task, parent, symbol(node.id), goal, t});
}

void EpisodeBuilder::apply_effects(std::size_t n, const Activation& a, TimeNs t) {
  if (mapping_ == nullptr) return;
  auto it = mapping_->nodes.find(tree_.nodes[n].id);
  if (it == mapping_->nodes.end()) return;
  // Deletes first, then adds: "-Loc(Robot, _)" and "+Loc(Robot, {goal})" in either order move the robot.
  for (const Effect& effect : it->second.effects) {
    if (effect.add) continue;
    for (std::size_t i = 0; i < open_occasions_.size();) {
      if (matches(effect.term, a.ports, open_occasions_[i].first, *this)) {
        out_.records.emplace_back(log::OccasionEnd{open_occasions_[i].second, t});
        open_occasions_.erase(open_occasions_.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
  }
  for (const Effect& effect : it->second.effects) {
    if (!effect.add) continue;
    Ground g;
    if (!instantiate(effect.term, a.ports, g)) continue;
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
    if (!extra.empty()) {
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
    for (const PortValue& port : a.ports) {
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
