// #17: BehaviorTree.CPP's own log files imported as episodes, checked against the files themselves.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "btcpp_util.h"
#include "common/temp_dir.h"
#include "cramq/btcpp/btcpp.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"
#include "episode_builder.h"
#include "tree_xml.h"

namespace cramq::btcpp {
namespace {

using cramq::testing::TempDir;
using testing::real_logs;

std::int64_t scalar(store::Database& db, const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &stmt, nullptr);
  std::int64_t value = sqlite3_step(stmt) == SQLITE_ROW ? sqlite3_column_int64(stmt, 0) : -1;
  sqlite3_finalize(stmt);
  return value;
}

// (node uid, activation) -> outcome atom ("" while open), for one episode.
std::map<std::pair<std::int64_t, std::int64_t>, std::string> tasks_of(store::Database& db,
                                                                      std::int64_t episode) {
  std::map<std::pair<std::int64_t, std::int64_t>, std::string> out;
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(
      db.handle(),
      "SELECT t.log_id, coalesce(o.text, '') FROM tasks t LEFT JOIN terms o ON o.term = t.outcome "
      "WHERE t.episode = ?1",
      -1, &stmt, nullptr);
  sqlite3_bind_int64(stmt, 1, episode);
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    const std::int64_t id = sqlite3_column_int64(stmt, 0);
    out[{id >> 32, id & 0xffffffff}] = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1));
  }
  sqlite3_finalize(stmt);
  return out;
}

std::unique_ptr<store::Database> fresh(const TempDir& dir, const std::string& name = "e.db") {
  auto db = store::Database::open(dir.file(name), store::OpenMode::kCreate);
  EXPECT_TRUE(db) << db.status().message();
  return std::move(db).value();
}

std::vector<std::string> all_btdb() {
  std::vector<std::string> out = testing::files(real_logs(), ".btdb");
  for (const std::string& f : testing::files(real_logs() / "batch", ".btdb")) out.push_back(f);
  return out;
}

// #17 item 4: exact task counts per node, against the Transitions table read directly.
TEST(BtcppImport, TasksPerNodeEqualActivationsInTheTransitionsTable) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  auto db = fresh(dir);
  std::size_t files = 0;
  for (const std::string& path : all_btdb()) {
    auto outcomes = store::import_file(*db, path);
    ASSERT_TRUE(outcomes) << outcomes.status().message();
    ASSERT_EQ(outcomes->size(), 1u) << path;
    const std::map<std::int64_t, std::int64_t> expected = testing::activations_in_btdb(path, dir.path());
    ASSERT_FALSE(expected.empty()) << path;
    std::map<std::int64_t, std::int64_t> got;
    for (const auto& [key, outcome] : tasks_of(*db, (*outcomes)[0].episode)) ++got[key.first];
    EXPECT_EQ(got, expected) << path;
    ++files;
  }
  EXPECT_EQ(files, 47u);
}

// #17 item 2: parents follow the tree XML; paths are BehaviorTree.CPP's own (the .btdb's Nodes table).
TEST(BtcppImport, TreeXmlGivesTheLoggersOwnPathsAndOneRoot) {
  CRAMQ_REQUIRE_BT_LOGS();
  const std::string path = (real_logs() / "set-table-1.btdb").string();
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open_v2(("file:" + path + "?immutable=1").c_str(), &raw,
                            SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr),
            SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(raw, "SELECT xml_tree FROM Definitions", -1, &stmt, nullptr);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  const std::string xml = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
  sqlite3_finalize(stmt);
  auto tree = parse_tree_xml(xml);
  ASSERT_TRUE(tree) << tree.status().message();
  EXPECT_EQ(tree->nodes.size(), 109u);
  ASSERT_GE(tree->root, 0);
  EXPECT_EQ(tree->nodes[static_cast<std::size_t>(tree->root)].uid, 1);
  sqlite3_prepare_v2(raw, "SELECT node_uid, fullpath FROM Nodes", -1, &stmt, nullptr);
  int rows = 0;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    const int index = tree->index(static_cast<std::uint16_t>(sqlite3_column_int(stmt, 0)));
    ASSERT_GE(index, 0);
    EXPECT_EQ(tree->nodes[static_cast<std::size_t>(index)].path,
              reinterpret_cast<const char*>(sqlite3_column_text(stmt, 1)));
    ++rows;
  }
  sqlite3_finalize(stmt);
  sqlite3_close(raw);
  EXPECT_EQ(rows, 109);
  // The SubTree GoTo::7's child is its instance's root; SubTree attributes resolve {object}.
  const TreeNode& go_to = tree->nodes[static_cast<std::size_t>(tree->index(8))];
  EXPECT_EQ(tree->nodes[static_cast<std::size_t>(go_to.parent)].uid, 7);
  const TreeNode& place = tree->nodes[static_cast<std::size_t>(tree->index(26))];
  EXPECT_EQ(place.id, "Place");
  for (const PortValue& port : place.ports) {
    EXPECT_FALSE(port.unresolved) << port.name;
    EXPECT_EQ(port.value, port.name == "object" ? "Cup1" : "Table");
  }
  const TreeNode& second =
      tree->nodes[static_cast<std::size_t>(tree->index(51))];  // transport_second's Place
  bool saw = false;
  for (const PortValue& port : second.ports) {
    if (port.name != "object") continue;
    saw = true;
    EXPECT_TRUE(port.unresolved);
    EXPECT_EQ(port.value, "{second}");
  }
  EXPECT_TRUE(saw);
}

// #17 item 4: the .btlog and .btdb of one run agree as far as both go; most .btdb end early.
TEST(BtcppImport, BtlogAndBtdbOfOneRunGiveTheSameTasksAsFarAsBothGo) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  auto db = fresh(dir);
  std::size_t pairs = 0, truncated_btdb = 0, complete_btdb = 0;
  for (const std::string& btdb : all_btdb()) {
    const std::string btlog = std::filesystem::path(btdb).replace_extension(".btlog").string();
    if (btdb.find("crashed") != std::string::npos) continue;  // its own test below
    auto a = store::import_file(*db, btlog);
    auto b = store::import_file(*db, btdb);
    ASSERT_TRUE(a && b) << btdb;
    EXPECT_EQ((*a)[0].integrity, log::Integrity::kComplete) << btlog;
    const auto from_log = tasks_of(*db, (*a)[0].episode);
    const auto from_db = tasks_of(*db, (*b)[0].episode);
    std::size_t open = 0;
    for (const auto& [key, outcome] : from_db) {
      auto it = from_log.find(key);
      ASSERT_NE(it, from_log.end()) << btdb << " task of uid " << key.first << " #" << key.second;
      if (outcome.empty()) {
        ++open;
      } else {
        EXPECT_EQ(it->second, outcome) << btdb << " uid " << key.first << " #" << key.second;
      }
    }
    EXPECT_GE(from_log.size(), from_db.size());
    const bool truncated = (*b)[0].integrity == log::Integrity::kTruncated;
    EXPECT_EQ(truncated, open > 0) << btdb;
    if (truncated) {
      ++truncated_btdb;
      bool said = false;
      for (const std::string& w : (*b)[0].warnings) {
        said = said || w.find(std::to_string(open) + " of " + std::to_string(from_db.size()) +
                              " tasks left open") != std::string::npos;
      }
      EXPECT_TRUE(said) << btdb;
    } else {
      ++complete_btdb;
      EXPECT_EQ(from_log, from_db) << btdb;
    }
    ++pairs;
  }
  EXPECT_EQ(pairs, 46u);
  EXPECT_EQ(truncated_btdb + complete_btdb, 46u);
  EXPECT_GE(truncated_btdb, 40u);  // README: 44 of 47 lack their last transitions (some only resets)
}

// #17 item 1: the crashed run salvages every complete transition and is truncated, in both formats.
TEST(BtcppImport, CrashedRunImportsAsTruncated) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  auto db = fresh(dir);
  for (const char* name : {"set-table-7-crashed.btlog", "set-table-7-crashed.btdb"}) {
    auto outcomes = store::import_file(*db, (real_logs() / name).string());
    ASSERT_TRUE(outcomes) << outcomes.status().message();
    ASSERT_EQ(outcomes->size(), 1u);
    EXPECT_EQ((*outcomes)[0].integrity, log::Integrity::kTruncated) << name;
    EXPECT_GT((*outcomes)[0].events, 50u) << name;
    const std::int64_t open = scalar(*db, "SELECT count(*) FROM tasks WHERE t_end IS NULL AND episode = " +
                                              std::to_string((*outcomes)[0].episode));
    EXPECT_GT(open, 0) << name;
  }
}

// #17 item 1: a .btlog cut inside a transition keeps every complete one; says at which byte.
TEST(BtcppImport, TornBtlogKeepsEveryCompleteTransition) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  std::ifstream in(real_logs() / "set-table-1.btlog", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t header = 19 + 4 + 18229 + 8;  // magic + protocol, XML length, XML, first timestamp
  ASSERT_EQ((bytes.size() - header) % 9, 0u);
  const std::size_t keep = 100;  // transitions
  const std::string torn = dir.file("torn.btlog");
  std::ofstream(torn, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(header + keep * 9 + 4));
  auto db = fresh(dir);
  auto outcomes = store::import_file(*db, torn);
  ASSERT_TRUE(outcomes) << outcomes.status().message();
  const store::ImportOutcome& o = (*outcomes)[0];
  EXPECT_EQ(o.integrity, log::Integrity::kTruncated);
  std::string all;
  for (const std::string& w : o.warnings) all += w + "\n";
  EXPECT_NE(all.find("byte " + std::to_string(header + keep * 9) +
                     ": the file ends inside a transition (4 of its 9"),
            std::string::npos)
      << all;
  // The same 100 transitions as the whole file's first 100: compare with a file cut exactly there.
  const std::string exact = dir.file("exact.btlog");
  std::ofstream(exact, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(header + keep * 9));
  auto again = store::import_file(*db, exact);
  ASSERT_TRUE(again);
  EXPECT_EQ(tasks_of(*db, o.episode), tasks_of(*db, (*again)[0].episode));
}

// #17 item 1: idempotent by a UUID from the file's content and session.
TEST(BtcppImport, ImportingAgainIsANoOp) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  auto db = fresh(dir);
  for (const char* name : {"set-table-2.btlog", "set-table-2.btdb"}) {
    const std::string path = (real_logs() / name).string();
    auto first = store::import_file(*db, path);
    auto second = store::import_file(*db, path);
    ASSERT_TRUE(first && second);
    EXPECT_FALSE((*first)[0].already_present);
    EXPECT_TRUE((*second)[0].already_present);
    EXPECT_EQ((*first)[0].uuid, (*second)[0].uuid);
  }
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM episodes"), 2);
  EXPECT_EQ(scalar(*db, "SELECT count(DISTINCT uuid) FROM episodes"), 2);
}

// #17 item 1: several sessions in one .btdb (SqliteLogger with append = true) are several episodes.
TEST(BtcppImport, EachSessionOfABtdbIsAnEpisode) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  const std::string two = dir.file("two.btdb");
  std::filesystem::copy_file(real_logs() / "set-table-1.btdb", two);
  std::filesystem::permissions(two, std::filesystem::perms::owner_write, std::filesystem::perm_options::add);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(two.c_str(), &raw), SQLITE_OK);
  const std::string other = (real_logs() / "set-table-2.btdb").string();
  ASSERT_EQ(sqlite3_exec(
                raw,
                ("ATTACH '" + other +
                 "' AS o; INSERT INTO Definitions (session_id, date, xml_tree) "
                 "SELECT 2, date, xml_tree FROM o.Definitions; INSERT INTO Transitions SELECT timestamp, 2, "
                 "node_uid, duration, state, extra_data FROM o.Transitions; DETACH o;")
                    .c_str(),
                nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(raw);
  sqlite3_close(raw);
  auto db = fresh(dir);
  auto outcomes = store::import_file(*db, two);
  ASSERT_TRUE(outcomes) << outcomes.status().message();
  ASSERT_EQ(outcomes->size(), 2u);
  EXPECT_NE((*outcomes)[0].uuid, (*outcomes)[1].uuid);
  auto single = store::import_file(*db, other);
  ASSERT_TRUE(single);
  EXPECT_EQ(tasks_of(*db, (*outcomes)[1].episode), tasks_of(*db, (*single)[0].episode));
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM episodes WHERE name IN ('two.btdb#1', 'two.btdb#2')"), 2);
}

// #17 item 1: a damaged .btdb is reported and nothing of it is imported.
TEST(BtcppImport, DamagedBtdbIsReportedNeverHalfImported) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  std::ifstream in(real_logs() / "set-table-3.btdb", std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 5u * 4096);
  const std::string damaged = dir.file("damaged.btdb");
  std::vector<char> copy = bytes;
  // Page 2 is the Transitions table's root (sqlite_master.rootpage): overwritten, as a bad sector would.
  for (std::size_t i = 4096; i < 4096 + 300; ++i) copy[i] = static_cast<char>(0xA5);
  std::ofstream(damaged, std::ios::binary).write(copy.data(), static_cast<std::streamsize>(copy.size()));
  const std::string cut = dir.file("cut.btdb");
  std::ofstream(cut, std::ios::binary).write(bytes.data(), 2 * 4096 + 10);
  const std::string junk = dir.file("junk.btdb");
  std::ofstream(junk, std::ios::binary) << "not a database at all, but long enough to look at\n";
  auto db = fresh(dir);
  for (const std::string& path : {damaged, cut, junk}) {
    auto outcomes = store::import_file(*db, path);
    ASSERT_FALSE(outcomes) << path;
    EXPECT_EQ(outcomes.status().code(), StatusCode::kCorruption) << outcomes.status().message();
    EXPECT_EQ(outcomes.status().message().rfind(path, 0), 0u) << outcomes.status().message();
    EXPECT_NE(outcomes.status().message().find("nothing imported"), std::string::npos)
        << outcomes.status().message();
  }
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM episodes"), 0);
  EXPECT_EQ(scalar(*db, "SELECT count(*) FROM tasks"), 0);
}

// #17 item 2: .btlog failures are of class Failure; .btdb ones of the class in extra_data.error, with
// the activation's port values as attributes; unresolved references are counted, never guessed.
TEST(BtcppImport, FailuresAndPortValues) {
  CRAMQ_REQUIRE_BT_LOGS();
  TempDir dir;
  auto db = fresh(dir);
  auto log = store::import_file(*db, (real_logs() / "set-table-3.btlog").string());
  auto sql = store::import_file(*db, (real_logs() / "set-table-3.btdb").string());
  ASSERT_TRUE(log && sql);
  const std::string e1 = std::to_string((*log)[0].episode), e2 = std::to_string((*sql)[0].episode);
  const std::string classes =
      "SELECT count(DISTINCT c.text) FROM failures f JOIN terms c ON c.term = f.class WHERE f.episode = ";
  EXPECT_EQ(scalar(*db, classes + e1), 1);  // Failure
  EXPECT_EQ(scalar(*db, classes + e2),
            4);  // README: seed 3 shows all three failure classes; parents: Failure
  EXPECT_EQ(
      scalar(*db,
             "SELECT count(*) FROM failures f JOIN terms c ON c.term = f.class WHERE c.text = "
             "'ObjectNotFound' AND f.episode = " +
                 e2),
      scalar(*db,
             "SELECT count(*) FROM failures f JOIN failure_attributes a ON a.failure = f.failure "
             "JOIN terms n ON n.term = a.name JOIN terms c ON c.term = f.class WHERE n.functor = 'object' "
             "AND c.text = 'ObjectNotFound' AND f.episode = " +
                 e2));
  // Both formats see the same failures (.btdb: as far as it goes).
  EXPECT_GE(scalar(*db, "SELECT count(*) FROM failures WHERE episode = " + e1),
            scalar(*db, "SELECT count(*) FROM failures WHERE episode = " + e2));
  std::string warnings;
  for (const std::string& w : (*log)[0].warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("port values imported as the blackboard references the tree XML leaves unresolved"),
            std::string::npos)
      << warnings;
}

// #17 item 5: extra_data that is an object of plain strings is read without nlohmann::json; the same
// content written so that only nlohmann::json reads it (escapes, another key order) gives the same
// episode, definitions in the same order included.
std::string episode_from_extras(const Tree& tree, const std::string& ports, const std::string& error) {
  EpisodeBuilder builder(tree, nullptr);
  builder.transition(0, 1, NodeStatus::kRunning, "");
  builder.transition(1000, 2, NodeStatus::kRunning, ports);
  builder.transition(2000, 2, NodeStatus::kFailure, error);
  BuiltEpisode episode = builder.finish(false);
  std::string out;
  for (const std::string& symbol : episode.symbols) out += "symbol " + symbol + "\n";
  for (const log::TermDef& def : episode.terms) {
    out += "term " + std::to_string(static_cast<int>(def.kind)) + " " + std::to_string(def.symbol) + " " +
           std::to_string(def.int_value) + " " + def.text + "\n";
  }
  for (const log::Record& record : episode.records) {
    out += "record " + std::to_string(record.index());
    if (const auto* failure = std::get_if<log::Failure>(&record)) {
      out += " class " + episode.symbols[failure->class_name];
      for (const log::FailureAttribute& a : failure->attributes) {
        out += " " + episode.symbols[a.name] + "=" + std::to_string(a.value);
      }
    }
    out += "\n";
  }
  return out;
}

TEST(BtcppImport, ExtraDataOfPlainStringsReadsAsTheJsonLibraryReadsIt) {
  auto tree = parse_tree_xml(
      "<root BTCPP_format=\"4\"><BehaviorTree ID=\"Main\"><Sequence _uid=\"1\">"
      "<Grasp _uid=\"2\" object=\"{target}\" side=\"left\"/></Sequence></BehaviorTree></root>");
  ASSERT_TRUE(tree) << tree.status().message();
  const std::string plain =
      episode_from_extras(*tree, R"({"ports":{"zeta":"z","side":"right","object":"Mug1","alpha":"a"}})",
                          R"({"reason":"too dark","error":"ObjectNotFound","cause":"c"})");
  EXPECT_NE(plain.find("class ObjectNotFound"), std::string::npos) << plain;
  EXPECT_NE(plain.find("symbol Mug1"), std::string::npos) << plain;
  EXPECT_EQ(
      plain,
      episode_from_extras(
          *tree, R"( { "ports" : { "alpha":"a", "object" : "Mug\u0031", "side":"right", "zeta":"z" } } )",
          R"({"cause":"c", "error":"Object\u004eotFound", "reason":"too dark"})"));
  // Not an object of strings: read by nlohmann::json alone, as before.
  const std::string numbers =
      episode_from_extras(*tree, R"({"ports":{"object":7}})", R"({"error":"X","code":3})");
  EXPECT_NE(numbers.find("code="), std::string::npos) << numbers;
  // Not JSON at all: ignored by both readers.
  EXPECT_EQ(episode_from_extras(*tree, R"({"ports":{"object":"Mug1"})", "{"),
            episode_from_extras(*tree, R"({"ports":"Mug1","ports":{"object":)", "not json"));
}

// #17 item 3: the mapping file is validated with line-located errors.
TEST(BtcppMapping, ErrorsNameLineAndColumn) {
  auto bad_term = parse_mapping(
      "{\n  \"nodes\": {\n    \"Place\": {\"goal\": \"Achieve(At({object} {to}))\"}\n  }\n}\n", "m.json");
  ASSERT_FALSE(bad_term);
  EXPECT_EQ(bad_term.status().message().rfind("m.json:3:44: ',' or ')' expected", 0), 0u)
      << bad_term.status().message();
  auto bad_json = parse_mapping("{\"nodes\": {\"Place\": }}", "m.json");
  ASSERT_FALSE(bad_json);
  EXPECT_EQ(bad_json.status().message().rfind("m.json:1:", 0), 0u) << bad_json.status().message();
  auto unknown = parse_mapping("{\"nodes\": {\"Place\": {\"gaol\": \"X\"}}}", "m.json");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.status().message().find("1:22: unknown key \"gaol\""), std::string::npos)
      << unknown.status().message();
  auto any_in_add = parse_mapping("{\"nodes\": {\"Grasp\": {\"effects\": [\"+InHand(_)\"]}}}", "m.json");
  ASSERT_FALSE(any_in_add);
  EXPECT_NE(any_in_add.status().message().find("only allowed in delete effects"), std::string::npos);
  auto shipped = load_mapping(std::string(CRAMQ_SOURCE_DIR) + "/share/btcpp/set-table-map.json");
  EXPECT_TRUE(shipped) << shipped.status().message();
}

}  // namespace
}  // namespace cramq::btcpp
