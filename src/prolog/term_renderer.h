// Renders terms of a cramq database (tables terms, term_args, term_poses) as Prolog text.
// Internal to cramq_prolog. Loads the term tables once; renders lazily and caches each term's text,
// since a goal term is referenced by many facts (hash-consing makes that the common case).
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/store/database.h"

namespace cramq::prolog {

class TermRenderer {
 public:
  static Result<TermRenderer> load(store::Database& db);

  // The Prolog text of term `id`; Corruption when `id` or one of its arguments names no term.
  Result<std::string> render(std::int64_t id);

 private:
  struct Row {
    int kind = 0;
    std::string functor;
    std::int64_t ival = 0;
    double fval = 0.0;
    std::vector<std::int64_t> args;
    double pose[7] = {0, 0, 0, 1, 0, 0, 0};
    bool has_pose = false;
  };
  Status render_into(std::int64_t id, std::string& out, int depth);

  std::unordered_map<std::int64_t, Row> rows_;
  std::unordered_map<std::int64_t, std::string> cache_;
};

}  // namespace cramq::prolog
