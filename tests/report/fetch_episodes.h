// The episodes the report tests compare: a fetch-and-place of Cup1 from the Table to the Counter, and
// variants that differ from it in known ways.
#pragma once

#include <cstdint>
#include <string>

#include "common/fixture_db.h"

namespace cramq::report::testing {

using cramq::testing::FixtureDb;
using cramq::testing::operator""_ms;
using cramq::testing::operator""_s;

enum class FetchVariant {
  kClean,            // everything succeeds, 20 s
  kGraspRecovers,    // the first grasp fails (ManipulationFailed), a re-perceive, the second succeeds
  kGraspGivesUp,     // three grasps fail; Main fails; no navigation to the counter, no place
  kSameObjectTwice,  // the clean run, then Cup1 is fetched and placed a second time (the bug)
  kExtraPerceive,    // the clean run with a second, successful perceive of Cup1 before the grasp
};

inline constexpr const char* kPickUpGoal = "Achieve(ObjectInHand(Cup1))";
inline constexpr const char* kPlaceGoal = "Achieve(ObjectPlacedAt(Cup1, Counter))";
inline constexpr const char* kPerceiveGoal = "Perceive(ObjectVisible(Cup1))";
inline constexpr const char* kToTable = "Achieve(Loc(Robot, Table))";
inline constexpr const char* kToCounter = "Achieve(Loc(Robot, Counter))";

// Returns the episode id.
std::int64_t add_fetch_episode(FixtureDb& db, const std::string& name, FetchVariant variant);

}  // namespace cramq::report::testing
