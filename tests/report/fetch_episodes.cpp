#include "fetch_episodes.h"

namespace cramq::report::testing {

std::int64_t add_fetch_episode(FixtureDb& db, const std::string& name, FetchVariant variant) {
  const bool gives_up = variant == FetchVariant::kGraspGivesUp;
  const TimeNs end = gives_up ? 9_s : variant == FetchVariant::kSameObjectTwice ? 36_s : 21_s;
  const std::int64_t e = db.episode(name, end);
  const std::int64_t main = db.task(e, 0, "Main", 0, 0, end, gives_up ? "Failed" : "Done");
  db.task(e, main, "Navigate", db.term(kToTable), 0, 4_s, "Done");
  db.occasion(e, db.term("Loc(Robot, Table)"), 4_s, gives_up ? kOpenEnd : 9400_ms);
  db.task(e, main, "Perceive", db.term(kPerceiveGoal), 4_s, 6_s, "Done");
  db.occasion(e, db.term("ObjectVisible(Cup1)"), 5_s, 6_s);
  TimeNs t = 6_s;
  if (variant == FetchVariant::kExtraPerceive) {
    db.task(e, main, "Perceive", db.term(kPerceiveGoal), 6_s, 6200_ms, "Done");
    t = 6200_ms;
  }
  if (variant == FetchVariant::kGraspRecovers) {
    const std::int64_t first = db.task(e, main, "PickUp", db.term(kPickUpGoal), 6_s, 7500_ms, "Failed");
    db.failure(e, first, "ManipulationFailed", 7400_ms);
    db.task(e, main, "Perceive", db.term(kPerceiveGoal), 7500_ms, 8_s, "Done");
    db.task(e, main, "PickUp", db.term(kPickUpGoal), 8_s, 9400_ms, "Done");
  } else if (gives_up) {
    for (int k = 0; k < 3; ++k) {
      const std::int64_t attempt =
          db.task(e, main, "PickUp", db.term(kPickUpGoal), 6_s + k * 1_s, 6900_ms + k * 1_s, "Failed");
      db.failure(e, attempt, "ManipulationFailed", 6800_ms + k * 1_s);
    }
    db.occasion(e, db.term("Loc(Cup1, Table)"), 0);
    return e;
  } else {
    db.task(e, main, "PickUp", db.term(kPickUpGoal), t, 9400_ms, "Done");
  }
  db.occasion(e, db.term("Loc(Cup1, Table)"), 0, 9400_ms);
  db.occasion(e, db.term("ObjectInHand(Cup1)"), 9400_ms, 20_s);
  db.task(e, main, "Navigate", db.term(kToCounter), 9400_ms, 14_s, "Done");
  db.occasion(e, db.term("Loc(Robot, Counter)"), 14_s);
  db.task(e, main, "Place", db.term(kPlaceGoal), 14_s, 20_s, "Done");
  db.occasion(e, db.term("Loc(Cup1, Counter)"), 20_s);
  db.occasion(e, db.term("ObjectPlacedAt(Cup1, Counter)"), 20_s);
  if (variant == FetchVariant::kSameObjectTwice) {
    db.task(e, main, "PickUp", db.term(kPickUpGoal), 21_s, 25_s, "Done");
    db.task(e, main, "Place", db.term(kPlaceGoal), 25_s, 30_s, "Done");
  }
  return e;
}

}  // namespace cramq::report::testing
