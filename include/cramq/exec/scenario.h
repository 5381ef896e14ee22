// Scenarios: whole episodes of the simulated kitchen, recorded through the log writer.
//
//   set-table    bring `objects` objects (cups, plates, bowls, ...) from where they are to the Table
//   clean-table  put the butter from the Table into the Fridge and the dishes into the Sink; in some
//                seeds the butter is occluded and the episode fails with ObjectNotFound
//   fetch-cup    find a cup (its place is not known: search Cupboard, Counter, Sink) and bring it to the
//                Table
// Bug `same-object-twice` (set-table only): after setting the table the plan puts "a cup" on the
// Counter, and "a cup" resolves to the cup already on the Table, so that goal is undone.
//
// Everything about an episode follows from its ScenarioOptions: the same options give the same log,
// byte for byte (see docs/executor.md for the writer options that needs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cramq/core/status.h"
#include "cramq/core/time.h"
#include "cramq/log/writer.h"

namespace cramq::exec {

struct ScenarioOptions {
  std::string scenario = "set-table";
  std::uint64_t seed = 1;
  int objects = 4;                   // set-table: objects to bring; others: extra objects in the scene
  double pose_rate_hz = 100.0;       // robot pose samples per second
  double grasp_failure = 0.1;        // probability that one grasp attempt fails (ManipulationFailed)
  double perception_miss = 0.1;      // probability that one perception attempt misses a visible object
  double navigation_failure = 0.03;  // probability that one navigation fails (NavigationFailed)
  double collision = 0.3;            // probability of bumping the chair when driving past it
  std::string bug;                   // "" or "same-object-twice"
};

const std::vector<std::string>& scenario_names();  // set-table, clean-table, fetch-cup
const std::vector<std::string>& bug_names();       // same-object-twice

// InvalidArgument naming the offending option.
Status validate(const ScenarioOptions& options);

// The options as the JSON object stored in the episode metadata under "options".
std::string options_json(const ScenarioOptions& options);
// The episode's name: "<scenario>-<seed>", or "<scenario>-<seed>-<bug>" when a bug is injected (so an
// episode with the bug is never mistaken for, or paired by name with, the correct one of its seed).
std::string episode_name(const ScenarioOptions& options);
// Header data: name episode_name(options), a UUID hashed from the options, a fixed wall-clock start.
log::EpisodeInfo episode_info(const ScenarioOptions& options);

struct EpisodeSummary {
  bool succeeded = false;     // the top-level task ended Done
  std::string failure_class;  // of the unrecovered failure, when it did not
  std::uint64_t tasks = 0;
  std::uint64_t failures = 0;  // raised, recovered or not
  TimeNs duration = 0;         // simulated
  log::WriterStats writer;     // filled by record_episode
};

// Runs one episode, writing it through `writer` (which the caller opened and closes).
Result<EpisodeSummary> run_episode(const ScenarioOptions& options, log::Writer& writer);

// Opens a writer with `writer_options` and episode_info(options), runs the episode, closes the log.
Result<EpisodeSummary> record_episode(const ScenarioOptions& options,
                                      const log::WriterOptions& writer_options);

// Writer options that make the file a pure function of the events: chunks close where the encoded
// records reach kDeterministicChunkBytes (log::ChunkBoundaries::kContent), so the same options give
// the same bytes, while complete chunks still reach the file every flush interval.
inline constexpr std::size_t kDeterministicChunkBytes = 64u << 10;
log::WriterOptions deterministic_writer_options(const std::string& path);

}  // namespace cramq::exec
