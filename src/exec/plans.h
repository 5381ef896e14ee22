// The plan library of the simulated robot: goals (achieve, perceive, at-location), routines (navigate,
// grasp, put-down, ...) and the scenarios' top-level plans, written against Runtime and World.
// Internal to cramq_exec; the shape of the task tree they produce is documented in docs/executor.md.
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "cramq/exec/plan.h"
#include "cramq/exec/runtime.h"
#include "cramq/exec/scenario.h"
#include "cramq/exec/world.h"
#include "random.h"

namespace cramq::exec {

// Everything a plan may touch; outlives every plan of the episode.
struct PlanContext {
  Runtime& rt;
  World& world;
  Random& rng;
  const ScenarioOptions& options;
  // The newest designator describing each object (perception replaces it by a refined one).
  std::unordered_map<std::string, log::DesignatorId> designators;
  std::string robot_place;  // where the robot stands (symbolically); empty between places
  std::string held;         // the object in the gripper; empty when none
};

// One placement goal of a top-level plan: bring `object` to `place`; the plan believes the object is at
// one of `candidates` (tried in order).
struct Placement {
  std::string object;
  std::string place;
  std::vector<std::string> candidates;
};

Plan achieve_placed(PlanContext& c, Placement placement);
Plan achieve_in_hand(PlanContext& c, std::string object, std::vector<std::string> candidates);
Plan achieve_robot_at(PlanContext& c, std::string place);
Plan navigate(PlanContext& c, std::string place, int variant);
Plan perceive(PlanContext& c, std::string object);
Plan grasp(PlanContext& c, std::string object);
Plan put_down(PlanContext& c, std::string object, std::string place);

// A top-level plan named `routine` achieving the placements in order; stops at the first that fails.
// With `bug_same_object_twice`, then puts "a cup" on the Counter, resolving "a cup" wrongly.
Plan top_level(PlanContext& c, std::string routine, std::vector<Placement> placements,
               bool bug_same_object_twice);

}  // namespace cramq::exec
