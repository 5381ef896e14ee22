// Hash-consing of a log's terms into the database's shared `terms` table (docs/schema.md, "terms").
//
// A log defines each term once (TermDef) from ids defined before it; the interner maps every log
// TermId to the database term with the same hash-cons key, inserting the term (and its term_args /
// term_poses rows) when the database does not have it yet. Text is composed from the children's text
// by the rules of cramq::Term::to_string, without building Term trees. Internal to src/store; used
// inside the importer's transaction, which holds the write lock, so ids are allocated in memory.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/term.h"
#include "cramq/core/term_key.h"
#include "cramq/log/records.h"
#include "cramq/store/statement.h"

namespace cramq::store {

class TermInterner {
 public:
  Status prepare(sqlite3* db);
  // Starts a log: forgets the previous log's ids. `next_term` is the first free terms.term.
  void begin_log(std::int64_t episode, std::int64_t next_term);

  // Maps log term `def.id`. `symbol_text` is the text of def.symbol (atom name or functor).
  // InvalidArgument when an argument id is not defined.
  Status define(const log::TermDef& def, std::string_view symbol_text);

  // The database id of log term `id`, 0 when the log did not define it.
  std::int64_t term(log::TermId id) const { return id < terms_.size() ? terms_[id].id : 0; }
  const std::string& text(log::TermId id) const { return terms_[id].text; }

  // The atom named by log symbol `id` (frame names, routine names, failure classes, fluent names).
  Result<std::int64_t> symbol_atom(log::SymbolId id, std::string_view text);
  Result<std::int64_t> atom(std::string_view name);
  // The reference term of designator `log_id` of this log's episode (its designators.designator).
  Result<std::int64_t> designator(std::uint64_t log_id);

  std::uint64_t inserted() const { return inserted_; }

 private:
  struct Entry {
    std::int64_t id = 0;
    std::string text;
  };
  struct NewTerm {
    TermKind kind;
    std::string_view functor;  // atom name, compound functor, string contents
    bool has_functor = false;
    std::int64_t arity = 0;
    bool has_ival = false;
    std::int64_t ival = 0;
    bool has_fval = false;
    double fval = 0.0;
  };
  // Finds the term of `key` or inserts it; `text` may be rewritten (designators use their own id).
  Result<std::int64_t> find_or_insert(const std::string& key, const NewTerm& term, std::string& text,
                                      const std::vector<std::int64_t>* args, const Pose* pose);

  Statement find_;
  Statement insert_;
  Statement insert_arg_;
  Statement insert_pose_;
  std::vector<Entry> terms_;                // by log TermId
  std::vector<std::int64_t> symbol_atoms_;  // by log SymbolId; 0 = not yet interned
  std::int64_t episode_ = 0;
  std::int64_t next_term_ = 1;
  std::uint64_t inserted_ = 0;
};

}  // namespace cramq::store
