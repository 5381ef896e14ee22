// Whole episodes: recorded through the real Writer, read back with the Reader, and checked for what the
// plan did (issue 3's tests).
#include "cramq/exec/scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "decoded_log.h"

namespace cramq::exec {
namespace {

using testing::DecodedLog;
using testing::DecodedTask;

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("cramq_exec_" + name + ".cramlog")).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Short episodes keep the suite fast: a lower pose rate changes nothing about the task tree.
ScenarioOptions quick(const std::string& scenario, std::uint64_t seed) {
  ScenarioOptions o;
  o.scenario = scenario;
  o.seed = seed;
  o.pose_rate_hz = 10;
  return o;
}

DecodedLog record_and_decode(const ScenarioOptions& o, const std::string& name,
                             EpisodeSummary* summary = nullptr) {
  const std::string path = temp_path(name);
  Result<EpisodeSummary> s = record_episode(o, deterministic_writer_options(path));
  EXPECT_TRUE(s.is_ok()) << s.status().to_string();
  if (summary != nullptr && s.is_ok()) *summary = *s;
  DecodedLog d = testing::decode_log(path);
  std::filesystem::remove(path);
  return d;
}

bool is_ancestor(const DecodedLog& d, log::TaskId ancestor, log::TaskId task) {
  for (log::TaskId t = d.tasks.at(task).parent; t != log::kNoTask; t = d.tasks.at(t).parent) {
    if (t == ancestor) return true;
  }
  return false;
}

TEST(Scenario, SameSeedGivesAByteIdenticalLog) {
  ScenarioOptions o = quick("set-table", 7);
  o.pose_rate_hz = 100;
  const std::string a = temp_path("det_a"), b = temp_path("det_b");
  ASSERT_TRUE(record_episode(o, deterministic_writer_options(a)).is_ok());
  ASSERT_TRUE(record_episode(o, deterministic_writer_options(b)).is_ok());
  const std::string bytes_a = slurp(a), bytes_b = slurp(b);
  EXPECT_GT(bytes_a.size(), 1000u);
  EXPECT_TRUE(bytes_a == bytes_b) << "sizes " << bytes_a.size() << " vs " << bytes_b.size();
  o.seed = 8;
  ASSERT_TRUE(record_episode(o, deterministic_writer_options(b)).is_ok());
  EXPECT_FALSE(bytes_a == slurp(b));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(Scenario, HeaderCarriesDeterministicUuidAndMetadata) {
  ScenarioOptions o = quick("clean-table", 3);
  const log::EpisodeInfo info = episode_info(o);
  EXPECT_EQ(info.uuid, episode_info(o).uuid);
  ScenarioOptions other = o;
  other.grasp_failure = 0.5;
  EXPECT_NE(info.uuid, episode_info(other).uuid);
  EXPECT_EQ((info.uuid[6] >> 4), 8);  // version 8: name-based, our own hash
  DecodedLog d = record_and_decode(o, "header");
  EXPECT_EQ(d.header.uuid, info.uuid);
  EXPECT_EQ(d.header.wall_clock_start_ns, info.wall_clock_start_ns);
  EXPECT_NE(d.header.metadata_json.find("\"name\":\"clean-table-3\""), std::string::npos)
      << d.header.metadata_json;
  EXPECT_NE(d.header.metadata_json.find("\"executor\":\"cramq-sim\""), std::string::npos);
  EXPECT_NE(d.header.metadata_json.find("\"seed\":3"), std::string::npos);
}

TEST(Scenario, SetTableHasSeveralHundredTasksUnderPlacementGoals) {
  EpisodeSummary s;
  ScenarioOptions o = quick("set-table", 1);
  o.pose_rate_hz = 100;
  DecodedLog d = record_and_decode(o, "shape", &s);
  EXPECT_TRUE(s.succeeded);
  EXPECT_GE(d.tasks.size(), 200u);
  EXPECT_EQ(d.tasks.size(), s.tasks);
  auto top = d.top_level();
  ASSERT_EQ(top.size(), 1u);
  EXPECT_EQ(top[0]->name, "set-table");
  EXPECT_EQ(top[0]->goal, "");
  ASSERT_EQ(top[0]->children.size(), 4u);
  for (log::TaskId child : top[0]->children) {
    EXPECT_EQ(d.tasks.at(child).goal.rfind("Achieve(ObjectPlacedAt(", 0), 0u) << d.tasks.at(child).goal;
    EXPECT_EQ(d.tasks.at(child).goal.find(", Table))"), d.tasks.at(child).goal.size() - 9);
  }
  // ~100 s of simulated time with the robot pose at 100 Hz throughout.
  EXPECT_GT(top[0]->end, 60 * kNanosPerSecond);
  EXPECT_LT(top[0]->end, 200 * kNanosPerSecond);
  EXPECT_EQ(d.poses_per_frame["Robot"], static_cast<std::size_t>(top[0]->end / (kNanosPerSecond / 100)) + 1);
  // Every task ended, inside its parent.
  for (const auto& [id, t] : d.tasks) {
    EXPECT_NE(t.end, kOpenEnd) << t.name;
    if (t.parent != log::kNoTask) {
      EXPECT_GE(t.begin, d.tasks.at(t.parent).begin);
      EXPECT_LE(t.end, d.tasks.at(t.parent).end);
    }
  }
}

TEST(Scenario, AchieveThatEndedDoneHasItsStateBeginningBeforeItsEnd) {
  for (const char* scenario : {"set-table", "clean-table", "fetch-cup"}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      ScenarioOptions o = quick(scenario, seed);
      DecodedLog d = record_and_decode(o, "achieved");
      int checked = 0;
      for (const auto& [id, t] : d.tasks) {
        if (t.goal.rfind("Achieve(", 0) != 0 || t.outcome != log::TaskStatus::kDone) continue;
        const std::string state = t.goal.substr(8, t.goal.size() - 9);
        EXPECT_TRUE(d.holds(state, t.end - 1) || d.holds(state, t.end))
            << scenario << " seed " << seed << ": " << t.goal << " done at " << t.end;
        if (t.goal.rfind("Achieve(ObjectPlacedAt(", 0) == 0) ++checked;
      }
      if (std::string(scenario) == "set-table") {
        EXPECT_GT(checked, 0);
      }
    }
  }
}

TEST(Scenario, FailuresAreRaisedUnderTheFailedTaskAndRetriedAfter) {
  std::set<std::string> classes;
  int retried = 0, recovered_episodes = 0;
  for (std::uint64_t seed = 1; seed <= 12 && (classes.size() < 2 || retried < 3); ++seed) {
    ScenarioOptions o = quick("set-table", seed);
    o.grasp_failure = 0.4;
    o.perception_miss = 0.3;
    EpisodeSummary s;
    DecodedLog d = record_and_decode(o, "failures", &s);
    for (const auto& f : d.failures) {
      const DecodedTask& raiser = d.tasks.at(f.task);
      EXPECT_EQ(raiser.outcome, log::TaskStatus::kFailed) << f.class_name;
      EXPECT_EQ(raiser.end, f.t);
      EXPECT_TRUE(f.attributes.count("Object") || f.attributes.count("Goal")) << f.class_name;
    }
    if (!s.succeeded) continue;
    ++recovered_episodes;
    EXPECT_TRUE(d.unachieved_goals().empty()) << "seed " << seed;  // everything was recovered
    for (const auto& f : d.failures) {
      classes.insert(f.class_name);
      const DecodedTask& raiser = d.tasks.at(f.task);
      // The retry: a later task of the same routine that succeeded, a sibling or under a later sibling
      // of an ancestor (the handler re-ran the part of the plan that failed).
      for (const auto& [id, t] : d.tasks) {
        if (t.name == raiser.name && t.begin >= raiser.end && t.outcome == log::TaskStatus::kDone &&
            (t.parent == raiser.parent ||
             is_ancestor(d, d.tasks.at(d.tasks.at(raiser.parent).parent).id, id))) {
          ++retried;
          break;
        }
      }
    }
  }
  EXPECT_GT(recovered_episodes, 0);
  EXPECT_TRUE(classes.count("ManipulationFailed"));
  EXPECT_TRUE(classes.count("ObjectNotFound"));
  EXPECT_GE(retried, 3);
}

TEST(Scenario, PerceptionIsPursuedAgainstATimeoutAndTheLoserEvaporates) {
  ScenarioOptions o = quick("set-table", 2);
  o.perception_miss = 0.5;
  DecodedLog d = record_and_decode(o, "pursue");
  int evaporated_detect = 0, evaporated_timeout = 0;
  for (const auto& [id, t] : d.tasks) {
    if (t.outcome != log::TaskStatus::kEvaporated) continue;
    const std::string& parent = d.tasks.at(t.parent).name;
    EXPECT_EQ(parent == "perceive" || parent == "detect" || parent == "navigate" || parent == "park-arms" ||
                  parent == "scan",
              true)
        << t.name << " under " << parent;
    if (t.name == "detect") ++evaporated_detect;
    if (t.name == "monitor-timeout") ++evaporated_timeout;
  }
  EXPECT_GT(evaporated_timeout, 0);  // perception won
  EXPECT_GT(evaporated_detect, 0);   // the timeout won: a miss
}

TEST(Scenario, PerceptionRefinesEquatesAndResolvesDesignators) {
  DecodedLog d = record_and_decode(quick("set-table", 1), "designators");
  int refined = 0;
  for (const auto& [desig, previous] : d.equated_with) {
    const auto& props = d.designator_properties.at(desig);
    EXPECT_GT(props.size(), d.designator_properties.at(previous).size());
    EXPECT_TRUE(d.resolved_to.count(desig));
    ++refined;
  }
  EXPECT_GE(refined, 4);
  std::set<std::string> green, other;
  for (const auto& [desig, value] : d.resolved_to) {
    if (!d.equated_with.count(desig)) continue;
    const auto& props = d.designator_properties.at(desig);
    (std::find(props.begin(), props.end(), "Color(Green)") != props.end() ? green : other).insert(value);
  }
  EXPECT_FALSE(green.empty());  // Q2 has an answer and is not everything
  EXPECT_FALSE(other.empty());
}

TEST(Scenario, CleanRunsHaveNoUnachievedGoals) {
  for (const char* scenario : {"set-table", "fetch-cup"}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      ScenarioOptions o = quick(scenario, seed);
      o.grasp_failure = 0;
      o.perception_miss = 0;
      o.navigation_failure = 0;
      EpisodeSummary s;
      DecodedLog d = record_and_decode(o, "clean", &s);
      EXPECT_TRUE(s.succeeded) << scenario << " " << seed;
      EXPECT_TRUE(d.unachieved_goals().empty()) << scenario << " " << seed << ": " << d.unachieved_goals()[0];
    }
  }
}

TEST(Scenario, BugSameObjectTwiceLeavesExactlyTheFirstCupUnachieved) {
  ScenarioOptions o = quick("set-table", 1);
  o.bug = "same-object-twice";
  EpisodeSummary s;
  DecodedLog d = record_and_decode(o, "bug", &s);
  EXPECT_TRUE(s.succeeded);  // the plan thinks all went well
  EXPECT_EQ(d.unachieved_goals(), std::vector<std::string>{"Achieve(ObjectPlacedAt(Cup1, Table))"});
  EXPECT_TRUE(d.holds("ObjectPlacedAt(Cup1, Counter)", d.top_level()[0]->end));
  o.bug.clear();
  EXPECT_TRUE(record_and_decode(o, "nobug").unachieved_goals().empty());
}

// An episode with an injected bug must not share its name with the correct episode of its seed:
// `cramq diff` pairs the episodes of two databases by name.
TEST(Scenario, EpisodeNameCarriesTheBugWhenOneIsInjected) {
  ScenarioOptions o = quick("set-table", 2);
  EXPECT_EQ(episode_name(o), "set-table-2");
  o.bug = "same-object-twice";
  EXPECT_EQ(episode_name(o), "set-table-2-same-object-twice");
  DecodedLog d = record_and_decode(o, "bugname");
  EXPECT_NE(d.header.metadata_json.find("\"name\":\"set-table-2-same-object-twice\""), std::string::npos)
      << d.header.metadata_json;
}

TEST(Scenario, CleanTableFailsWithObjectNotFoundWhenTheButterIsHidden) {
  int failed = 0, succeeded = 0;
  for (std::uint64_t seed = 1; seed <= 12 && (failed == 0 || succeeded == 0); ++seed) {
    EpisodeSummary s;
    DecodedLog d = record_and_decode(quick("clean-table", seed), "clean_table", &s);
    const auto top = d.top_level();
    ASSERT_EQ(top.size(), 1u);
    if (s.succeeded) {
      ++succeeded;
      EXPECT_TRUE(d.holds("ObjectPlacedAt(Butter1, Fridge)", top[0]->end));
      continue;
    }
    ++failed;
    EXPECT_EQ(s.failure_class, "ObjectNotFound");
    EXPECT_EQ(top[0]->outcome, log::TaskStatus::kFailed);
    const auto unachieved = d.unachieved_goals();
    EXPECT_NE(std::find(unachieved.begin(), unachieved.end(), "Achieve(ObjectPlacedAt(Butter1, Fridge))"),
              unachieved.end());
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(succeeded, 0);
}

TEST(Scenario, WorldEventsAndOccasionsFollowThePaperTables) {
  ScenarioOptions o = quick("set-table", 3);
  o.collision = 1.0;
  DecodedLog d = record_and_decode(o, "events");
  std::set<std::string> kinds;
  for (const auto& [e, t] : d.events) kinds.insert(e.substr(0, e.find('(')));
  for (const char* k : {"LocChange", "PickUp", "PutDown", "ObjectPerceived", "Collision", "CollisionEnd"}) {
    EXPECT_TRUE(kinds.count(k)) << k;
  }
  std::set<std::string> occasion_kinds;
  for (const auto& [occ, intervals] : d.occasions) occasion_kinds.insert(occ.substr(0, occ.find('(')));
  for (const char* k : {"Loc", "ObjectVisible", "ObjectInHand", "ObjectPlacedAt"}) {
    EXPECT_TRUE(occasion_kinds.count(k)) << k;
  }
  EXPECT_TRUE(d.occasions.count("Loc(Robot, Table)"));
  EXPECT_FALSE(d.fluents["robot-moving"].empty());
  EXPECT_FALSE(d.fluents["gripper-state"].empty());
}

TEST(Scenario, InvalidOptionsAreRejectedWithTheOptionNamed) {
  ScenarioOptions o;
  o.scenario = "make-coffee";
  EXPECT_NE(validate(o).message().find("make-coffee"), std::string::npos);
  o = ScenarioOptions{};
  o.grasp_failure = 1.5;
  EXPECT_NE(validate(o).message().find("--grasp-failure"), std::string::npos);
  o = ScenarioOptions{};
  o.scenario = "fetch-cup";
  o.bug = "same-object-twice";
  EXPECT_EQ(validate(o).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace cramq::exec
