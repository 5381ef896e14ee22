#include "cramq/core/term.h"

#include <gtest/gtest.h>

namespace cramq {
namespace {

TEST(Term, RendersNestedCompoundInPaperNotation) {
  Term goal = Term::compound("Achieve", {Term::compound("ObjectInHand", {Term::atom("Cup1")})});
  EXPECT_EQ(goal.to_string(), "Achieve(ObjectInHand(Cup1))");
}

TEST(Term, RendersEveryKind) {
  EXPECT_EQ(Term::integer(-3).to_string(), "-3");
  EXPECT_EQ(Term::real(2.5).to_string(), "2.5");
  EXPECT_EQ(Term::real(2.0).to_string(), "2.0");
  EXPECT_EQ(Term::string("a \"b\"").to_string(), "\"a \\\"b\\\"\"");
  EXPECT_EQ(Term::designator(12).to_string(), "Desig#12");
  Pose p;
  p.position = {1.5, 0.5, 0.0};
  EXPECT_EQ(Term::pose(p).to_string(), "Pose(1.5, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0)");
}

TEST(Term, EqualityIsStructural) {
  Term a = Term::compound("Loc", {Term::atom("Cup1"), Term::atom("Table")});
  Term b = Term::compound("Loc", {Term::atom("Cup1"), Term::atom("Table")});
  Term c = Term::compound("Loc", {Term::atom("Cup1"), Term::atom("Counter")});
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(Term::atom("1"), Term::integer(1));
}

TEST(Pose, RoundTripsThroughIsometry) {
  Pose p;
  p.position = {1, 2, 3};
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  Pose q = Pose::from_isometry(p.to_isometry());
  EXPECT_TRUE(p.position.isApprox(q.position));
  EXPECT_TRUE(p.orientation.isApprox(q.orientation));
}

}  // namespace
}  // namespace cramq
