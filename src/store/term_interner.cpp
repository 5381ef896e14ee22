#include "term_interner.h"

#include <bit>
#include <cstring>

#include "cramq/core/quote.h"

namespace cramq::store {

namespace {

constexpr std::size_t kMaxIdGap = 1 << 20;

std::string pose_text(const Pose& p) {
  const double numbers[] = {p.position.x(),    p.position.y(),    p.position.z(),   p.orientation.w(),
                            p.orientation.x(), p.orientation.y(), p.orientation.z()};
  std::string out = "Pose(";
  for (int i = 0; i < 7; ++i) {
    if (i) out += ", ";
    out += format_float(numbers[i]);
  }
  out += ')';
  return out;
}

}  // namespace

Status TermInterner::prepare(sqlite3* db) {
  CRAMQ_RETURN_IF_ERROR(find_.prepare(db, "SELECT term FROM terms WHERE key = ?1"));
  CRAMQ_RETURN_IF_ERROR(insert_.prepare(
      db,
      "INSERT INTO terms (term, kind, functor, arity, ival, fval, text, key) VALUES (?1, ?2, ?3, ?4, ?5, "
      "?6, ?7, ?8)"));
  CRAMQ_RETURN_IF_ERROR(
      insert_arg_.prepare(db, "INSERT INTO term_args (term, pos, arg) VALUES (?1, ?2, ?3)"));
  CRAMQ_RETURN_IF_ERROR(insert_pose_.prepare(
      db, "INSERT INTO term_poses (term, x, y, z, qw, qx, qy, qz) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)"));
  return Status::ok();
}

void TermInterner::begin_log(std::int64_t episode, std::int64_t next_term) {
  terms_.clear();
  symbol_atoms_.clear();
  episode_ = episode;
  next_term_ = next_term;
  inserted_ = 0;
}

Result<std::int64_t> TermInterner::find_or_insert(const std::string& key, const NewTerm& term,
                                                  std::string& text, const std::vector<std::int64_t>* args,
                                                  const Pose* pose) {
  find_.bind_static_blob(1, key);
  Result<bool> found = find_.step();
  if (!found) return found.status();
  if (*found) {
    std::int64_t id = find_.column_int(0);
    find_.reset();
    if (term.kind == TermKind::kDesignator) text = "Desig#" + std::to_string(id);
    return id;
  }
  find_.reset();

  const std::int64_t id = next_term_++;
  if (term.kind == TermKind::kDesignator) text = "Desig#" + std::to_string(id);
  insert_.bind(1, id);
  insert_.bind(2, static_cast<std::int64_t>(term.kind));
  if (term.has_functor) {
    insert_.bind_static_text(3, term.functor);
  } else {
    insert_.bind_null(3);
  }
  insert_.bind(4, term.arity);
  if (term.has_ival) {
    insert_.bind(5, term.ival);
  } else {
    insert_.bind_null(5);
  }
  if (term.has_fval) {
    insert_.bind(6, term.fval);
  } else {
    insert_.bind_null(6);
  }
  insert_.bind_static_text(7, text);
  insert_.bind_static_blob(8, key);
  CRAMQ_RETURN_IF_ERROR(insert_.run());
  if (args != nullptr) {
    for (std::size_t i = 0; i < args->size(); ++i) {
      insert_arg_.bind(1, id);
      insert_arg_.bind(2, static_cast<std::int64_t>(i));
      insert_arg_.bind(3, (*args)[i]);
      CRAMQ_RETURN_IF_ERROR(insert_arg_.run());
    }
  }
  if (pose != nullptr) {
    insert_pose_.bind(1, id);
    const double numbers[] = {pose->position.x(),    pose->position.y(),    pose->position.z(),
                              pose->orientation.w(), pose->orientation.x(), pose->orientation.y(),
                              pose->orientation.z()};
    for (int i = 0; i < 7; ++i) insert_pose_.bind(2 + i, numbers[i]);
    CRAMQ_RETURN_IF_ERROR(insert_pose_.run());
  }
  ++inserted_;
  return id;
}

Status TermInterner::define(const log::TermDef& def, std::string_view symbol_text) {
  // Ids come from the log's interning, which numbers densely from 1; a huge id is a bad log, and must
  // not make us allocate gigabytes.
  if (def.id > terms_.size() + kMaxIdGap) {
    return Status::invalid_argument("term id " + std::to_string(def.id) + " is implausibly large");
  }
  std::string key;
  std::string text;
  NewTerm fields{def.kind, {}, false, 0, false, 0, false, 0.0};
  std::vector<std::int64_t> args;
  const Pose* pose = nullptr;
  switch (def.kind) {
    case TermKind::kAtom:
      key = atom_key(TermKind::kAtom, symbol_text);
      text = quote_atom(symbol_text);
      fields.functor = symbol_text;
      fields.has_functor = true;
      break;
    case TermKind::kString:
      key = atom_key(TermKind::kString, def.text);
      text = quote_string(def.text);
      fields.functor = def.text;
      fields.has_functor = true;
      break;
    case TermKind::kInteger:
      key = integer_key(def.int_value);
      text = std::to_string(def.int_value);
      fields.has_ival = true;
      fields.ival = def.int_value;
      fields.has_fval = true;
      fields.fval = static_cast<double>(def.int_value);
      break;
    case TermKind::kFloat:
      key = float_key(def.float_value);
      text = format_float(def.float_value);
      fields.has_fval = true;
      fields.fval = def.float_value;
      break;
    case TermKind::kCompound: {
      args.reserve(def.args.size());
      text = quote_atom(symbol_text);
      text += '(';
      for (std::size_t i = 0; i < def.args.size(); ++i) {
        const log::TermId arg = def.args[i];
        if (term(arg) == 0) {
          return Status::invalid_argument("term " + std::to_string(def.id) + " uses undefined term " +
                                          std::to_string(arg));
        }
        args.push_back(term(arg));
        if (i) text += ", ";
        text += terms_[arg].text;
      }
      text += ')';
      key = compound_key(symbol_text, args);
      fields.functor = symbol_text;
      fields.has_functor = true;
      fields.arity = static_cast<std::int64_t>(args.size());
      break;
    }
    case TermKind::kDesignator:
      key = designator_key(episode_, static_cast<std::uint64_t>(def.int_value));
      fields.has_ival = true;
      fields.ival = episode_;
      break;
    case TermKind::kPose:
      key = pose_key(def.pose);
      text = pose_text(def.pose);
      pose = &def.pose;
      break;
    default:
      return Status::invalid_argument("term " + std::to_string(def.id) + " has an unknown kind");
  }
  Result<std::int64_t> id =
      find_or_insert(key, fields, text, def.kind == TermKind::kCompound ? &args : nullptr, pose);
  if (!id) return id.status();
  if (def.id >= terms_.size()) terms_.resize(static_cast<std::size_t>(def.id) + 1);
  terms_[def.id] = Entry{*id, std::move(text)};
  return Status::ok();
}

Result<std::int64_t> TermInterner::atom(std::string_view name) {
  std::string key = atom_key(TermKind::kAtom, name);
  std::string text = quote_atom(name);
  NewTerm term{TermKind::kAtom, name, true, 0, false, 0, false, 0.0};
  return find_or_insert(key, term, text, nullptr, nullptr);
}

Result<std::int64_t> TermInterner::symbol_atom(log::SymbolId id, std::string_view text) {
  if (id < symbol_atoms_.size() && symbol_atoms_[id] != 0) return symbol_atoms_[id];
  if (id > symbol_atoms_.size() + kMaxIdGap) return atom(text);  // not cached: see define()
  Result<std::int64_t> term_id = atom(text);
  if (!term_id) return term_id;
  if (id >= symbol_atoms_.size()) symbol_atoms_.resize(static_cast<std::size_t>(id) + 1, 0);
  symbol_atoms_[id] = *term_id;
  return term_id;
}

Result<std::int64_t> TermInterner::designator(std::uint64_t log_id) {
  std::string key = designator_key(episode_, log_id);
  std::string text;
  NewTerm term{TermKind::kDesignator, {}, false, 0, true, episode_, false, 0.0};
  return find_or_insert(key, term, text, nullptr, nullptr);
}

}  // namespace cramq::store
