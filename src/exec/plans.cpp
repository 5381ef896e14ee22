#include "plans.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

namespace cramq::exec {
namespace {

using log::TermId;

constexpr int kNavigationAttempts = 3;
constexpr int kGraspAttempts = 3;
constexpr double kLegMetres = 0.5;  // navigation waypoints are this far apart
constexpr double kPerceptionTimeoutMs = 3000;

// Durations vary a little around their nominal value, as real motions do.
TimeNs duration(PlanContext& c, double nominal_ms) {
  return static_cast<TimeNs>(std::llround(nominal_ms * c.rng.uniform(0.85, 1.15) * 1e6));
}

TermId atom(PlanContext& c, std::string_view name) {
  return c.rt.atom(name);
}
TermId unary(PlanContext& c, std::string_view functor, std::string_view a) {
  return c.rt.compound(functor, {c.rt.atom(a)});
}
TermId binary(PlanContext& c, std::string_view functor, std::string_view a, std::string_view b) {
  return c.rt.compound(functor, {c.rt.atom(a), c.rt.atom(b)});
}
TermId achieve(PlanContext& c, TermId state) {
  return c.rt.compound("Achieve", {state});
}
TermId yes(PlanContext& c) {
  return c.rt.atom("True");
}

// A routine that only takes time (an arm motion, a gripper command, ...).
Plan step(PlanContext& c, std::string routine, double nominal_ms) {
  TaskScope task(c.rt, routine);
  co_await c.rt.sleep(duration(c, nominal_ms));
  co_return task.done();
}

Plan wait_for(PlanContext& c, std::string routine, double ms) {
  TaskScope task(c.rt, routine);
  co_await c.rt.sleep(static_cast<TimeNs>(ms * 1e6));
  co_return task.done();
}

Plan gripper(PlanContext& c, bool open) {
  TaskScope task(c.rt, open ? "open-gripper" : "close-gripper");
  co_await c.rt.sleep(duration(c, 500));
  c.rt.fluent("gripper-state", atom(c, open ? "Open" : "Closed"));
  co_return task.done();
}

// The achieve pattern's first step: does the state already hold? Result True or False.
Plan check_holds(PlanContext& c, TermId occasion) {
  TaskScope task(c.rt, "check");
  co_await c.rt.sleep(duration(c, 150));
  co_return task.done(c.rt.holds(occasion) ? yes(c) : atom(c, "False"));
}

log::DesignatorId object_designator(PlanContext& c, const std::string& object) {
  auto it = c.designators.find(object);
  if (it != c.designators.end()) return it->second;
  const SimObject* o = c.world.find_object(object);
  const log::DesignatorId d = c.rt.designator_create(log::DesignatorType::kObject,
                                                     {unary(c, "Type", o != nullptr ? o->type : "Thing")});
  c.designators.emplace(object, d);
  return d;
}

void log_object_pose(PlanContext& c, const SimObject& o) {
  Pose pose;
  pose.position = o.position;
  c.rt.pose(c.rt.symbol(o.name), pose, c.rt.now());
}

// One straight (or turning) motion of the base; the pose stream interpolates it.
Plan drive_leg(PlanContext& c, std::string routine, BasePose to) {
  TaskScope task(c.rt, routine);
  const BasePose from = c.world.robot_target();
  const TimeNs d = std::max(World::drive_time((to.xy - from.xy).norm()), World::turn_time(to.yaw - from.yaw));
  c.world.start_motion(to, c.rt.now(), d);
  co_await c.rt.sleep(d);
  co_return task.done();
}

void leave_place(PlanContext& c) {
  if (!c.robot_place.empty()) c.rt.occasion_end(binary(c, "Loc", "Robot", c.robot_place));
  c.robot_place.clear();
  for (const SimObject& o : c.world.objects()) c.rt.occasion_end(unary(c, "ObjectVisible", o.name));
}

Plan move_base(PlanContext& c, std::string place, BasePose target) {
  TaskScope task(c.rt, "move-base");
  leave_place(c);
  c.rt.fluent("robot-moving", yes(c));
  co_await step(c, "plan-path", 300);
  const BasePose start = c.world.robot_target();
  const Eigen::Vector2d delta = target.xy - start.xy;
  const double distance = delta.norm();
  const double heading = distance > 1e-6 ? std::atan2(delta.y(), delta.x()) : start.yaw;
  const int legs = std::max(1, static_cast<int>(std::ceil(distance / kLegMetres)));
  const bool bump = c.world.passes_chair(start.xy, target.xy) && c.rng.chance(c.options.collision);
  const int bump_leg = static_cast<int>(c.rng.below(static_cast<std::uint64_t>(legs)));
  const bool breaks = c.rng.chance(c.options.navigation_failure);
  const int break_leg = static_cast<int>(c.rng.below(static_cast<std::uint64_t>(legs)));

  co_await drive_leg(c, "turn", BasePose{start.xy, heading});
  for (int i = 0; i < legs; ++i) {
    co_await drive_leg(c, "follow-waypoint",
                       BasePose{start.xy + delta * (static_cast<double>(i + 1) / legs), heading});
    c.rt.event(unary(c, "LocChange", "Robot"));
    if (bump && i == bump_leg) {
      const TermId collision = binary(c, "Collision", "Robot", "Chair");
      c.rt.event(collision);
      co_await step(c, "recover-from-collision", 600);
      c.rt.event(binary(c, "CollisionEnd", "Robot", "Chair"));
    }
    if (breaks && i == break_leg) {
      // The base controller gave up (a blocked path): the robot stands where it stopped.
      c.rt.fluent("robot-moving", atom(c, "False"));
      co_return task.fail("NavigationFailed",
                          {{"Goal", binary(c, "Loc", "Robot", place)}, {"Location", atom(c, place)}});
    }
  }
  co_await drive_leg(c, "turn", target);
  c.rt.fluent("robot-moving", atom(c, "False"));
  c.robot_place = place;
  c.rt.occasion_begin(binary(c, "Loc", "Robot", place));
  co_return task.done();
}

Plan park_arms(PlanContext& c) {
  TaskScope task(c.rt, "park-arms");
  co_await step(c, "move-arm", 900);
  co_return task.done();
}

// Looks for `object` until it is seen (`sees`) — otherwise until evaporated by the perceive timeout.
Plan detect(PlanContext& c, std::string object, bool sees) {
  TaskScope task(c.rt, "detect");
  if (!sees) {
    // Bounded only as a guard against a missing timeout: the pursue evaporates this long before.
    for (int i = 0; i < 1000; ++i) co_await step(c, "scan", 500);
    co_return task.fail("ObjectNotFound", {{"Object", atom(c, object)}});
  }
  const int scans = 1 + static_cast<int>(c.rng.below(2));
  for (int i = 0; i < scans; ++i) co_await step(c, "scan", 500);
  const SimObject& o = *c.world.find_object(object);
  c.rt.occasion_begin(unary(c, "ObjectVisible", object));
  c.rt.event(unary(c, "ObjectPerceived", object));
  // The perceived description is richer than the one the plan looked for; equate and resolve it.
  std::vector<TermId> properties{unary(c, "Type", o.type), unary(c, "Color", o.color)};
  if (!o.contents.empty()) properties.push_back(unary(c, "Contains", o.contents));
  properties.push_back(unary(c, "At", o.place));
  const log::DesignatorId previous = object_designator(c, object);
  const log::DesignatorId perceived = c.rt.designator_create(log::DesignatorType::kObject, properties);
  c.rt.designator_equate(perceived, previous);
  c.rt.designator_resolve(perceived, atom(c, object));
  c.designators[object] = perceived;
  co_return task.done(c.rt.writer().designator_ref(perceived));
}

Plan at_location_fetch(PlanContext& c, std::string object, std::string place, int reposition) {
  TaskScope task(c.rt, "at-location", c.rt.compound("AtLocation", {atom(c, place)}));
  Outcome out = co_await achieve_robot_at(c, place);
  if (!out.ok) co_return task.propagate(out);
  if (reposition > 0) {
    // The last look from here missed: look again from a little aside.
    out = co_await navigate(c, place, reposition);
    if (!out.ok) co_return task.propagate(out);
  }
  out = co_await perceive(c, object);
  if (!out.ok) co_return task.propagate(out);
  for (int attempt = 0; attempt < kGraspAttempts; ++attempt) {
    out = co_await grasp(c, object);
    if (out.ok || out.failure_class != "ManipulationFailed") break;
  }
  if (!out.ok) co_return task.propagate(out);
  co_return task.done();
}

}  // namespace

Plan navigate(PlanContext& c, std::string place, int variant) {
  TaskScope task(c.rt, "navigate");
  const BasePose target = c.world.stand_pose(*c.world.find_place(place), variant);
  const log::DesignatorId where = c.rt.designator_create(
      log::DesignatorType::kLocation, {unary(c, "Type", "Location"), unary(c, "Near", place)});
  c.rt.designator_resolve(where, c.rt.writer().pose_term(World::to_pose(target)));
  std::vector<Plan> branches;
  branches.push_back(move_base(c, place, target));
  branches.push_back(park_arms(c));
  auto join = c.rt.par(std::move(branches));
  JoinResult r = co_await join;
  if (!r.ok) co_return task.propagate(r.outcomes[r.decided_by]);
  co_return task.done();
}

Plan achieve_robot_at(PlanContext& c, std::string place) {
  const TermId at = binary(c, "Loc", "Robot", place);
  TaskScope task(c.rt, "achieve", achieve(c, at));
  Outcome held = co_await check_holds(c, at);
  if (held.result == yes(c)) co_return task.done();
  Outcome out;
  for (int attempt = 0; attempt < kNavigationAttempts; ++attempt) {
    out = co_await navigate(c, place, attempt);
    if (out.ok || out.failure_class != "NavigationFailed") break;
  }
  if (!out.ok) co_return task.propagate(out);
  co_return task.done();
}

Plan perceive(PlanContext& c, std::string object) {
  const TermId visible = unary(c, "ObjectVisible", object);
  TaskScope task(c.rt, "perceive", c.rt.compound("Perceive", {visible}));
  co_await step(c, "look-at", 400);
  const SimObject* o = c.world.find_object(object);
  const bool sees = o != nullptr && c.world.visible_from(*o, c.world.robot_target()) &&
                    !c.rng.chance(c.options.perception_miss);
  std::vector<Plan> branches;
  branches.push_back(detect(c, object, sees));
  branches.push_back(wait_for(c, "monitor-timeout", kPerceptionTimeoutMs));
  auto join = c.rt.pursue(std::move(branches));
  JoinResult r = co_await join;
  if (r.decided_by == 0 && r.ok) co_return task.done(r.outcomes[0].result);
  co_return task.fail("ObjectNotFound",
                      {{"Object", atom(c, object)},
                       {"Location", atom(c, c.robot_place.empty() ? "Nowhere" : c.robot_place)}});
}

Plan grasp(PlanContext& c, std::string object) {
  TaskScope task(c.rt, "grasp");
  const log::DesignatorId od = object_designator(c, object);
  c.rt.designator_create(
      log::DesignatorType::kAction,
      {unary(c, "Type", "Grasping"), c.rt.compound("Object", {c.rt.writer().designator_ref(od)})});
  co_await gripper(c, true);
  co_await step(c, "move-arm", 1100);  // pre-grasp pose
  co_await step(c, "move-arm", 700);   // approach
  co_await gripper(c, false);
  if (c.rng.chance(c.options.grasp_failure)) {
    // The fingers closed on nothing: let go, back off, and report.
    co_await gripper(c, true);
    co_await step(c, "move-arm", 600);
    co_return task.fail("ManipulationFailed", {{"Object", atom(c, object)}});
  }
  SimObject& o = *c.world.find_object(object);
  c.rt.occasion_end(binary(c, "Loc", object, o.place));
  c.rt.occasion_end(binary(c, "ObjectPlacedAt", object, o.place));
  c.rt.occasion_begin(unary(c, "ObjectInHand", object));
  c.rt.event(unary(c, "PickUp", object));
  c.rt.event(unary(c, "LocChange", object));
  o.place.clear();
  o.position = World::gripper_position(c.world.robot_target());
  c.held = object;
  log_object_pose(c, o);
  co_await step(c, "move-arm", 800);  // lift
  co_return task.done();
}

Plan put_down(PlanContext& c, std::string object, std::string place) {
  TaskScope task(c.rt, "put-down");
  const log::DesignatorId od = object_designator(c, object);
  c.rt.designator_create(
      log::DesignatorType::kAction,
      {unary(c, "Type", "PuttingDown"), c.rt.compound("Object", {c.rt.writer().designator_ref(od)}),
       unary(c, "Location", place)});
  const Place& p = *c.world.find_place(place);
  if (p.container) co_await step(c, "open-door", 1800);
  co_await step(c, "move-arm", 1000);
  co_await gripper(c, true);
  SimObject& o = *c.world.find_object(object);
  const int slot =
      static_cast<int>(std::count_if(c.world.objects().begin(), c.world.objects().end(),
                                     [&](const SimObject& other) { return other.place == place; }));
  c.world.put_object(o, p, slot);
  c.held.clear();
  c.rt.occasion_end(unary(c, "ObjectInHand", object));
  c.rt.occasion_begin(binary(c, "Loc", object, place));
  c.rt.occasion_begin(binary(c, "ObjectPlacedAt", object, place));
  c.rt.event(unary(c, "PutDown", object));
  c.rt.event(unary(c, "LocChange", object));
  log_object_pose(c, o);
  co_await step(c, "move-arm", 800);  // retract
  if (p.container) co_await step(c, "close-door", 1500);
  co_return task.done();
}

Plan achieve_in_hand(PlanContext& c, std::string object, std::vector<std::string> candidates) {
  const TermId in_hand = unary(c, "ObjectInHand", object);
  TaskScope task(c.rt, "achieve", achieve(c, in_hand));
  Outcome held = co_await check_holds(c, in_hand);
  if (held.result == yes(c)) co_return task.done();
  object_designator(c, object);
  const int n = static_cast<int>(candidates.size());
  const int attempts = std::max(4, 2 * n);
  int reposition = 0;
  Outcome out;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    out =
        co_await at_location_fetch(c, object, candidates[static_cast<std::size_t>(attempt % n)], reposition);
    if (out.ok) co_return task.done(c.rt.writer().designator_ref(c.designators[object]));
    if (out.failure_class == "ObjectNotFound") {
      // Believed at one place only: look again from another standing pose; otherwise try the next place.
      reposition = n == 1 ? reposition + 1 : 0;
    } else if (out.failure_class != "ManipulationFailed") {
      break;
    }
  }
  co_return task.propagate(out);
}

Plan achieve_placed(PlanContext& c, Placement placement) {
  const TermId placed = binary(c, "ObjectPlacedAt", placement.object, placement.place);
  TaskScope task(c.rt, "achieve", achieve(c, placed));
  Outcome held = co_await check_holds(c, placed);
  if (held.result == yes(c)) co_return task.done();
  Outcome out = co_await achieve_in_hand(c, placement.object, placement.candidates);
  if (!out.ok) co_return task.propagate(out);
  out = co_await achieve_robot_at(c, placement.place);
  if (!out.ok) co_return task.propagate(out);
  out = co_await put_down(c, placement.object, placement.place);
  if (!out.ok) co_return task.propagate(out);
  co_return task.done();
}

Plan top_level(PlanContext& c, std::string routine, std::vector<Placement> placements,
               bool bug_same_object_twice) {
  TaskScope task(c.rt, routine);
  for (Placement& placement : placements) {
    Outcome out = co_await achieve_placed(c, std::move(placement));
    if (!out.ok) co_return task.propagate(out);
  }
  if (bug_same_object_twice) {
    // "Put a cup on the counter": the plan describes a cup and takes the first object matching the
    // description — ignoring that it is the cup it just put on the table (the paper's unwanted behaviour).
    const log::DesignatorId a_cup =
        c.rt.designator_create(log::DesignatorType::kObject, {unary(c, "Type", "Cup")});
    const SimObject* cup = nullptr;
    for (const SimObject& o : c.world.objects()) {
      if (o.type == "Cup") {
        cup = &o;
        break;
      }
    }
    if (cup != nullptr) {
      c.rt.designator_resolve(a_cup, atom(c, cup->name));
      c.designators[cup->name] = a_cup;
      // Built step by step: GCC 12 rejects a braced aggregate with a string literal inside a coroutine.
      Placement again;
      again.object = cup->name;
      again.place = std::string("Counter");
      again.candidates.push_back(cup->place);
      Outcome out = co_await achieve_placed(c, std::move(again));
      if (!out.ok) co_return task.propagate(out);
    }
  }
  co_return task.done();
}

}  // namespace cramq::exec
