// A second corpus generator for the race (issue 13 item 5): episodes whose shape differs from
// `cramq record`'s, written with the public cramq::log::Writer API, deterministic from a seed.
//
// What differs from set-table: every episode has object instances of its own (`Cup_e17_3`, never
// seen in another episode), task trees 12 levels deep, 10,000+ tasks per episode, 52 places shared by
// all episodes, 14 failure classes, intervals from zero length to the whole episode, navigation that
// serves grasps (the paper's Q1) and navigation that does not (the robot going to put something
// down). The vocabulary is the executor's (docs/executor.md): Achieve(Loc(Robot, place)),
// Achieve(ObjectInHand(o)), Achieve(ObjectPlacedAt(o, place)), Perceive(ObjectVisible(o)), the
// occasions Loc, ObjectPlacedAt, ObjectInHand and ObjectVisible, object designators with Type, Color
// and At, equated to the perceived description and resolved to the object, and a robot pose stream.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cramq/core/status.h"

namespace cramq::bench {

struct CorpusOptions {
  std::uint64_t seed = 1;
  int episodes = 1;
  int first_episode = 0;  // episode numbers first_episode .. first_episode + episodes - 1
  // Each episode runs jobs until it has at least this many tasks (plus up to 40 %, from the seed).
  int min_tasks = 10'000;
};

// What was written, for the generator's summary and the tests.
struct EpisodeShape {
  std::string name;  // the episode's name (metadata "name"): deep-<seed>-<number>
  std::string path;
  std::int64_t tasks = 0;
  int max_depth = 0;  // the top-level task is depth 1
  int objects = 0;    // object instances of this episode
  std::int64_t jobs = 0;
  std::int64_t failures = 0;
  std::int64_t occasions = 0;                // occasion intervals begun
  std::int64_t zero_length_intervals = 0;    // occasions and tasks that end when they begin
  std::int64_t whole_episode_intervals = 0;  // occasions begun at 0 and never ended
  std::int64_t pose_samples = 0;
  std::int64_t designators = 0;
  std::int64_t duration_ns = 0;
};

// The episode's name, for the episode with this number.
std::string episode_name(std::uint64_t seed, int number);

// Writes episode `number` of the corpus of `seed` to `path` (one .cramlog).
Result<EpisodeShape> write_episode(std::uint64_t seed, int number, int min_tasks, const std::string& path);

// Writes options.episodes episodes into `dir` (created if missing) as <name>.cramlog.
Result<std::vector<EpisodeShape>> write_corpus(const CorpusOptions& options, const std::string& dir);

}  // namespace cramq::bench
