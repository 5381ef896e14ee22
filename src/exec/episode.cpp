// One episode: options -> world and plan -> runtime -> log.
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "cramq/exec/scenario.h"
#include "scenario_setup.h"

namespace cramq::exec {
namespace {

// 2026-01-01T00:00:00Z: episodes "start" at a fixed instant plus one second per seed, so that the
// header is as deterministic as the rest of the log.
constexpr std::int64_t kEpochNs = 1'767'225'600'000'000'000;

std::uint64_t fnv1a(std::string_view text, std::uint64_t basis) {
  std::uint64_t h = basis;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return h;
}

nlohmann::json options_object(const ScenarioOptions& o) {
  nlohmann::json j;
  j["objects"] = o.objects;
  j["pose_rate_hz"] = o.pose_rate_hz;
  j["grasp_failure"] = o.grasp_failure;
  j["perception_miss"] = o.perception_miss;
  j["navigation_failure"] = o.navigation_failure;
  j["collision"] = o.collision;
  j["bug"] = o.bug;
  return j;
}

bool valid_probability(double p) {
  return std::isfinite(p) && p >= 0.0 && p <= 1.0;
}

}  // namespace

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> kNames{"set-table", "clean-table", "fetch-cup"};
  return kNames;
}

const std::vector<std::string>& bug_names() {
  static const std::vector<std::string> kNames{"same-object-twice"};
  return kNames;
}

Status validate(const ScenarioOptions& o) {
  bool known = false;
  for (const std::string& s : scenario_names()) known = known || s == o.scenario;
  if (!known)
    return Status::invalid_argument("unknown scenario '" + o.scenario +
                                    "' (set-table, clean-table, fetch-cup)");
  if (o.objects < 1 || o.objects > 50) return Status::invalid_argument("--objects must be in 1..50");
  if (!std::isfinite(o.pose_rate_hz) || o.pose_rate_hz < 1.0 || o.pose_rate_hz > 1000.0) {
    return Status::invalid_argument("--pose-rate must be in 1..1000 Hz");
  }
  if (!valid_probability(o.grasp_failure))
    return Status::invalid_argument("--grasp-failure must be in [0, 1]");
  if (!valid_probability(o.perception_miss))
    return Status::invalid_argument("--perception-miss must be in [0, 1]");
  if (!valid_probability(o.navigation_failure)) {
    return Status::invalid_argument("--navigation-failure must be in [0, 1]");
  }
  if (!valid_probability(o.collision)) return Status::invalid_argument("--collision must be in [0, 1]");
  if (!o.bug.empty()) {
    if (o.bug != "same-object-twice")
      return Status::invalid_argument("unknown bug '" + o.bug + "' (same-object-twice)");
    if (o.scenario != "set-table")
      return Status::invalid_argument("--bug same-object-twice needs --scenario set-table");
  }
  return Status::ok();
}

std::string options_json(const ScenarioOptions& options) {
  return options_object(options).dump();
}

std::string episode_name(const ScenarioOptions& options) {
  std::string name = options.scenario + "-" + std::to_string(options.seed);
  if (!options.bug.empty()) name += "-" + options.bug;
  return name;
}

log::EpisodeInfo episode_info(const ScenarioOptions& options) {
  nlohmann::json meta;
  meta["name"] = episode_name(options);
  meta["scenario"] = options.scenario;
  meta["seed"] = options.seed;
  meta["options"] = options_object(options);
  meta["executor"] = "cramq-sim";
  log::EpisodeInfo info;
  info.metadata_json = meta.dump();
  // A name-based UUID (version 8, RFC 9562): two FNV-1a hashes of everything the episode follows from.
  const std::string key =
      "cramq-sim\n" + options.scenario + "\n" + std::to_string(options.seed) + "\n" + options_json(options);
  const std::uint64_t h[2] = {fnv1a(key, 0xcbf29ce484222325ULL), fnv1a(key, 0x84222325cbf29ce4ULL)};
  for (int i = 0; i < 16; ++i)
    info.uuid[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(h[i / 8] >> (8 * (i % 8)));
  info.uuid[6] = static_cast<std::uint8_t>((info.uuid[6] & 0x0f) | 0x80);
  info.uuid[8] = static_cast<std::uint8_t>((info.uuid[8] & 0x3f) | 0x80);
  info.wall_clock_start_ns =
      kEpochNs + static_cast<std::int64_t>(options.seed % 1'000'000'000) * 1'000'000'000;
  return info;
}

Result<EpisodeSummary> run_episode(const ScenarioOptions& options, log::Writer& writer) {
  CRAMQ_RETURN_IF_ERROR(validate(options));
  Random rng(fnv1a(options.scenario, options.seed * 0x9e3779b97f4a7c15ULL + 1));
  Setup setup = make_setup(options, rng);
  Runtime rt(writer);
  PlanContext c{rt, setup.world, rng, options, {}, {}, {}};

  // The belief at the start: where everything is, the robot idle with an open gripper.
  for (const SimObject& o : setup.world.objects()) {
    rt.occasion_begin(rt.compound("Loc", {rt.atom(o.name), rt.atom(o.place)}));
    rt.occasion_begin(rt.compound("ObjectPlacedAt", {rt.atom(o.name), rt.atom(o.place)}));
    Pose pose;
    pose.position = o.position;
    rt.pose(rt.symbol(o.name), pose, 0);
  }
  rt.fluent("robot-moving", rt.atom("False"));
  rt.fluent("gripper-state", rt.atom("Open"));

  // The pose stream: the robot at the configured rate, a carried object at a tenth of it.
  const log::SymbolId robot = rt.symbol("Robot");
  const auto period = static_cast<TimeNs>(std::llround(1e9 / options.pose_rate_hz));
  std::uint64_t sample = 0;
  rt.set_sampler(period, [&](TimeNs t) {
    const BasePose base = setup.world.robot_at(t);
    const Pose pose = World::to_pose(base);
    writer.pose(robot, t, pose.position, pose.orientation);
    if (!c.held.empty() && sample % 10 == 0) {
      writer.pose(rt.symbol(c.held), t, World::gripper_position(base), Eigen::Quaterniond::Identity());
    }
    ++sample;
  });

  Result<Outcome> outcome =
      rt.run(top_level(c, setup.routine, setup.placements, setup.bug_same_object_twice));
  if (!outcome.is_ok()) return outcome.status();
  EpisodeSummary summary;
  summary.succeeded = outcome->ok;
  summary.failure_class = outcome->failure_class;
  summary.tasks = rt.tasks_started();
  summary.failures = rt.failures_raised();
  summary.duration = rt.now();
  return summary;
}

Result<EpisodeSummary> record_episode(const ScenarioOptions& options,
                                      const log::WriterOptions& writer_options) {
  CRAMQ_RETURN_IF_ERROR(validate(options));
  Result<std::unique_ptr<log::Writer>> writer = log::Writer::open(writer_options, episode_info(options));
  if (!writer.is_ok()) return writer.status();
  Result<EpisodeSummary> summary = run_episode(options, **writer);
  Status closed = (*writer)->close();
  if (!summary.is_ok()) return summary.status();
  if (!closed.ok()) return closed;
  summary->writer = (*writer)->stats();
  return summary;
}

log::WriterOptions deterministic_writer_options(const std::string& path) {
  log::WriterOptions w;
  w.path = path;
  // Chunks end where the records say, never on the background thread's timer, so identical runs give
  // identical bytes while the writer still streams every flush_interval (a crash loses at most the
  // open chunk). Smaller chunks than the default bound that loss at some cost in compression.
  w.chunk_boundaries = log::ChunkBoundaries::kContent;
  w.chunk_bytes = kDeterministicChunkBytes;
  return w;
}

}  // namespace cramq::exec
