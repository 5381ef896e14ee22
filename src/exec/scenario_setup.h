// The initial state and top-level goals of a scenario (internal to cramq_exec).
#pragma once

#include <string>
#include <vector>

#include "cramq/exec/scenario.h"
#include "cramq/exec/world.h"
#include "plans.h"
#include "random.h"

namespace cramq::exec {

struct Setup {
  World world;
  std::string routine;  // name of the top-level task
  std::vector<Placement> placements;
  bool bug_same_object_twice = false;
};

// Draws the initial world from `rng`. `options` must be valid.
Setup make_setup(const ScenarioOptions& options, Random& rng);

}  // namespace cramq::exec
