#include "corpus.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string_view>
#include <utility>

#include "cramq/exec/scenario.h"
#include "cramq/log/writer.h"

namespace cramq::bench {
namespace {

using log::TaskId;
using log::TaskStatus;
using log::TermId;

constexpr TimeNs kMs = 1'000'000;
// 2026-01-01T00:00:00Z, plus one second per episode number: the header is as deterministic as the rest.
constexpr std::int64_t kEpochNs = 1'767'225'600'000'000'000;

constexpr std::array<std::string_view, 12> kTypes = {"Cup", "Plate", "Bowl",   "Fork", "Knife", "Spoon",
                                                     "Mug", "Glass", "Bottle", "Box",  "Can",   "Sponge"};
constexpr std::array<std::string_view, 8> kColors = {"Green", "Red",    "Blue", "White",
                                                     "Black", "Yellow", "Grey", "Orange"};
constexpr std::array<std::string_view, 4> kSizes = {"Small", "Medium", "Large", "Huge"};
constexpr int kPlaces = 52;
constexpr int kChargingPlace = kPlaces;  // the place after the last, not a place objects go to

// splitmix64: small, fast, and the same on every platform (std:: distributions are not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  bool chance(double p) { return uniform() < p; }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  int between(int lo, int hi) { return lo + below(hi - lo + 1); }

 private:
  std::uint64_t state_;
};

// Places: tables and counters (surfaces), shelves, and containers with doors.
std::string place_name(int i) {
  if (i == kChargingPlace) return "ChargingStation";
  static constexpr std::array<std::pair<std::string_view, int>, 7> kKinds = {{{"Table", 10},
                                                                              {"Counter", 8},
                                                                              {"Shelf", 12},
                                                                              {"Drawer", 10},
                                                                              {"Cupboard", 6},
                                                                              {"Fridge", 3},
                                                                              {"Dishwasher", 3}}};
  for (const auto& [kind, n] : kKinds) {
    if (i < n) return std::string(kind) + std::to_string(i + 1);
    i -= n;
  }
  return "Place" + std::to_string(i);
}
bool is_container(int i) {
  return i >= 30 && i < kPlaces;  // drawers, cupboards, fridges, dishwashers
}

struct Outcome {
  bool ok = true;
  std::string_view failure_class;
  static Outcome success() { return {}; }
  static Outcome failed(std::string_view c) { return {false, c}; }
};

struct Object {
  std::string name;
  std::string_view type, color, size;
  int place = 0;
  log::DesignatorId designator = 0;  // the newest description the plan holds
};

class Episode {
 public:
  Episode(log::Writer& w, std::uint64_t seed, int number, int min_tasks)
      : w_(w),
        rng_(seed * 0x2545f4914f6cdd1dULL + static_cast<std::uint64_t>(number) * 0x9e3779b97f4a7c15ULL + 7),
        number_(number),
        target_tasks_(min_tasks + rng_.below(std::max(1, min_tasks * 2 / 5))) {}

  EpisodeShape run() {
    robot_ = w_.atom("Robot");
    yes_ = w_.atom("True");
    no_ = w_.atom("False");
    robot_frame_ = w_.symbol("Robot");
    // The belief at the start: every object of the episode where it stands, for as long as nobody
    // moves it (some are never moved: those intervals last the whole episode).
    const int objects = std::max(4, target_tasks_ / 80 + 8);
    for (int k = 0; k < objects; ++k) {
      Object o;
      o.type = kTypes[static_cast<std::size_t>(rng_.below(kTypes.size()))];
      o.color = kColors[static_cast<std::size_t>(rng_.below(kColors.size()))];
      o.size = kSizes[static_cast<std::size_t>(rng_.below(kSizes.size()))];
      o.name = std::string(o.type) + "_e" + std::to_string(number_) + "_" + std::to_string(k);
      o.place = rng_.below(kPlaces);
      begin_occasion(loc(o.name, o.place));
      begin_occasion(placed(o.name, o.place));
      object_pose(o, 0);
      objects_.push_back(std::move(o));
    }
    occasion(w_.compound("Powered", std::array{robot_}), 0);  // never ends
    shape_.whole_episode_intervals = 2 * objects + 1;
    fluent("gripper-state", w_.atom("Open"));
    fluent("robot-moving", no_);
    sample_pose();

    const TaskId top = begin("tidy-up");
    std::vector<int> moved;  // objects moved so far, in order
    int fresh = 0;
    while (shape_.tasks < target_tasks_) {
      if (rng_.chance(0.02)) {
        recharge();
        continue;
      }
      // Mostly an object not moved yet; sometimes one moved before (its first goal then no longer holds).
      int k;
      if (fresh < objects && (moved.empty() || rng_.chance(0.85))) {
        k = fresh++;
      } else {
        k = moved.empty() ? rng_.below(objects) : moved[static_cast<std::size_t>(rng_.below(moved.size()))];
      }
      int dest = rng_.below(kPlaces);
      if (dest == objects_[static_cast<std::size_t>(k)].place) dest = (dest + 1) % kPlaces;
      achieve_placed(k, dest);
      moved.push_back(k);
      ++shape_.jobs;
    }
    end(top, TaskStatus::kDone);
    shape_.objects = objects;
    shape_.duration_ns = now_;
    return shape_;
  }

 private:
  // --- terms ---
  TermId atom(std::string_view a) { return w_.atom(a); }
  TermId unary(std::string_view f, TermId a) { return w_.compound(f, std::array{a}); }
  TermId binary(std::string_view f, TermId a, TermId b) { return w_.compound(f, std::array{a, b}); }
  TermId achieve(TermId state) { return unary("Achieve", state); }
  TermId place_atom(int p) { return atom(place_name(p)); }
  TermId robot_loc(int p) { return binary("Loc", robot_, place_atom(p)); }
  TermId loc(const std::string& o, int p) { return binary("Loc", atom(o), place_atom(p)); }
  TermId placed(const std::string& o, int p) { return binary("ObjectPlacedAt", atom(o), place_atom(p)); }
  TermId in_hand(const std::string& o) { return unary("ObjectInHand", atom(o)); }
  TermId visible(const std::string& o) { return unary("ObjectVisible", atom(o)); }

  // --- tasks: sequential, the clock advances only in leaves ---
  TaskId begin(std::string_view routine, TermId goal = log::kNoTerm) {
    const TaskId id = w_.new_task_id();
    const TaskId parent = stack_.empty() ? log::kNoTask : stack_.back();
    w_.task_begin(id, parent, w_.symbol(routine), goal, now_);
    w_.task_status(id, TaskStatus::kActive, now_);
    stack_.push_back(id);
    ++shape_.tasks;
    shape_.max_depth = std::max(shape_.max_depth, static_cast<int>(stack_.size()));
    return id;
  }
  void end(TaskId id, TaskStatus outcome, TermId result = log::kNoTerm) {
    w_.task_end(id, outcome, result, now_);
    stack_.pop_back();
  }
  Outcome done(TaskId id, TermId result = log::kNoTerm) {
    end(id, TaskStatus::kDone, result);
    return Outcome::success();
  }
  Outcome fail(TaskId id, std::string_view failure_class,
               std::initializer_list<std::pair<std::string_view, TermId>> attributes) {
    std::vector<log::FailureAttribute> attrs;
    for (const auto& [key, value] : attributes) attrs.push_back(log::FailureAttribute{w_.symbol(key), value});
    w_.failure(w_.new_failure_id(), id, w_.symbol(failure_class), attrs, now_);
    ++shape_.failures;
    end(id, TaskStatus::kFailed);
    return Outcome::failed(failure_class);
  }
  Outcome propagate(TaskId id, const Outcome& out) {
    end(id, TaskStatus::kFailed);
    return out;
  }
  void sleep(double nominal_ms) {
    now_ += static_cast<TimeNs>(std::llround(nominal_ms * (0.8 + 0.4 * rng_.uniform()) * kMs));
  }
  // A routine that only takes time; `zero_share` of them end when they begin (a command that returns
  // at once).
  void step(std::string_view routine, double nominal_ms, double zero_share = 0.0) {
    const TaskId t = begin(routine);
    if (rng_.chance(zero_share)) {
      ++shape_.zero_length_intervals;
    } else {
      sleep(nominal_ms);
    }
    done(t);
  }

  // --- world state in the log ---
  void begin_occasion(TermId o) {
    w_.occasion_begin(o, now_);
    ++shape_.occasions;
  }
  void end_occasion(TermId o) { w_.occasion_end(o, now_); }
  void occasion(TermId o, TimeNs t) {
    w_.occasion_begin(o, t);
    ++shape_.occasions;
  }
  void fluent(std::string_view name, TermId value) { w_.fluent(w_.symbol(name), value, now_); }
  Eigen::Vector2d place_xy(int p) const { return {(p % 8) * 3.0, (p / 8) * 2.5}; }
  void sample_pose() {
    const double yaw = std::atan2(heading_.y(), heading_.x());
    w_.pose(robot_frame_, now_, Eigen::Vector3d(xy_.x(), xy_.y(), 0.0),
            Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
    ++shape_.pose_samples;
  }
  void object_pose(const Object& o, TimeNs t) {
    const Eigen::Vector2d p = place_xy(o.place);
    w_.pose(w_.symbol(o.name), t, Eigen::Vector3d(p.x() + 0.1, p.y(), 0.8), Eigen::Quaterniond::Identity());
    ++shape_.pose_samples;
  }
  log::DesignatorId designator(log::DesignatorType type, std::initializer_list<TermId> properties) {
    const log::DesignatorId d = w_.new_designator_id();
    const std::vector<TermId> props(properties);
    w_.designator_create(d, type, props, now_);
    ++shape_.designators;
    return d;
  }

  // The achieve pattern's first step: does the state already hold?
  bool check(bool holds) {
    const TaskId t = begin("check");
    if (rng_.chance(0.3)) {
      ++shape_.zero_length_intervals;
    } else {
      sleep(120);
    }
    done(t, holds ? yes_ : no_);
    return holds;
  }

  // --- navigation: achieve -> navigate -> move-base -> follow-path -> follow-waypoint -> servo ->
  // control-step -> motor-command ---
  Outcome achieve_robot_at(int place) {
    const TaskId t = begin("achieve", achieve(robot_loc(place)));
    if (check(robot_place_ == place)) return done(t);
    Outcome out;
    for (int attempt = 0; attempt < 3; ++attempt) {
      out = navigate(place);
      if (out.ok || (out.failure_class != "NavigationFailed" && out.failure_class != "LocalizationLost"))
        break;
    }
    return out.ok ? done(t) : propagate(t, out);
  }

  Outcome navigate(int place) {
    const TaskId t = begin("navigate");
    const log::DesignatorId where = designator(
        log::DesignatorType::kLocation, {unary("Type", atom("Location")), unary("Near", place_atom(place))});
    Pose target;
    target.position = Eigen::Vector3d(place_xy(place).x(), place_xy(place).y() - 0.6, 0.0);
    w_.designator_resolve(where, w_.pose_term(target), now_);
    Outcome out = move_base(place);
    if (!out.ok) return propagate(t, out);
    step("park-arms", 600);
    return done(t);
  }

  void leave_place() {
    if (robot_place_ >= 0) end_occasion(robot_loc(robot_place_));
    for (const std::string& o : seen_) end_occasion(visible(o));
    seen_.clear();
    robot_place_ = -1;
  }

  Outcome move_base(int place) {
    const TaskId t = begin("move-base");
    leave_place();
    fluent("robot-moving", yes_);
    {
      const TaskId plan = begin("plan-path");
      step("query-map", 80, 0.2);
      if (rng_.chance(0.02)) {
        fluent("robot-moving", no_);
        Outcome out = fail(plan, "PathBlocked", {{"Goal", robot_loc(place)}});
        return propagate(t, out);
      }
      step("smooth-path", 60);
      done(plan);
    }
    const TaskId path = begin("follow-path");
    const Eigen::Vector2d from = xy_, to = place_xy(place) - Eigen::Vector2d(0.0, 0.6);
    const int legs = std::clamp(static_cast<int>(std::ceil((to - from).norm() / 1.5)), 2, 8);
    heading_ = (to - from).norm() > 1e-9 ? (to - from).normalized() : heading_;
    for (int leg = 0; leg < legs; ++leg) {
      const TaskId wp = begin("follow-waypoint");
      const Eigen::Vector2d leg_from = xy_,
                            leg_to = from + (to - from) * (static_cast<double>(leg + 1) / legs);
      const int steps = rng_.between(2, 3);
      for (int s = 0; s < steps; ++s) {
        const TaskId servo = begin("servo");
        const TaskId control = begin("control-step");
        sleep(700);
        xy_ = leg_from + (leg_to - leg_from) * (static_cast<double>(s + 1) / steps);
        sample_pose();
        step("motor-command", 0, 1.0);
        done(control);
        if (rng_.chance(0.004)) {
          // The bumper fired: this servo step failed, the waypoint recovers and goes on.
          fail(servo, "CollisionDetected", {{"Object", atom("Chair")}});
          const TaskId rec = begin("recover-from-collision");
          step("back-off", 500);
          step("replan", 200);
          done(rec);
        } else {
          done(servo);
        }
      }
      w_.event(unary("LocChange", robot_), now_);
      done(wp);
      if (rng_.chance(0.006)) {
        fluent("robot-moving", no_);
        const std::string_view c = rng_.chance(0.5) ? "NavigationFailed" : "LocalizationLost";
        Outcome out = fail(path, c, {{"Goal", robot_loc(place)}, {"Location", place_atom(place)}});
        return propagate(t, out);
      }
    }
    done(path);
    xy_ = to;
    fluent("robot-moving", no_);
    robot_place_ = place;
    begin_occasion(robot_loc(place));
    return done(t);
  }

  // --- perception ---
  Outcome perceive(Object& o) {
    const TaskId t = begin("perceive", w_.compound("Perceive", std::array{visible(o.name)}));
    step("look-at", 400);
    const TaskId detect = begin("detect");
    const int scans = rng_.between(1, 2);
    for (int i = 0; i < scans; ++i) {
      const TaskId scan = begin("scan");
      step("segment", 250);
      step("classify", 150, 0.1);
      done(scan);
    }
    if (o.place != robot_place_ || rng_.chance(0.05)) {
      Outcome out =
          fail(detect, "ObjectNotFound", {{"Object", atom(o.name)}, {"Location", place_atom(robot_place_)}});
      return propagate(t, out);
    }
    if (rng_.chance(0.015)) {
      Outcome out = fail(detect, rng_.chance(0.5) ? "PerceptionAmbiguous" : "SensorTimeout",
                         {{"Object", atom(o.name)}});
      return propagate(t, out);
    }
    begin_occasion(visible(o.name));
    seen_.push_back(o.name);
    w_.event(unary("ObjectPerceived", atom(o.name)), now_);
    // The perceived description is richer than the plan's; equate it to the plan's and resolve it.
    const log::DesignatorId perceived = designator(
        log::DesignatorType::kObject, {unary("Type", atom(o.type)), unary("Color", atom(o.color)),
                                       unary("Size", atom(o.size)), unary("At", place_atom(o.place))});
    w_.designator_equate(perceived, o.designator, now_);
    w_.designator_resolve(perceived, atom(o.name), now_);
    o.designator = perceived;
    done(detect, w_.designator_ref(perceived));
    return done(t, w_.designator_ref(perceived));
  }

  // --- manipulation ---
  void gripper(bool open) {
    step(open ? "open-gripper" : "close-gripper", 400);
    fluent("gripper-state", atom(open ? "Open" : "Closed"));
  }
  void arm_motion(double ms) {
    const TaskId m = begin("move-arm");
    step("plan-arm", 150, 0.1);
    const TaskId traj = begin("execute-trajectory");
    step("joint-step", ms / 2);
    step("joint-step", ms / 2);
    done(traj);
    done(m);
  }

  Outcome grasp(Object& o) {
    const TaskId t = begin("grasp");
    designator(log::DesignatorType::kAction,
               {unary("Type", atom("Grasping")), unary("Object", w_.designator_ref(o.designator))});
    gripper(true);
    arm_motion(1000);
    gripper(false);
    const double r = rng_.uniform();
    if (r < 0.10) {
      gripper(true);
      static constexpr std::array<std::string_view, 4> kClasses = {"ManipulationFailed", "GripperSlipped",
                                                                   "ArmJointLimit", "ObjectUnreachable"};
      const std::string_view c = kClasses[static_cast<std::size_t>(r < 0.06   ? 0
                                                                   : r < 0.08 ? 1
                                                                   : r < 0.09 ? 2
                                                                              : 3)];
      return fail(t, c, {{"Object", atom(o.name)}});
    }
    end_occasion(loc(o.name, o.place));
    end_occasion(placed(o.name, o.place));
    // The fingers touch the object once: an interval of zero length.
    const TermId contact = binary("Contact", atom("Gripper"), atom(o.name));
    begin_occasion(contact);
    end_occasion(contact);
    ++shape_.zero_length_intervals;
    begin_occasion(in_hand(o.name));
    w_.event(unary("PickUp", atom(o.name)), now_);
    held_ = &o;
    arm_motion(700);  // lift
    return done(t);
  }

  Outcome at_location_fetch(Object& o, int place) {
    const TaskId t = begin("at-location", unary("AtLocation", place_atom(place)));
    Outcome out = achieve_robot_at(place);
    if (!out.ok) return propagate(t, out);
    out = perceive(o);
    if (!out.ok) return propagate(t, out);
    for (int attempt = 0; attempt < 3; ++attempt) {
      out = grasp(o);
      if (out.ok || (out.failure_class != "ManipulationFailed" && out.failure_class != "GripperSlipped"))
        break;
    }
    return out.ok ? done(t) : propagate(t, out);
  }

  Outcome achieve_in_hand(Object& o) {
    const TaskId t = begin("achieve", achieve(in_hand(o.name)));
    if (check(held_ == &o)) return done(t);
    if (o.designator == 0) {
      o.designator = designator(log::DesignatorType::kObject,
                                {unary("Type", atom(o.type)), unary("Color", atom(o.color))});
    }
    // The plan believes the object is where it was put, or (a stale belief) one place further.
    const std::array<int, 2> candidates = {rng_.chance(0.1) ? (o.place + 1) % kPlaces : o.place, o.place};
    Outcome out;
    for (int attempt = 0; attempt < 3; ++attempt) {
      out = at_location_fetch(o, candidates[static_cast<std::size_t>(std::min(attempt, 1))]);
      if (out.ok) return done(t, w_.designator_ref(o.designator));
      if (out.failure_class != "ObjectNotFound" && out.failure_class != "ManipulationFailed") break;
    }
    return propagate(t, out);
  }

  Outcome put_down(Object& o, int place) {
    const TaskId t = begin("put-down");
    designator(log::DesignatorType::kAction,
               {unary("Type", atom("PuttingDown")), unary("Object", w_.designator_ref(o.designator)),
                unary("Location", place_atom(place))});
    if (is_container(place)) {
      const TaskId door = begin("open-door");
      step("move-arm", 900);
      if (rng_.chance(0.03)) {
        Outcome out = fail(door, "DoorStuck", {{"Location", place_atom(place)}});
        return propagate(t, out);
      }
      done(door);
    }
    if (rng_.chance(0.02)) {
      Outcome out = fail(begin("find-free-spot"), "PlacementBlocked", {{"Location", place_atom(place)}});
      return propagate(t, out);
    }
    arm_motion(900);
    gripper(true);
    set_down(o, place);
    w_.event(unary("PutDown", atom(o.name)), now_);
    arm_motion(600);  // retract
    if (is_container(place)) step("close-door", 1200);
    return done(t);
  }

  void set_down(Object& o, int place) {
    end_occasion(in_hand(o.name));
    o.place = place;
    begin_occasion(loc(o.name, place));
    begin_occasion(placed(o.name, place));
    object_pose(o, now_);
    held_ = nullptr;
  }

  void achieve_placed(int k, int dest) {
    Object& o = objects_[static_cast<std::size_t>(k)];
    const TaskId t = begin("achieve", achieve(placed(o.name, dest)));
    if (check(o.place == dest && held_ != &o)) {
      done(t);
      return;
    }
    Outcome out = achieve_in_hand(o);
    if (out.ok) out = achieve_robot_at(dest);
    if (out.ok) out = put_down(o, dest);
    if (!out.ok && held_ == &o) {
      // Nothing more to do with it: set it down where the robot stands (or where it was).
      const TaskId r = begin("release-object");
      sleep(800);
      set_down(o, robot_place_ >= 0 && robot_place_ < kPlaces ? robot_place_ : o.place);
      done(r);
    }
    if (out.ok) {
      done(t);
    } else {
      propagate(t, out);
    }
  }

  void recharge() {
    const TaskId t = begin("recharge");
    const TaskId monitor = begin("check-battery");
    sleep(50);
    fail(monitor, "BatteryLow", {{"Level", w_.integer(rng_.between(5, 15))}});
    if (achieve_robot_at(kChargingPlace).ok) {
      step("charge", 600'000);  // ten minutes: a long task among short ones
      done(t);
    } else {
      end(t, TaskStatus::kFailed);
    }
  }

  log::Writer& w_;
  Rng rng_;
  int number_;
  int target_tasks_;
  TimeNs now_ = 0;
  std::vector<TaskId> stack_;
  std::vector<Object> objects_;
  std::vector<std::string> seen_;  // objects visible from where the robot stands
  Object* held_ = nullptr;
  int robot_place_ = -1;
  Eigen::Vector2d xy_{0.0, -1.0}, heading_{1.0, 0.0};
  TermId robot_ = 0, yes_ = 0, no_ = 0;
  log::SymbolId robot_frame_ = 0;
  EpisodeShape shape_;
};

}  // namespace

std::string episode_name(std::uint64_t seed, int number) {
  return "deep-" + std::to_string(seed) + "-" + std::to_string(number);
}

Result<EpisodeShape> write_episode(std::uint64_t seed, int number, int min_tasks, const std::string& path) {
  if (min_tasks < 1) return Status::invalid_argument("the episode needs at least one task");
  log::EpisodeInfo info;
  const std::string name = episode_name(seed, number);
  info.metadata_json = R"({"name":")" + name + R"(","scenario":"deep","seed":)" + std::to_string(seed) +
                       R"(,"generator":"bench/corpus"})";
  // A UUID from the seed and the number (version 8, RFC 9562), so that the same episode imports once.
  Rng uuid_rng(seed ^ (static_cast<std::uint64_t>(number) << 32) ^ 0x6a09e667f3bcc908ULL);
  for (int half = 0; half < 2; ++half) {
    const std::uint64_t h = uuid_rng.next();
    for (int i = 0; i < 8; ++i)
      info.uuid[static_cast<std::size_t>(half * 8 + i)] = static_cast<std::uint8_t>(h >> (8 * i));
  }
  info.uuid[6] = static_cast<std::uint8_t>((info.uuid[6] & 0x0f) | 0x80);
  info.uuid[8] = static_cast<std::uint8_t>((info.uuid[8] & 0x3f) | 0x80);
  info.wall_clock_start_ns = kEpochNs + static_cast<std::int64_t>(number) * 1'000'000'000;
  auto writer = log::Writer::open(exec::deterministic_writer_options(path), info);
  if (!writer.is_ok()) return writer.status();
  EpisodeShape shape = Episode(**writer, seed, number, min_tasks).run();
  CRAMQ_RETURN_IF_ERROR((*writer)->close());
  shape.name = name;
  shape.path = path;
  return shape;
}

Result<std::vector<EpisodeShape>> write_corpus(const CorpusOptions& options, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::io_error(dir + ": " + ec.message());
  std::vector<EpisodeShape> shapes;
  for (int i = 0; i < options.episodes; ++i) {
    const int number = options.first_episode + i;
    auto shape = write_episode(options.seed, number, options.min_tasks,
                               dir + "/" + episode_name(options.seed, number) + ".cramlog");
    if (!shape.is_ok()) return shape.status();
    shapes.push_back(std::move(*shape));
  }
  return shapes;
}

}  // namespace cramq::bench
