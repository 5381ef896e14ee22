#include "cramq/exec/world.h"

#include <gtest/gtest.h>

namespace cramq::exec {
namespace {

TEST(World, KitchenHasTheNamedPlaces) {
  World w = World::kitchen();
  for (const char* name : {"Table", "Counter", "Cupboard", "Fridge", "Sink", "Stove"}) {
    EXPECT_NE(w.find_place(name), nullptr) << name;
  }
  EXPECT_EQ(w.find_place("Garage"), nullptr);
  EXPECT_TRUE(w.find_place("Fridge")->container);
}

TEST(World, ObjectsAreVisibleFromTheirPlaceButNotFromAcrossTheKitchen) {
  World w = World::kitchen();
  SimObject cup;
  cup.name = "Cup1";
  w.objects().push_back(cup);
  w.put_object(w.objects().back(), *w.find_place("Counter"), 0);
  const SimObject& o = w.objects().back();
  EXPECT_TRUE(w.visible_from(o, w.find_place("Counter")->stand));
  EXPECT_TRUE(w.visible_from(o, w.stand_pose(*w.find_place("Counter"), 1)));
  EXPECT_FALSE(w.visible_from(o, w.find_place("Fridge")->stand));
  BasePose turned_away = w.find_place("Counter")->stand;
  turned_away.yaw += 3.14159;
  EXPECT_FALSE(w.visible_from(o, turned_away));
  w.objects().back().hidden = true;
  EXPECT_FALSE(w.visible_from(w.objects().back(), w.find_place("Counter")->stand));
}

TEST(World, MotionIsInterpolatedOverItsDuration) {
  World w = World::kitchen();
  BasePose to{{2.0, 0.0}, 0.0};
  w.start_motion(to, kNanosPerSecond, 4 * kNanosPerSecond);
  EXPECT_DOUBLE_EQ(w.robot_at(0).xy.x(), 0.0);
  EXPECT_DOUBLE_EQ(w.robot_at(3 * kNanosPerSecond).xy.x(), 1.0);
  EXPECT_DOUBLE_EQ(w.robot_at(9 * kNanosPerSecond).xy.x(), 2.0);
}

TEST(World, DrivingTakesRealisticTime) {
  // Half a metre per second and most of a radian per second, like a kitchen robot base.
  EXPECT_EQ(World::drive_time(1.0), 2 * kNanosPerSecond);
  EXPECT_GT(World::turn_time(3.14159), 3 * kNanosPerSecond);
  EXPECT_LT(World::turn_time(3.14159), 4 * kNanosPerSecond);
}

TEST(World, ChairIsOnlyInTheWayOfPathsNearIt) {
  World w = World::kitchen();
  EXPECT_TRUE(w.passes_chair({0.0, 1.3}, {2.0, 1.3}));
  EXPECT_FALSE(w.passes_chair({-1.7, 0.0}, {-1.3, 2.5}));
}

}  // namespace
}  // namespace cramq::exec
