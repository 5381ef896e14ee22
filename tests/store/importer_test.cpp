// The importer on real logs written with cramq::log::Writer: every event type lands in its table with
// the values written, idempotence, --replace, atomicity, damaged and truncated logs.
#include "cramq/store/importer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <array>
#include <iostream>
#include <random>
#include <set>
#include <thread>

#include "cramq/log/writer.h"
#include "store_test_util.h"

namespace cramq::store {
namespace {

using testing::count;
using testing::Rows;
using testing::rows;
using testing::table_counts;
using testing::TempDir;

constexpr TimeNs kMs = kNanosPerMilli;

// One small episode that uses every event type. Times in ms, so that expected rows read easily.
void write_every_event_log(const std::string& path, std::uint8_t seed = 1) {
  auto opened =
      log::Writer::open(testing::writer_options(path),
                        testing::episode_info(seed, R"({"name":"demo","scenario":"set-table","seed":7})"));
  ASSERT_TRUE(opened) << opened.status().to_string();
  log::Writer& w = **opened;
  const Term cup = Term::atom("Cup1");
  const log::TermId grasp_goal = w.term(Term::compound("Achieve", {Term::compound("ObjectInHand", {cup})}));
  const log::TermId nav_goal =
      w.term(Term::compound("Achieve", {Term::compound("Loc", {Term::atom("Robot"), Term::atom("Table")})}));
  const log::SymbolId achieve = w.symbol("achieve");
  const log::SymbolId navigate = w.symbol("navigate");
  const log::SymbolId grasp = w.symbol("grasp");
  const log::SymbolId open_gripper = w.symbol("open-gripper");

  const log::TaskId t1 = w.new_task_id();
  const log::TaskId t2 = w.new_task_id();
  const log::TaskId t3 = w.new_task_id();
  const log::TaskId t4 = w.new_task_id();
  w.task_begin(t1, log::kNoTask, achieve, grasp_goal, 0);
  w.task_status(t1, log::TaskStatus::kActive, 1 * kMs);
  w.task_begin(t2, t1, navigate, nav_goal, 10 * kMs);
  w.task_status(t2, log::TaskStatus::kActive, 11 * kMs);
  w.task_end(t2, log::TaskStatus::kDone, w.atom("Ok"), 30 * kMs);
  w.task_begin(t3, t1, grasp, grasp_goal, 20 * kMs);
  w.task_status(t3, log::TaskStatus::kActive, 21 * kMs);
  w.task_begin(t4, t3, open_gripper, log::kNoTerm, 25 * kMs);  // never ends
  const log::FailureId f1 = w.new_failure_id();
  const std::array<log::FailureAttribute, 2> attributes = {
      log::FailureAttribute{w.symbol("object"), w.atom("Cup1")},
      log::FailureAttribute{w.symbol("attempt"), w.integer(2)}};
  w.failure(f1, t3, w.symbol("ManipulationFailed"), attributes, 39 * kMs);
  w.task_end(t3, log::TaskStatus::kFailed, log::kNoTerm, 40 * kMs);
  w.task_end(t1, log::TaskStatus::kDone, w.string("said \"done\""), 100 * kMs);

  const log::SymbolId gripper = w.symbol("gripper-opening");
  w.fluent(gripper, w.real(0.5), 5 * kMs);
  w.fluent(gripper, w.real(0.0), 22 * kMs);
  w.fluent(gripper, w.integer(1), 41 * kMs);

  const log::DesignatorId d1 = w.new_designator_id();
  const log::DesignatorId d2 = w.new_designator_id();
  const log::TermId type_cup = w.term(Term::compound("Type", {Term::atom("Cup")}));
  const log::TermId green = w.term(Term::compound("Color", {Term::atom("Green")}));
  const std::array<log::TermId, 2> d1_props = {type_cup, green};
  const std::array<log::TermId, 1> d2_props = {type_cup};
  w.designator_create(d1, log::DesignatorType::kObject, d1_props, 2 * kMs);
  w.designator_resolve(d1, w.atom("Cup1"), 12 * kMs);
  w.designator_create(d2, log::DesignatorType::kObject, d2_props, 15 * kMs);
  w.designator_equate(d2, d1, 16 * kMs);
  w.designator_property(d2, w.term(Term::compound("Size", {Term::atom("Small")})), true, 17 * kMs);
  w.designator_property(d1, green, false, 18 * kMs);
  w.designator_resolve(d2, w.atom("Cup1"), 20 * kMs);
  Pose grasp_pose;
  grasp_pose.position = Eigen::Vector3d(1.5, 0.25, 0.75);
  w.designator_resolve(d2, w.pose_term(grasp_pose), 50 * kMs);
  // A reference to a designator inside a term: Perceive(Desig#d2).
  const log::TermId perceive = w.compound("Perceive", std::array<log::TermId, 1>{w.designator_ref(d2)});
  w.event(perceive, 14 * kMs);

  const log::TermId loc_cup = w.term(Term::compound("Loc", {cup, Term::atom("Table")}));
  const log::TermId in_hand = w.term(Term::compound("ObjectInHand", {cup}));
  w.occasion_begin(loc_cup, 0);
  w.occasion_end(loc_cup, 35 * kMs);
  w.occasion_begin(in_hand, 36 * kMs);                                                     // never ends
  w.occasion_end(w.term(Term::compound("ObjectVisible", {Term::atom("Cup2")})), 7 * kMs);  // no begin

  w.event(w.term(Term::compound("LocChange", {Term::atom("Robot")})), 10 * kMs);
  w.event(w.term(Term::compound("PickUp", {cup})), 36 * kMs);

  const log::SymbolId robot = w.symbol("Robot");
  const log::SymbolId cup_frame = w.symbol("Cup1");
  for (int i = 0; i < 4; ++i) {
    w.pose(robot, i * 10 * kMs, Eigen::Vector3d(i, 2.0, 0.0), Eigen::Quaterniond(1, 0, 0, 0));
  }
  w.pose(cup_frame, 5 * kMs, Eigen::Vector3d(3, 4, 0.5), Eigen::Quaterniond(0, 0, 0, 1));
  w.pose(cup_frame, 15 * kMs, Eigen::Vector3d(3, 4, 0.75), Eigen::Quaterniond(0, 0, 0, 1));
  w.annotation(w.symbol("note"), "hello world", 3 * kMs);
  ASSERT_TRUE(w.close()) << w.status().to_string();
}
constexpr std::uint64_t kEveryEventCount = 36;

class ImporterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto db = Database::open(dir_.file("episodes.db"), OpenMode::kCreate);
    ASSERT_TRUE(db) << db.status().to_string();
    db_ = std::move(db).value();
  }
  sqlite3* h() const { return db_->handle(); }
  Rows q(const std::string& sql) const { return rows(h(), sql); }

  TempDir dir_;
  std::unique_ptr<Database> db_;
};

TEST_F(ImporterTest, EveryEventTypeLandsInItsTableWithTheValuesWritten) {
  const std::string log = dir_.file("demo.cramlog");
  write_every_event_log(log);
  auto outcome = import_log(*db_, log);
  ASSERT_TRUE(outcome) << outcome.status().to_string();
  EXPECT_FALSE(outcome->already_present);
  EXPECT_EQ(outcome->integrity, log::Integrity::kComplete);
  EXPECT_EQ(outcome->events, kEveryEventCount);
  EXPECT_EQ(outcome->uuid, "01020304-0506-4008-090a-0b0c0d0e0f10");
  ASSERT_EQ(outcome->warnings.size(), 1u);
  EXPECT_NE(outcome->warnings[0].find("occasion ends without a begin"), std::string::npos);
  EXPECT_NE(outcome->warnings[0].find("ObjectVisible(Cup2)"), std::string::npos);
  const std::string e = std::to_string(outcome->episode);

  EXPECT_EQ(q("SELECT uuid, name, scenario, wall_start_ns, duration_ns, metadata, integrity, events, "
              "events_dropped, chunks_dropped, source_file = '" +
              log + "' FROM episodes"),
            (Rows{{outcome->uuid, "demo", "set-table", "1700000000000000001", "100000000",
                   R"({"name":"demo","scenario":"set-table","seed":7})", "complete", "36", "0", "0", "1"}}));

  // tasks: parent by log id, terms by text (an atom that is not Capitalized quoted, #15); t4 never ended.
  EXPECT_EQ(
      q("SELECT t.log_id, coalesce(p.log_id, 'top'), n.text, coalesce(g.text, '-'), t.t_start, "
        "coalesce(t.t_end, 'open'), coalesce(o.text, '?'), coalesce(r.text, '-') FROM tasks t "
        "LEFT JOIN tasks p ON p.task = t.parent JOIN terms n ON n.term = t.name "
        "LEFT JOIN terms g ON g.term = t.goal LEFT JOIN terms o ON o.term = t.outcome "
        "LEFT JOIN terms r ON r.term = t.result WHERE t.episode = " +
        e + " ORDER BY t.log_id"),
      (Rows{{"1", "top", "'achieve'", "Achieve(ObjectInHand(Cup1))", "0", "100000000", "Done",
             "\"said \\\"done\\\"\""},
            {"2", "1", "'navigate'", "Achieve(Loc(Robot, Table))", "10000000", "30000000", "Done", "Ok"},
            {"3", "1", "'grasp'", "Achieve(ObjectInHand(Cup1))", "20000000", "40000000", "Failed", "-"},
            {"4", "3", "'open-gripper'", "-", "25000000", "open", "?", "-"}}));
  // The same goal term is stored once.
  EXPECT_EQ(count(h(), "SELECT count(DISTINCT goal) FROM tasks WHERE goal IS NOT NULL"), 2);

  EXPECT_EQ(q("SELECT a.log_id, d.log_id, c.depth FROM task_closure c JOIN tasks a ON a.task = c.ancestor "
              "JOIN tasks d ON d.task = c.descendant ORDER BY 1, 2"),
            (Rows{{"1", "2", "1"}, {"1", "3", "1"}, {"1", "4", "2"}, {"3", "4", "1"}}));

  EXPECT_EQ(
      q("SELECT t.log_id, s.text, ts.t_begin, ts.t_end FROM task_status ts JOIN tasks t ON t.task = ts.task "
        "JOIN terms s ON s.term = ts.status ORDER BY t.log_id, ts.t_begin"),
      (Rows{{"1", "Created", "0", "1000000"},
            {"1", "Active", "1000000", "100000000"},
            {"1", "Done", "100000000", "9223372036854775807"},
            {"2", "Created", "10000000", "11000000"},
            {"2", "Active", "11000000", "30000000"},
            {"2", "Done", "30000000", "9223372036854775807"},
            {"3", "Created", "20000000", "21000000"},
            {"3", "Active", "21000000", "40000000"},
            {"3", "Failed", "40000000", "9223372036854775807"},
            {"4", "Created", "25000000", "9223372036854775807"}}));

  EXPECT_EQ(q("SELECT f.log_id, t.log_id, c.text, f.t FROM failures f JOIN tasks t ON t.task = f.task "
              "JOIN terms c ON c.term = f.class"),
            (Rows{{"1", "3", "ManipulationFailed", "39000000"}}));
  EXPECT_EQ(q("SELECT n.text, v.text FROM failure_attributes a JOIN terms n ON n.term = a.name "
              "JOIN terms v ON v.term = a.value ORDER BY 1"),
            (Rows{{"'attempt'", "2"}, {"'object'", "Cup1"}}));

  EXPECT_EQ(q("SELECT n.text, v.text, f.t_begin, f.t_end FROM fluents f JOIN terms n ON n.term = f.fluent "
              "JOIN terms v ON v.term = f.value ORDER BY f.t_begin"),
            (Rows{{"'gripper-opening'", "0.5", "5000000", "22000000"},
                  {"'gripper-opening'", "0.0", "22000000", "41000000"},
                  {"'gripper-opening'", "1", "41000000", "9223372036854775807"}}));

  // Designators are terms: the reference term's id, text Desig#<id>, ival = episode.
  EXPECT_EQ(q("SELECT d.log_id, d.type, d.t_created, t.kind, t.text = 'Desig#' || d.designator, t.ival FROM "
              "designators d JOIN terms t ON t.term = d.designator ORDER BY d.log_id"),
            (Rows{{"1", "object", "2000000", "6", "1", e}, {"2", "object", "15000000", "6", "1", e}}));
  auto desig = [&](const char* log_id) {
    return q(std::string("SELECT designator FROM designators WHERE log_id = ") + log_id)[0][0];
  };
  const std::string d2 = desig("2");
  EXPECT_EQ(q("SELECT d.log_id, p.text, dp.t_begin, dp.t_end FROM designator_properties dp "
              "JOIN designators d ON d.designator = dp.designator JOIN terms p ON p.term = dp.property "
              "ORDER BY d.log_id, p.text"),
            (Rows{{"1", "Color(Green)", "2000000", "18000000"},
                  {"1", "Type(Cup)", "2000000", "9223372036854775807"},
                  {"2", "Size(Small)", "17000000", "9223372036854775807"},
                  {"2", "Type(Cup)", "15000000", "9223372036854775807"}}));
  // Designators by log id from here on (their database ids depend on the order terms were met).
  const std::string by_log = " JOIN designators a ON a.designator = x.designator ";
  EXPECT_EQ(q("SELECT a.log_id, b.log_id, x.t FROM designator_equates x" + by_log +
              "JOIN designators b ON b.designator = x.previous"),
            (Rows{{"2", "1", "16000000"}}));
  EXPECT_EQ(
      q("SELECT a.log_id, b.log_id, x.t_from FROM designator_chain x" + by_log +
        "JOIN designators b ON b.designator = x.member ORDER BY 1, 2"),
      (Rows{{"1", "1", "2000000"}, {"1", "2", "16000000"}, {"2", "1", "16000000"}, {"2", "2", "15000000"}}));
  EXPECT_EQ(q("SELECT a.log_id, b.log_id, x.t_begin, x.t_end FROM designator_newest x" + by_log +
              "JOIN designators b ON b.designator = x.newest ORDER BY 1, 3"),
            (Rows{{"1", "1", "2000000", "16000000"},
                  {"1", "2", "16000000", "9223372036854775807"},
                  {"2", "2", "15000000", "9223372036854775807"}}));
  EXPECT_EQ(q("SELECT a.log_id, v.text, x.t_begin, x.t_end FROM designator_values x" + by_log +
              "JOIN terms v ON v.term = x.value ORDER BY 1, 3"),
            (Rows{{"1", "Cup1", "12000000", "9223372036854775807"},
                  {"2", "Cup1", "20000000", "50000000"},
                  {"2", "Pose(1.5, 0.25, 0.75, 1.0, 0.0, 0.0, 0.0)", "50000000", "9223372036854775807"}}));
  EXPECT_EQ(q("SELECT x, y, z, qw, qx, qy, qz FROM term_poses"),
            (Rows{{"1.5", "0.25", "0.75", "1.0", "0.0", "0.0", "0.0"}}));

  EXPECT_EQ(q("SELECT o.text, oc.t_begin, oc.t_end FROM occasions oc JOIN terms o ON o.term = oc.term "
              "WHERE oc.episode = " +
              e + " ORDER BY oc.t_begin"),
            (Rows{{"Loc(Cup1, Table)", "0", "35000000"},
                  {"ObjectInHand(Cup1)", "36000000", "9223372036854775807"}}));
  EXPECT_EQ(q("SELECT v.text, ev.t FROM events ev JOIN terms v ON v.term = ev.term ORDER BY ev.t"),
            (Rows{{"LocChange(Robot)", "10000000"},
                  {"Perceive(Desig#" + d2 + ")", "14000000"},
                  {"PickUp(Cup1)", "36000000"}}));
  EXPECT_EQ(
      q("SELECT f.text, p.t, p.t_end, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz FROM poses p "
        "JOIN terms f ON f.term = p.frame ORDER BY f.text, p.t"),
      (Rows{{"Cup1", "5000000", "15000000", "3.0", "4.0", "0.5", "0.0", "0.0", "0.0", "1.0"},
            {"Cup1", "15000000", "9223372036854775807", "3.0", "4.0", "0.75", "0.0", "0.0", "0.0", "1.0"},
            {"Robot", "0", "10000000", "0.0", "2.0", "0.0", "1.0", "0.0", "0.0", "0.0"},
            {"Robot", "10000000", "20000000", "1.0", "2.0", "0.0", "1.0", "0.0", "0.0", "0.0"},
            {"Robot", "20000000", "30000000", "2.0", "2.0", "0.0", "1.0", "0.0", "0.0", "0.0"},
            {"Robot", "30000000", "9223372036854775807", "3.0", "2.0", "0.0", "1.0", "0.0", "0.0", "0.0"}}));
  EXPECT_EQ(q("SELECT key, text, t FROM annotations"), (Rows{{"note", "hello world", "3000000"}}));
}

TEST_F(ImporterTest, TermStructureIsQueryableAndTextMatchesTermToString) {
  const std::string log = dir_.file("demo.cramlog");
  write_every_event_log(log);
  ASSERT_TRUE(import_log(*db_, log));
  // Structure: Achieve(ObjectInHand(Cup1)) through term_args.
  EXPECT_EQ(q("SELECT g.functor, g.arity, a.functor, a.arity, c.functor, c.kind FROM terms g "
              "JOIN term_args ga ON ga.term = g.term AND ga.pos = 0 JOIN terms a ON a.term = ga.arg "
              "JOIN term_args aa ON aa.term = a.term AND aa.pos = 0 JOIN terms c ON c.term = aa.arg "
              "WHERE g.text = 'Achieve(ObjectInHand(Cup1))'"),
            (Rows{{"Achieve", "1", "ObjectInHand", "1", "Cup1", "1"}}));
  // Kinds and numeric columns.
  EXPECT_EQ(q("SELECT kind, ival, fval FROM terms WHERE text = '2'"), (Rows{{"2", "2", "2.0"}}));
  EXPECT_EQ(q("SELECT kind, ival, fval FROM terms WHERE text = '0.5'"), (Rows{{"3", "NULL", "0.5"}}));
  EXPECT_EQ(q("SELECT kind, functor FROM terms WHERE text = '\"said \\\"done\\\"\"'"),
            (Rows{{"4", "said \"done\""}}));
  // Every non-designator text equals what cramq::Term renders for the same term read from the log.
  auto reader = log::Reader::open(log);
  ASSERT_TRUE(reader);
  log::Record record;
  int compared = 0;
  while (*(*reader)->next(record)) {
    const auto* def = std::get_if<log::TermDef>(&record);
    if (def == nullptr || def->kind == TermKind::kDesignator) continue;
    const std::string text = (*reader)->term(def->id).to_string();
    if (text.find("Desig#") != std::string::npos) continue;
    std::string quoted = "'";
    for (char c : text) {
      quoted += c;
      if (c == '\'') quoted += '\'';
    }
    quoted += "'";
    EXPECT_EQ(count(h(), "SELECT count(*) FROM terms WHERE text = " + quoted), 1) << text;
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

TEST_F(ImporterTest, ReimportingTheSameUuidIsANoOp) {
  const std::string log = dir_.file("demo.cramlog");
  write_every_event_log(log);
  auto first = import_log(*db_, log);
  ASSERT_TRUE(first);
  const auto before = table_counts(h());
  auto second = import_log(*db_, log);
  ASSERT_TRUE(second) << second.status().to_string();
  EXPECT_TRUE(second->already_present);
  EXPECT_EQ(second->episode, first->episode);
  EXPECT_EQ(second->events, kEveryEventCount);
  EXPECT_EQ(table_counts(h()), before);
}

TEST_F(ImporterTest, ReplaceImportsAgainUnderTheSameEpisodeId) {
  const std::string log = dir_.file("demo.cramlog");
  write_every_event_log(log);
  auto first = import_log(*db_, log);
  ASSERT_TRUE(first);
  const auto before = table_counts(h());
  const Rows tasks_before = q("SELECT * FROM tasks ORDER BY log_id");
  ImportOptions replace;
  replace.replace = true;
  auto second = import_log(*db_, log, replace);
  ASSERT_TRUE(second) << second.status().to_string();
  EXPECT_FALSE(second->already_present);
  EXPECT_TRUE(second->replaced);
  EXPECT_EQ(second->episode, first->episode);
  EXPECT_EQ(table_counts(h()), before);
  // Task ids are new (database-wide ids are never reused), everything else is the same.
  EXPECT_EQ(
      q("SELECT episode, log_id, name, goal, t_start, t_end, outcome, result FROM tasks ORDER BY log_id")
          .size(),
      tasks_before.size());
  EXPECT_EQ(count(h(), "SELECT count(*) FROM task_closure c JOIN tasks t ON t.task = c.ancestor"), 4);
}

TEST_F(ImporterTest, EpisodesShareHashConsedTermsButKeepTheirOwnEntities) {
  const std::string a = dir_.file("a.cramlog"), b = dir_.file("b.cramlog");
  write_every_event_log(a, 1);
  write_every_event_log(b, 2);
  auto ia = import_log(*db_, a);
  const std::int64_t terms_after_one = count(h(), "SELECT count(*) FROM terms");
  auto ib = import_log(*db_, b);
  ASSERT_TRUE(ia && ib);
  EXPECT_NE(ia->episode, ib->episode);
  EXPECT_EQ(count(h(), "SELECT count(*) FROM terms WHERE text = 'Achieve(ObjectInHand(Cup1))'"), 1);
  EXPECT_EQ(count(h(), "SELECT count(*) FROM terms WHERE text = 'Cup1'"), 1);
  // Only the second episode's designators (2) and the term mentioning one of them are new.
  EXPECT_EQ(count(h(), "SELECT count(*) FROM terms"), terms_after_one + 3);
  EXPECT_EQ(count(h(), "SELECT count(*) FROM tasks"), 8);
  EXPECT_EQ(count(h(), "SELECT count(DISTINCT task) FROM tasks"), 8);
  EXPECT_EQ(count(h(), "SELECT count(*) FROM designators"), 4);
  // Subtask+ never crosses episodes.
  EXPECT_EQ(count(h(),
                  "SELECT count(*) FROM task_closure c JOIN tasks a ON a.task = c.ancestor "
                  "JOIN tasks d ON d.task = c.descendant WHERE a.episode != d.episode"),
            0);
}

TEST_F(ImporterTest, FailureMidEpisodeLeavesNoTraceOfIt) {
  const std::string good = dir_.file("good.cramlog"), big = dir_.file("big.cramlog");
  testing::write_pose_log(good, 1, 5, 100);
  testing::write_pose_log(big, 2, 20, 5000);
  ASSERT_TRUE(import_log(*db_, good));
  const auto before = table_counts(h());
  // The 41st pose block of the episode (samples 2,561..2,624 of 5,000) makes SQLite abort the
  // statement, deep inside the import.
  ASSERT_TRUE(
      db_->exec("CREATE TRIGGER inject_failure BEFORE INSERT ON pose_blocks "
                "WHEN (SELECT count(*) FROM pose_blocks WHERE episode = NEW.episode) >= 40 "
                "BEGIN SELECT RAISE(ABORT, 'injected failure'); END"));
  auto failed = import_log(*db_, big);
  ASSERT_FALSE(failed);
  EXPECT_NE(failed.status().message().find("injected failure"), std::string::npos)
      << failed.status().to_string();
  EXPECT_NE(failed.status().message().find("big.cramlog"), std::string::npos);
  EXPECT_EQ(table_counts(h()), before);
  ASSERT_TRUE(db_->exec("DROP TRIGGER inject_failure"));
  auto retried = import_log(*db_, big);
  ASSERT_TRUE(retried) << retried.status().to_string();
  EXPECT_EQ(count(h(), "SELECT count(*) FROM poses WHERE episode = " + std::to_string(retried->episode)),
            5000);
}

TEST_F(ImporterTest, TruncatedLogImportsWhatWasSalvagedAndIsMarkedTruncated) {
  const std::string full = dir_.file("full.cramlog"), torn = dir_.file("torn.cramlog");
  testing::write_pose_log(full, 3, 50, 20000);
  std::vector<char> bytes = testing::read_file(full);
  bytes.resize(bytes.size() * 2 / 3);
  testing::write_file(torn, bytes);
  auto outcome = import_log(*db_, torn);
  ASSERT_TRUE(outcome) << outcome.status().to_string();
  EXPECT_EQ(outcome->integrity, log::Integrity::kTruncated);
  EXPECT_GT(outcome->events, 0u);
  EXPECT_LT(outcome->events, 20000u + 50u * 6);
  ASSERT_FALSE(outcome->warnings.empty());
  EXPECT_NE(outcome->warnings[0].find("truncated"), std::string::npos) << outcome->warnings[0];
  EXPECT_EQ(q("SELECT integrity, events FROM episodes"),
            (Rows{{"truncated", std::to_string(outcome->events)}}));
  // The salvaged poses are there, the last one open-ended.
  EXPECT_EQ(count(h(), "SELECT count(*) FROM poses WHERE t_end = 9223372036854775807"), 1);
  EXPECT_EQ(
      count(h(), "SELECT count(*) FROM poses p WHERE t_end != 9223372036854775807 AND t_end != t + 10000000"),
      0);
}

TEST_F(ImporterTest, TaskWithoutEndHasNoEndTimeAndUnknownOutcome) {
  const std::string log = dir_.file("crash.cramlog");
  {
    auto w = log::Writer::open(testing::writer_options(log), testing::episode_info(9));
    ASSERT_TRUE(w);
    const log::TaskId t = (*w)->new_task_id();
    (*w)->task_begin(t, log::kNoTask, (*w)->symbol("set-table"), log::kNoTerm, 5);
    (*w)->task_status(t, log::TaskStatus::kActive, 6);
    ASSERT_TRUE((*w)->close());
  }
  ASSERT_TRUE(import_log(*db_, log));
  EXPECT_EQ(q("SELECT t_start, t_end, outcome FROM tasks"), (Rows{{"5", "NULL", "NULL"}}));
  EXPECT_EQ(q("SELECT t_begin, t_end FROM task_status ORDER BY t_begin"),
            (Rows{{"5", "6"}, {"6", "9223372036854775807"}}));
}

TEST_F(ImporterTest, DamagedLogIsImportedAsFarAsReadableAndMarkedDamaged) {
  const std::string full = dir_.file("full.cramlog"), bad = dir_.file("bad.cramlog");
  testing::write_pose_log(full, 4, 50, 20000);
  std::vector<char> bytes = testing::read_file(full);
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i)
    bytes[i] = static_cast<char>(~bytes[i]);
  testing::write_file(bad, bytes);
  auto outcome = import_log(*db_, bad);
  ASSERT_TRUE(outcome) << outcome.status().to_string();
  EXPECT_EQ(outcome->integrity, log::Integrity::kDamaged);
  ASSERT_GE(outcome->warnings.size(), 2u);
  EXPECT_NE(outcome->warnings[0].find("damaged"), std::string::npos) << outcome->warnings[0];
  EXPECT_NE(outcome->warnings[1].find("byte "), std::string::npos) << outcome->warnings[1];
  for (const std::string& w : outcome->warnings) std::cout << "warning: " << w << "\n";
  // The reader's own counters, stored as it reports them.
  auto row = q("SELECT integrity, bytes_dropped > 0 FROM episodes");
  EXPECT_EQ(row, (Rows{{"damaged", "1"}}));
}

TEST_F(ImporterTest, FileThatIsNotALogIsAnErrorAndChangesNothing) {
  const std::string junk = dir_.file("junk.cramlog");
  testing::write_file(junk, std::vector<char>(1000, 'x'));
  const auto before = table_counts(h());
  auto outcome = import_log(*db_, junk);
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.status().code(), StatusCode::kCorruption);
  EXPECT_NE(outcome.status().message().find("junk.cramlog"), std::string::npos);
  EXPECT_EQ(table_counts(h()), before);
  auto missing = import_log(*db_, dir_.file("missing.cramlog"));
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

TEST_F(ImporterTest, PoseSamplesOutOfTimeOrderGetIntervalsInTimeOrder) {
  const std::string log = dir_.file("unordered.cramlog");
  {
    auto w = log::Writer::open(testing::writer_options(log), testing::episode_info(11));
    ASSERT_TRUE(w);
    const log::SymbolId robot = (*w)->symbol("Robot");
    for (TimeNs t : {0, 20, 10, 30, 30}) {
      (*w)->pose(robot, t, Eigen::Vector3d(static_cast<double>(t), 0, 0), Eigen::Quaterniond::Identity());
    }
    ASSERT_TRUE((*w)->close());
  }
  auto outcome = import_log(*db_, log);
  ASSERT_TRUE(outcome);
  EXPECT_EQ(q("SELECT t, t_end, x FROM poses ORDER BY t, pose"),
            (Rows{{"0", "10", "0.0"},
                  {"10", "20", "10.0"},
                  {"20", "30", "20.0"},
                  {"30", "30", "30.0"},
                  {"30", "9223372036854775807", "30.0"}}));
  ASSERT_EQ(outcome->warnings.size(), 1u);
  EXPECT_NE(outcome->warnings[0].find("out of time order"), std::string::npos);
}

TEST_F(ImporterTest, ProgressIsReportedAndEndsWithAFinishedCall) {
  const std::string log = dir_.file("p.cramlog");
  testing::write_pose_log(log, 5, 10, 600000);
  std::vector<ImportProgress> calls;
  ImportOptions options;
  options.progress = [&](const ImportProgress& p) { calls.push_back(p); };
  ASSERT_TRUE(import_log(*db_, log, options));
  ASSERT_GE(calls.size(), 3u);
  EXPECT_FALSE(calls.front().finished);
  EXPECT_TRUE(calls.back().finished);
  EXPECT_EQ(calls.back().events, 600000u + 10u * 6);
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_GE(calls[i].events, calls[i - 1].events);
}

// Random task trees written by two producer threads (so a child's begin can precede its parent's in the
// file): the stored closure is exactly the ancestor relation of the tree.
TEST_F(ImporterTest, TaskClosureIsTheAncestorRelationOfRandomTreesFromTwoThreads) {
  std::mt19937 rng(7);
  for (int round = 0; round < 3; ++round) {
    const std::string log = dir_.file("tree" + std::to_string(round) + ".cramlog");
    const int n = 150;
    std::vector<int> parent(n, -1);
    for (int i = 1; i < n; ++i)
      parent[i] = rng() % 6 == 0 ? -1 : static_cast<int>(rng() % static_cast<unsigned>(i));
    {
      auto w = log::Writer::open(testing::writer_options(log),
                                 testing::episode_info(static_cast<std::uint8_t>(40 + round)));
      ASSERT_TRUE(w);
      std::vector<log::TaskId> ids(n);
      for (int i = 0; i < n; ++i) ids[i] = (*w)->new_task_id();
      const log::SymbolId name = (*w)->symbol("step");
      auto produce = [&](int parity) {
        for (int i = n - 1 - ((n - 1 - parity) % 2); i >= 0; i -= 2) {  // children first, in reverse
          (*w)->task_begin(ids[i], parent[i] < 0 ? log::kNoTask : ids[parent[i]], name, log::kNoTerm, i);
        }
      };
      std::thread a(produce, 0), b(produce, 1);
      a.join();
      b.join();
      ASSERT_TRUE((*w)->close());
    }
    auto outcome = import_log(*db_, log);
    ASSERT_TRUE(outcome) << outcome.status().to_string();
    EXPECT_TRUE(outcome->warnings.empty()) << outcome->warnings[0];
    std::set<std::vector<std::string>> want;
    for (int d = 0; d < n; ++d) {
      int depth = 0;
      for (int a = parent[d]; a >= 0; a = parent[a]) {
        want.insert({std::to_string(a + 1), std::to_string(d + 1), std::to_string(++depth)});
      }
    }
    const std::string e = std::to_string(outcome->episode);
    Rows got =
        q("SELECT a.log_id, d.log_id, c.depth FROM task_closure c JOIN tasks a ON a.task = c.ancestor "
          "JOIN tasks d ON d.task = c.descendant WHERE d.episode = " +
          e);
    EXPECT_EQ(std::set<std::vector<std::string>>(got.begin(), got.end()), want);
    EXPECT_EQ(got.size(), want.size());
    EXPECT_EQ(count(h(), "SELECT count(*) FROM tasks WHERE parent IS NULL AND episode = " + e),
              std::count(parent.begin(), parent.end(), -1));
  }
}

TEST_F(ImporterTest, ReadOnlyDatabaseRefusesImport) {
  const std::string log = dir_.file("demo.cramlog");
  write_every_event_log(log);
  auto ro = Database::open(dir_.file("episodes.db"), OpenMode::kReadOnly);
  ASSERT_TRUE(ro);
  auto outcome = import_log(**ro, log);
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.status().code(), StatusCode::kInvalidArgument);
}

TEST(ImportToTemporary, ImportsEveryLogAndDeletesTheFileOnClose) {
  TempDir dir;
  const std::string a = dir.file("a.cramlog"), b = dir.file("b.cramlog");
  write_every_event_log(a, 1);
  write_every_event_log(b, 2);
  std::string file;
  {
    std::vector<ImportOutcome> outcomes;
    auto db = import_to_temporary({a, b}, &outcomes);
    ASSERT_TRUE(db) << db.status().to_string();
    file = (*db)->path();
    EXPECT_EQ(outcomes.size(), 2u);
    EXPECT_EQ(count((*db)->handle(), "SELECT count(*) FROM episodes"), 2);
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  auto bad = import_to_temporary({a, dir.file("missing.cramlog")});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.status().message().find("missing.cramlog"), std::string::npos);
}

TEST(ListLogs, DirectoryGivesItsCramlogFilesSorted) {
  TempDir dir;
  for (const char* name : {"b.cramlog", "a.cramlog", "notes.txt"}) testing::write_file(dir.file(name), {'x'});
  auto logs = list_logs(dir.path().string());
  ASSERT_TRUE(logs);
  EXPECT_EQ(*logs, (std::vector<std::string>{dir.file("a.cramlog"), dir.file("b.cramlog")}));
  auto one = list_logs(dir.file("notes.txt"));
  ASSERT_TRUE(one);
  EXPECT_EQ(one->size(), 1u);
  EXPECT_FALSE(list_logs(dir.file("nope")));
}

}  // namespace
}  // namespace cramq::store
