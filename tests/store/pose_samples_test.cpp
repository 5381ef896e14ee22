// The `poses` table over pose blocks (include/cramq/store/pose_samples.h), on logs written with the
// real cramq::log::Writer and imported by the importer: every way a query can constrain it (by id, by
// episode and frame and a time range, latest first, IN lists, values of other types, no constraint)
// answers what the samples written say; writes other than INSERT are refused; a damaged block is an
// error, not an answer.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cramq/log/writer.h"
#include "cramq/store/database.h"
#include "cramq/store/importer.h"
#include "cramq/store/pose_samples.h"
#include "store_test_util.h"

namespace cramq::store {
namespace {

using testing::count;
using testing::Rows;
using testing::rows;
using testing::TempDir;

constexpr std::int64_t kOpen = std::numeric_limits<std::int64_t>::max();

struct Sample {
  std::string frame;
  std::int64_t t = 0;
  double x = 0;
};

// Three frames interleaved as producers log them, each in time order with irregular gaps, instants
// logged twice and planar poses (z = -0.0 now and then).
std::vector<Sample> write_frames_log(const std::string& path, std::uint8_t seed, int per_frame) {
  auto opened = log::Writer::open(testing::writer_options(path), testing::episode_info(seed));
  EXPECT_TRUE(opened) << opened.status().to_string();
  log::Writer& w = **opened;
  const std::vector<std::string> names = {"Robot", "Cup1", "Plate1"};
  std::vector<log::SymbolId> symbols;
  for (const std::string& n : names) symbols.push_back(w.symbol(n));
  std::mt19937 random(seed);
  std::vector<std::int64_t> clock(names.size(), 1'000'000);
  std::vector<Sample> written;
  for (int i = 0; i < per_frame; ++i) {
    for (std::size_t f = 0; f < names.size(); ++f) {
      if (i % 17 != 3)
        clock[f] += 1 + static_cast<std::int64_t>(random() % 20'000'000);  // else: same instant
      const double x = seed * 1000.0 + static_cast<double>(f) * 100.0 + i * 0.25;
      w.pose(symbols[f], clock[f], Eigen::Vector3d(x, -1.0 * i, i % 2 ? -0.0 : 0.0),
             Eigen::Quaterniond(std::cos(i * 0.01), 0.0, 0.0, std::sin(i * 0.01)));
      written.push_back({names[f], clock[f], x});
    }
  }
  EXPECT_TRUE(w.close()) << w.status().to_string();
  return written;
}

class PoseSamplesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto db = Database::open(dir_.file("poses.db"), OpenMode::kCreate);
    ASSERT_TRUE(db) << db.status().to_string();
    db_ = std::move(db).value();
    for (std::uint8_t seed : {1, 2}) {
      const std::string log = dir_.file("e" + std::to_string(seed) + ".cramlog");
      // 300 samples a frame: blocks of 64 and a partial last one.
      std::vector<Sample> written = write_frames_log(log, seed, 300);
      auto outcome = import_log(*db_, log);
      ASSERT_TRUE(outcome) << outcome.status().to_string();
      for (const Sample& s : written) expected_.push_back({outcome->episode, s});
    }
    // Per episode and frame in time order (file order at one instant), with each sample's end.
    std::stable_sort(expected_.begin(), expected_.end(), [&](const Row& a, const Row& b) {
      if (a.episode != b.episode) return a.episode < b.episode;
      if (a.sample.frame != b.sample.frame) return frame_id(a.sample.frame) < frame_id(b.sample.frame);
      return a.sample.t < b.sample.t;
    });
    for (std::size_t i = 0; i < expected_.size(); ++i) {
      const bool last = i + 1 == expected_.size() || expected_[i + 1].episode != expected_[i].episode ||
                        expected_[i + 1].sample.frame != expected_[i].sample.frame;
      expected_[i].t_end = last ? kOpen : expected_[i + 1].sample.t;
    }
  }

  struct Row {
    std::int64_t episode;
    Sample sample;
    std::int64_t t_end = 0;
  };

  std::int64_t frame_id(const std::string& name) {
    return count(h(), "SELECT term FROM terms WHERE kind = 1 AND text = '" + name + "'");
  }
  sqlite3* h() { return db_->handle(); }

  // "t|t_end|x" of the expected rows that `keep` accepts, in time order.
  template <typename Keep>
  Rows want(Keep keep) {
    Rows out;
    for (const Row& r : expected_) {
      if (keep(r)) out.push_back({std::to_string(r.sample.t), std::to_string(r.t_end), format_x(r.sample.x)});
    }
    return out;
  }
  static std::string format_x(double x) {
    sqlite3* mem = nullptr;
    sqlite3_open(":memory:", &mem);
    Rows r = rows(mem, "SELECT " + std::to_string(x) + " + 0.0");
    sqlite3_close(mem);
    return r[0][0];
  }

  TempDir dir_;
  std::unique_ptr<Database> db_;
  std::vector<Row> expected_;
};

TEST_F(PoseSamplesTest, EverySampleReadsBackInEpisodeFrameAndTimeOrder) {
  Rows got = rows(h(), "SELECT t, t_end, x FROM poses ORDER BY episode, frame, t");
  EXPECT_EQ(got, want([](const Row&) { return true; }));
  EXPECT_EQ(count(h(), "SELECT count(*) FROM poses"), 2 * 3 * 300);
  // A block row holds up to 64 samples in at most 960 bytes (and a format byte): far fewer rows than
  // samples, four to a page.
  EXPECT_LT(count(h(), "SELECT count(*) FROM pose_blocks"), 2 * 3 * 300 / 20);
  EXPECT_LE(count(h(), "SELECT max(length(data)) FROM pose_blocks"), 961);
  EXPECT_LE(count(h(), "SELECT max(samples) FROM pose_blocks"), 64);
  EXPECT_EQ(count(h(), "SELECT count(*) FROM poses WHERE z != 0 OR qx != 0 OR qy != 0"), 0);
  EXPECT_EQ(rows(h(), "SELECT DISTINCT quote(z) FROM poses"), Rows{{"0.0"}});
}

TEST_F(PoseSamplesTest, TimeRangesOfOneEpisodeAndFrameMatchTheWrittenSamples) {
  std::mt19937 random(7);
  const char* ops[] = {"<", "<=", ">", ">=", "="};
  for (int trial = 0; trial < 300; ++trial) {
    const Row& pick = expected_[random() % expected_.size()];
    const std::int64_t e = pick.episode, f = frame_id(pick.sample.frame);
    const std::int64_t a = pick.sample.t + static_cast<std::int64_t>(random() % 3) - 1;
    const Row& other = expected_[random() % expected_.size()];
    const std::int64_t b = other.sample.t;
    const std::string op_a = ops[random() % 5], op_b = ops[random() % 4];
    auto holds = [](const std::string& op, std::int64_t t, std::int64_t v) {
      return op == "<" ? t < v : op == "<=" ? t <= v : op == ">" ? t > v : op == ">=" ? t >= v : t == v;
    };
    const std::string sql = "SELECT t, t_end, x FROM poses WHERE episode = " + std::to_string(e) +
                            " AND frame = " + std::to_string(f) + " AND t " + op_a + " " + std::to_string(a) +
                            " AND t " + op_b + " " + std::to_string(b) + " ORDER BY t";
    Rows expected = want([&](const Row& r) {
      return r.episode == e && r.sample.frame == pick.sample.frame && holds(op_a, r.sample.t, a) &&
             holds(op_b, r.sample.t, b);
    });
    ASSERT_EQ(rows(h(), sql), expected) << sql;
    // The same rows latest first.
    std::reverse(expected.begin(), expected.end());
    Rows descending = rows(h(), sql + " DESC");
    // Samples at one instant come latest-in-file first either way round; compare as sets there.
    std::sort(expected.begin(), expected.end());
    std::sort(descending.begin(), descending.end());
    ASSERT_EQ(descending, expected) << sql << " DESC";
  }
}

TEST_F(PoseSamplesTest, TheLatestSampleAtATimeIsTheOneThatHolds) {
  for (std::size_t i = 0; i < expected_.size(); i += 7) {
    const Row& r = expected_[i];
    const std::int64_t f = frame_id(r.sample.frame);
    for (std::int64_t at : {r.sample.t, r.sample.t + 1, r.t_end == kOpen ? r.sample.t + 5 : r.t_end - 1}) {
      const std::string sql = "SELECT t_end, x FROM poses WHERE episode = " + std::to_string(r.episode) +
                              " AND frame = " + std::to_string(f) + " AND t <= " + std::to_string(at) +
                              " ORDER BY t DESC LIMIT 1";
      // The one sample whose interval [t, t_end) holds `at`; at an instant logged twice, the later.
      Rows holding = want([&](const Row& x) {
        return x.episode == r.episode && x.sample.frame == r.sample.frame && x.sample.t <= at && at < x.t_end;
      });
      ASSERT_EQ(holding.size(), 1u) << sql;
      ASSERT_EQ(rows(h(), sql), (Rows{{holding[0][1], holding[0][2]}})) << sql;
    }
  }
}

TEST_F(PoseSamplesTest, ASampleIsFoundByItsPoseIdAndRowid) {
  Rows all = rows(h(), "SELECT pose, t, x FROM poses");
  ASSERT_EQ(all.size(), expected_.size());
  for (std::size_t i = 0; i < all.size(); i += 13) {
    EXPECT_EQ(rows(h(), "SELECT pose, t, x FROM poses WHERE pose = " + all[i][0]), Rows{all[i]});
    EXPECT_EQ(rows(h(), "SELECT pose, t, x FROM poses WHERE rowid = " + all[i][0]), Rows{all[i]});
  }
  Rows three = rows(h(), "SELECT pose, t, x FROM poses WHERE pose IN (" + all[1][0] + ", " + all[500][0] +
                             ", " + all[1700][0] + ") ORDER BY pose");
  Rows expected = {all[1], all[500], all[1700]};
  std::sort(expected.begin(), expected.end(),
            [](const auto& a, const auto& b) { return std::stoll(a[0]) < std::stoll(b[0]); });
  EXPECT_EQ(three, expected);
  // Ids that are no sample: past a block's last sample, of no block, negative, not integers.
  EXPECT_EQ(count(h(), "SELECT count(*) FROM poses WHERE pose IN (-1, 999999999, 1.5, 'x', NULL)"), 0);
  const std::int64_t last_block = count(h(), "SELECT max(block) FROM pose_blocks");
  const std::int64_t short_block_size =
      count(h(), "SELECT samples FROM pose_blocks WHERE block = " + std::to_string(last_block));
  ASSERT_LT(short_block_size, 64);
  EXPECT_EQ(count(h(), "SELECT count(*) FROM poses WHERE pose = " +
                           std::to_string(last_block * 64 + short_block_size)),
            0);
}

TEST_F(PoseSamplesTest, ConstraintsOfOtherKindsAnswerAsSqliteComparesThem) {
  const std::int64_t robot = frame_id("Robot"), cup = frame_id("Cup1");
  const Row& mid = expected_[expected_.size() / 3];
  const std::string t = std::to_string(mid.sample.t);
  auto n = [&](const std::string& where) { return count(h(), "SELECT count(*) FROM poses WHERE " + where); };
  auto expect_count = [&](const std::string& where, auto keep) {
    EXPECT_EQ(n(where), static_cast<std::int64_t>(want(keep).size())) << where;
  };
  // A time as a REAL, as text, as NULL.
  expect_count("t <= " + t + ".5", [&](const Row& r) { return r.sample.t <= mid.sample.t; });
  expect_count("t < " + t + ".5", [&](const Row& r) { return r.sample.t <= mid.sample.t; });
  expect_count("t > " + t + ".5", [&](const Row& r) { return r.sample.t > mid.sample.t; });
  expect_count("t = " + t + ".0", [&](const Row& r) { return r.sample.t == mid.sample.t; });
  expect_count("t = " + t + ".5", [](const Row&) { return false; });
  expect_count("t <= '" + t + "'", [&](const Row& r) { return r.sample.t <= mid.sample.t; });
  expect_count("t < 'zebra'", [](const Row&) { return true; });
  expect_count("t > x'00'", [](const Row&) { return false; });
  EXPECT_EQ(n("t <= NULL"), 0);
  EXPECT_EQ(n("episode = NULL"), 0);
  // Extreme bounds do not overflow.
  expect_count("t > 9223372036854775807", [](const Row&) { return false; });
  expect_count("t < -9223372036854775808", [](const Row&) { return false; });
  expect_count("t >= -9223372036854775808 AND t <= 9223372036854775807", [](const Row&) { return true; });
  expect_count("t < 1e300 AND t > -1e300", [](const Row&) { return true; });
  // Only a time range, over every episode and frame; an IN list of frames; an episode alone.
  const std::int64_t lo = mid.sample.t - 50'000'000, hi = mid.sample.t + 50'000'000;
  expect_count("t >= " + std::to_string(lo) + " AND t < " + std::to_string(hi),
               [&](const Row& r) { return r.sample.t >= lo && r.sample.t < hi; });
  expect_count("frame IN (" + std::to_string(robot) + ", " + std::to_string(cup) + ") AND episode = 2",
               [](const Row& r) { return r.episode == 2 && r.sample.frame != "Plate1"; });
  Rows in_order = rows(h(), "SELECT t, t_end, x FROM poses WHERE episode = 1 AND frame IN (" +
                                std::to_string(robot) + ", " + std::to_string(cup) + ") ORDER BY frame, t");
  Rows expected = want([&](const Row& r) { return r.episode == 1 && r.sample.frame == "Cup1"; });
  Rows robot_rows = want([&](const Row& r) { return r.episode == 1 && r.sample.frame == "Robot"; });
  if (robot < cup) std::swap(expected, robot_rows);
  expected.insert(expected.end(), robot_rows.begin(), robot_rows.end());
  EXPECT_EQ(in_order, expected);
  expect_count("episode = 1", [](const Row& r) { return r.episode == 1; });
  // The sample holding a time in every frame of every episode (`Holds(Loc(f, p), t)` with f unbound),
  // and bounds on t_end alone.
  for (std::size_t i = 0; i < expected_.size(); i += 97) {
    const std::int64_t at = expected_[i].sample.t + 1;
    const std::string a = std::to_string(at);
    expect_count("t <= " + a + " AND " + a + " < t_end",
                 [&](const Row& r) { return r.sample.t <= at && at < r.t_end; });
    expect_count("t <= " + a + " AND t_end >= " + a,
                 [&](const Row& r) { return r.sample.t <= at && at <= r.t_end; });
    expect_count("t_end > " + a, [&](const Row& r) { return r.t_end > at; });
    Rows latest =
        rows(h(), "SELECT t, t_end, x FROM poses WHERE episode = 2 AND frame = " + std::to_string(cup) +
                      " AND t <= " + a + " AND t_end > " + a + " ORDER BY t DESC");
    EXPECT_EQ(latest, want([&](const Row& r) {
                return r.episode == 2 && r.sample.frame == "Cup1" && r.sample.t <= at && at < r.t_end;
              }));
  }
  EXPECT_EQ(n("t_end > NULL"), 0);
  expect_count("episode = 1.0 AND frame = " + std::to_string(cup) + ".0",
               [](const Row& r) { return r.episode == 1 && r.sample.frame == "Cup1"; });
}

TEST_F(PoseSamplesTest, OnlyInsertsAreWrittenThroughTheTable) {
  char* error = nullptr;
  auto fails = [&](const std::string& sql, const std::string& says) {
    EXPECT_NE(sqlite3_exec(h(), sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << sql;
    EXPECT_NE(std::string(error ? error : "").find(says), std::string::npos) << (error ? error : "");
    sqlite3_free(error);
    error = nullptr;
  };
  fails("DELETE FROM poses WHERE episode = 1", "delete from pose_blocks");
  fails("UPDATE poses SET x = 0", "delete from pose_blocks");
  fails(
      "INSERT INTO poses (pose, episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES "
      "(5, 1, 1, 0, 1, 0, 0, 0, 1, 0, 0, 0)",
      "pose ids are assigned");
  fails(
      "INSERT INTO poses (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES "
      "(1, 1, 0, 1, NULL, 0, 0, 1, 0, 0, 0)",
      "NOT NULL constraint failed: poses.x");
  fails(
      "INSERT INTO poses (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES "
      "(1, 1, 'soon', 1, 0, 0, 0, 1, 0, 0, 0)",
      "poses.t: not an integer");
  const auto before = count(h(), "SELECT count(*) FROM poses");
  ASSERT_EQ(sqlite3_exec(h(),
                         "INSERT INTO poses (episode, frame, t, t_end, x, y, z, qw, qx, qy, qz) VALUES "
                         "(3, 7, 10, 20, 1.5, 2.5, 0, 1, 0, 0, 0)",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  EXPECT_EQ(count(h(), "SELECT count(*) FROM poses"), before + 1);
  EXPECT_EQ(rows(h(), "SELECT t, t_end, x, y, qw FROM poses WHERE episode = 3 AND frame = 7 AND t <= 15"),
            (Rows{{"10", "20", "1.5", "2.5", "1.0"}}));
  EXPECT_EQ(rows(h(), "SELECT pose % 64 FROM poses WHERE episode = 3"), Rows{{"0"}});
}

TEST_F(PoseSamplesTest, ADamagedBlockIsAnErrorNotAnAnswer) {
  const std::string block = std::to_string(count(h(), "SELECT min(block) FROM pose_blocks"));
  for (const char* damage : {"x'01'", "x'02'", "x''", "x'0100'", "x'01000000'"}) {
    ASSERT_TRUE(db_->exec("SAVEPOINT damage"));
    ASSERT_TRUE(
        db_->exec(std::string("UPDATE pose_blocks SET data = ") + damage + " WHERE block = " + block));
    sqlite3_stmt* st = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(h(), "SELECT count(*) FROM poses", -1, &st, nullptr), SQLITE_OK);
    EXPECT_EQ(sqlite3_step(st) & 0xff, SQLITE_CORRUPT) << damage;
    EXPECT_NE(std::string(sqlite3_errmsg(h())).find("pose block"), std::string::npos) << sqlite3_errmsg(h());
    EXPECT_NE(std::string(sqlite3_errmsg(h())).find("pose_blocks row " + block), std::string::npos);
    sqlite3_finalize(st);
    Status undone = db_->exec("ROLLBACK TO damage");
    ASSERT_TRUE(undone) << undone.to_string();
    Status released = db_->exec("RELEASE damage");
    ASSERT_TRUE(released) << released.to_string();
  }
  // A block whose sample count says more than its bytes hold.
  ASSERT_TRUE(db_->exec("UPDATE pose_blocks SET samples = samples + 1 WHERE block = " + block));
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(h(), ("SELECT x FROM poses WHERE pose = " + block + " * 64").c_str(), -1, &st,
                               nullptr),
            SQLITE_OK);
  EXPECT_EQ(sqlite3_step(st) & 0xff, SQLITE_CORRUPT);
  sqlite3_finalize(st);
}

// More frames at once than the importer holds samples for: each frame's samples are written short
// of a full block, and every sample still holds until the next of its frame.
TEST(PoseBlocksOfManyFrames, EverySampleHoldsUntilTheNextOfItsFrame) {
  TempDir dir;
  const std::string log_path = dir.file("frames.cramlog");
  constexpr int kFrames = 1200, kRounds = 60;
  {
    auto opened = log::Writer::open(testing::writer_options(log_path), testing::episode_info(9));
    ASSERT_TRUE(opened) << opened.status().to_string();
    log::Writer& w = **opened;
    std::vector<log::SymbolId> frames;
    for (int f = 0; f < kFrames; ++f) frames.push_back(w.symbol("Thing" + std::to_string(f)));
    for (int i = 0; i < kRounds; ++i) {
      for (int f = 0; f < kFrames; ++f)
        w.pose(frames[static_cast<std::size_t>(f)], i * 1'000'000 + f, Eigen::Vector3d(f, i, 0),
               Eigen::Quaterniond::Identity());
    }
    ASSERT_TRUE(w.close()) << w.status().to_string();
  }
  auto db = Database::open(dir.file("frames.db"), OpenMode::kCreate);
  ASSERT_TRUE(db) << db.status().to_string();
  ASSERT_TRUE(import_log(**db, log_path));
  sqlite3* h = (*db)->handle();
  EXPECT_EQ(count(h, "SELECT count(*) FROM poses"), kFrames * kRounds);
  EXPECT_GT(count(h, "SELECT count(*) FROM pose_blocks"), kFrames);  // some blocks were cut short
  EXPECT_EQ(
      count(h,
            "SELECT count(*) FROM (SELECT t_end, lead(t, 1, 9223372036854775807) OVER (PARTITION BY frame "
            "ORDER BY t) AS next FROM poses) WHERE t_end != next"),
      0);
  EXPECT_EQ(count(h,
                  "SELECT count(*) FROM poses p JOIN terms f ON f.term = p.frame WHERE "
                  "f.text != 'Thing' || CAST(p.x AS INTEGER) OR p.t != CAST(p.y AS INTEGER) * 1000000 + p.x"),
            0);
}

}  // namespace
}  // namespace cramq::store
