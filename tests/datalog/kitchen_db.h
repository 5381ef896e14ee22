// A two-episode kitchen trace small enough to check answers by hand; used by the answer, plan and
// CLI tests. Episode "ep-1": SetTable -> PickAndPlace -> Grasp(Cup1) -> Navigate(Counter), and a
// failed Grasp(Bowl1); episode "ep-2": a failed Grasp(Cup1).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/fixture_db.h"
#include "cramq/datalog/engine.h"

namespace cramq::datalog::testing {

using cramq::testing::fixture_db_path;
using cramq::testing::FixtureDb;
using cramq::testing::kSec;

struct Kitchen {
  std::int64_t ep1 = 0, ep2 = 0;
  std::int64_t set_table = 0, pick_place = 0, grasp_cup = 0, navigate = 0, grasp_bowl = 0, grasp_cup2 = 0;
  std::int64_t failure_bowl = 0;
};

Kitchen build_kitchen(FixtureDb& db);

// Opens an engine on `path` without the shipped library (tests pin their own rules).
// The database at `path` opened read-only (store::Database) and an engine owning it.
Result<std::unique_ptr<QueryEngine>> open_engine_at(const std::string& path, const EngineOptions& options);
std::unique_ptr<QueryEngine> open_engine(const std::string& path, EngineOptions options = {});
// Runs `program`; each row as "episode | v1 | v2 ...". Fails the test on an error.
std::vector<std::string> answers(QueryEngine& engine, const std::string& program,
                                 const RunOptions& options = {});
// The rendered diagnostics of a program that must fail.
std::string errors(QueryEngine& engine, const std::string& program);

}  // namespace cramq::datalog::testing
