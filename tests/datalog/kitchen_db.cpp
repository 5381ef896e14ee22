#include "kitchen_db.h"

#include <gtest/gtest.h>

namespace cramq::datalog::testing {

Kitchen build_kitchen(FixtureDb& db) {
  Kitchen k;
  k.ep1 = db.episode("ep-1");
  k.ep2 = db.episode("ep-2");
  std::int64_t cup = db.atom("Cup1"), bowl = db.atom("Bowl1"), table = db.atom("Table"),
               counter = db.atom("Counter");
  std::int64_t robot = db.atom("Robot");
  auto achieve = [&](std::int64_t s) { return db.compound("Achieve", {s}); };
  std::int64_t placed = db.compound("ObjectPlacedAt", {cup, table});
  std::int64_t in_hand_cup = db.compound("ObjectInHand", {cup});
  std::int64_t in_hand_bowl = db.compound("ObjectInHand", {bowl});
  std::int64_t at_counter = db.compound("Loc", {robot, counter});

  k.set_table = db.task(k.ep1, 0, "SetTable", achieve(db.atom("TableSet")), 0, 100 * kSec, "Done");
  k.pick_place = db.task(k.ep1, k.set_table, "PickAndPlace", achieve(placed), 1 * kSec, 50 * kSec, "Done");
  k.grasp_cup = db.task(k.ep1, k.pick_place, "Grasp", achieve(in_hand_cup), 5 * kSec, 20 * kSec, "Done");
  k.navigate = db.task(k.ep1, k.grasp_cup, "Navigate", achieve(at_counter), 6 * kSec, 10 * kSec, "Done");
  k.grasp_bowl = db.task(k.ep1, k.set_table, "Grasp", achieve(in_hand_bowl), 50 * kSec, 60 * kSec, "Failed");
  k.failure_bowl = db.failure(k.ep1, k.grasp_bowl, "ManipulationFailed", 59 * kSec);
  db.exec("INSERT INTO failure_attributes VALUES (" + std::to_string(k.failure_bowl) + ", " +
          std::to_string(db.atom("Object")) + ", " + std::to_string(bowl) + ")");
  db.occasion(k.ep1, at_counter, 10 * kSec, 30 * kSec);
  db.occasion(k.ep1, in_hand_cup, 20 * kSec, 45 * kSec);
  db.occasion(k.ep1, placed, 45 * kSec, kOpenEnd);
  db.occasion(k.ep1, db.compound("ObjectVisible", {cup}), 4 * kSec, 25 * kSec);
  db.event(k.ep1, db.compound("PickUp", {cup}), 20 * kSec);
  db.event(k.ep1, db.compound("PutDown", {cup}), 45 * kSec);
  db.pose_stream(k.ep1, "Robot",
                 {{0, {0, 0, 0, 1, 0, 0, 0}},
                  {30 * kSec, {1, 2, 0, 1, 0, 0, 0}},
                  {55 * kSec, {3, 4, 0, 0.7071067811865476, 0, 0, 0.7071067811865476}},
                  {65 * kSec, {5, 5, 0, 1, 0, 0, 0}}});
  // Designators: d1 (created 2s) is equated at 12s to the newer d2, whose description adds
  // Color(Green); d1 resolves to Cup1 from 15s.
  std::int64_t d1 = db.designator(k.ep1, 2 * kSec);
  std::int64_t d2 = db.designator(k.ep1, 12 * kSec);
  std::int64_t green = db.compound("Color", {db.atom("Green")});
  std::int64_t cup_type = db.compound("Type", {db.atom("Cup")});
  auto s = [](std::int64_t v) { return std::to_string(v); };
  db.exec("INSERT INTO designator_properties VALUES (" + s(d1) + ", " + s(cup_type) + ", " + s(2 * kSec) +
          ", " + s(kOpenEnd) + ")");
  db.exec("INSERT INTO designator_properties VALUES (" + s(d2) + ", " + s(cup_type) + ", " + s(12 * kSec) +
          ", " + s(kOpenEnd) + ")");
  db.exec("INSERT INTO designator_properties VALUES (" + s(d2) + ", " + s(green) + ", " + s(12 * kSec) +
          ", " + s(kOpenEnd) + ")");
  db.exec("INSERT INTO designator_equates VALUES (" + s(d2) + ", " + s(d1) + ", " + s(12 * kSec) + ")");
  db.exec("INSERT INTO designator_newest VALUES (" + s(d1) + ", " + s(d1) + ", " + s(2 * kSec) + ", " +
          s(12 * kSec) + ")");
  db.exec("INSERT INTO designator_newest VALUES (" + s(d1) + ", " + s(d2) + ", " + s(12 * kSec) + ", " +
          s(kOpenEnd) + ")");
  db.exec("INSERT INTO designator_newest VALUES (" + s(d2) + ", " + s(d2) + ", " + s(12 * kSec) + ", " +
          s(kOpenEnd) + ")");
  for (auto [a, b] :
       std::vector<std::pair<std::int64_t, std::int64_t>>{{d1, d1}, {d1, d2}, {d2, d1}, {d2, d2}})
    db.exec("INSERT INTO designator_chain VALUES (" + s(a) + ", " + s(b) + ", " + s(12 * kSec) + ")");
  db.exec("INSERT INTO designator_values VALUES (" + s(d1) + ", " + s(k.ep1) + ", " + s(cup) + ", " +
          s(15 * kSec) + ", " + s(kOpenEnd) + ")");
  db.exec("INSERT INTO fluents VALUES (" + s(k.ep1) + ", " + s(db.atom("GripperState")) + ", " +
          s(db.atom("Open")) + ", 0, " + s(20 * kSec) + ")");
  db.exec("INSERT INTO fluents VALUES (" + s(k.ep1) + ", " + s(db.atom("GripperState")) + ", " +
          s(db.atom("Closed")) + ", " + s(20 * kSec) + ", " + s(kOpenEnd) + ")");

  std::int64_t top2 = db.task(k.ep2, 0, "SetTable", achieve(db.atom("TableSet")), 0, 40 * kSec, "Failed");
  k.grasp_cup2 = db.task(k.ep2, top2, "Grasp", achieve(in_hand_cup), 2 * kSec, 30 * kSec, "Failed");
  db.failure(k.ep2, k.grasp_cup2, "ObjectNotFound", 29 * kSec);
  db.pose_stream(k.ep2, "Robot", {{0, {9, 9, 0, 1, 0, 0, 0}}});
  return k;
}

Result<std::unique_ptr<QueryEngine>> open_engine_at(const std::string& path, const EngineOptions& options) {
  auto db = store::Database::open(path, store::OpenMode::kReadOnly);
  if (!db) return db.status();
  return QueryEngine::open(std::move(*db), options);
}

std::unique_ptr<QueryEngine> open_engine(const std::string& path, EngineOptions options) {
  options.load_library = false;
  auto engine = open_engine_at(path, options);
  if (!engine.is_ok()) {
    ADD_FAILURE() << engine.status().to_string();
    return nullptr;
  }
  return std::move(engine.value());
}

std::vector<std::string> answers(QueryEngine& engine, const std::string& program, const RunOptions& options) {
  auto result = engine.run(program, "<test>", options);
  if (!result.is_ok()) {
    ADD_FAILURE() << "query failed: " << result.status().message() << "\nprogram: " << program;
    return {};
  }
  std::vector<std::string> rows;
  for (const auto& row : result->rows) {
    std::string s;
    for (std::size_t i = 0; i < row.size(); ++i) s += (i ? " | " : "") + row[i].text;
    rows.push_back(s);
  }
  return rows;
}

std::string errors(QueryEngine& engine, const std::string& program) {
  std::vector<Diagnostic> diags;
  auto result = engine.run(program, "<test>", RunOptions{}, &diags);
  if (result.is_ok()) {
    ADD_FAILURE() << "expected an error for: " << program;
    return "";
  }
  return result.status().message();
}

}  // namespace cramq::datalog::testing
