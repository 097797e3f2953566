// Fish kinematics: joint positions by construction, point velocities against central differences of
// positions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kinematics.h"
#include "wall_clearance.h"

using namespace fishrl::fish;

TEST(FishKinematics, StraightFishSpansOneLength) {
  Geometry g;
  g.joint0_home = {1.5, 0};
  State q;
  EXPECT_NEAR(head_tip(g, q).x, 1.5 - 1.0 / 3, 1e-15);
  EXPECT_NEAR(joint1(g, q).x, 1.5 + 1.0 / 3, 1e-15);
  EXPECT_NEAR(tail_tip(g, q).x - head_tip(g, q).x, 1.0, 1e-15);
  q.y_links = 2;
  EXPECT_NEAR(joint0(g, q).y, 2.0 / 3, 1e-15);
}

TEST(FishKinematics, PointVelocitiesMatchFiniteDifferences) {
  Geometry g;
  g.joint0_home = {1.5, 0.1};
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    auto q_at = [&](double t) {
      State q;
      q.theta_rad = {0.3 * std::sin(2 * t + trial), -0.2 * std::cos(3 * t), 0.5 * std::sin(t + 0.4 * trial)};
      q.y_links = 0.7 * std::sin(1.5 * t);
      return q;
    };
    const double t = 0.37 * trial;
    Rates r;
    r.omega_rad = {0.6 * std::cos(2 * t + trial), 0.6 * std::sin(3 * t), 0.5 * std::cos(t + 0.4 * trial)};
    r.ydot_links = 1.05 * std::cos(1.5 * t);
    for (int link = 0; link < 3; ++link)
      for (double a : {0.0, 0.1, 1.0 / 3}) {
        const P2 p1 = point(g, q_at(t + h), link, a), p0 = point(g, q_at(t - h), link, a);
        const P2 v = point_velocity(g, q_at(t), r, link, a);
        // Central differences are O(h^2) ~ 1e-12; round-off of positions / 2h ~ 1e-10.
        EXPECT_NEAR(v.x, (p1.x - p0.x) / (2 * h), 1e-8) << "link " << link << " a " << a;
        EXPECT_NEAR(v.y, (p1.y - p0.y) / (2 * h), 1e-8) << "link " << link << " a " << a;
      }
  }
}

TEST(FishKinematics, LinksMeetAtTheJoints) {
  Geometry g;
  State q;
  q.theta_rad = {0.2, -0.4, 0.7};
  q.y_links = -1.2;
  const double L = g.link;
  EXPECT_NEAR(point(g, q, 0, L).x, joint0(g, q).x, 1e-15);
  EXPECT_NEAR(point(g, q, 0, L).y, joint0(g, q).y, 1e-15);
  EXPECT_NEAR(point(g, q, 1, L).x, joint1(g, q).x, 1e-15);
  EXPECT_NEAR(point(g, q, 2, L).y, tail_tip(g, q).y, 1e-15);
}

#include "fish_body.h"

// The body's surface velocity is the kinematics' point velocity, and a straight fish is one NACA0012 of
// length 1: half-thickness 0.06 at 30 % chord, closed at the tail.
TEST(FishBody, SurfaceMatchesTheProfileAndMovesWithTheLinks) {
  Geometry g;
  g.joint0_home = {1.5, 0};
  FishBody fish(g);
  const auto& body = *fish.body();
  ASSERT_EQ(body.num_parts(), 3);
  const double x_head = 1.5 - 1.0 / 3;
  // Upper surface at 30 % of the chord (inside the head link): y_t = 5 * 0.12 * poly(0.3) = 0.060025.
  const double s = 0.3;
  const double yt =
      5 * 0.12 *
      (0.2969 * std::sqrt(s) - 0.1260 * s - 0.3516 * s * s + 0.2843 * s * s * s - 0.1036 * s * s * s * s);
  auto d = body.sample({x_head + s, yt}, 0).d;
  EXPECT_NEAR(d, 0.0, 1e-4);
  EXPECT_LT(body.sample({x_head + 0.5, 0}, 0).d, 0);   // inside the trunk
  EXPECT_GT(body.sample({x_head + 1.05, 0}, 0).d, 0);  // beyond the tail tip
  // Moving links: the body velocity at a tail point equals the kinematic point velocity.
  State q;
  q.theta_rad = {0.1, -0.2, 0.4};
  q.y_links = 0.3;
  Rates r;
  r.omega_rad = {0.5, -1.0, 2.0};
  r.ydot_links = 0.7;
  fish.set(0, q, r);
  const P2 p = point(g, q, 2, 0.2), v = point_velocity(g, q, r, 2, 0.2);
  const auto smp = body.sample_part(2, {p.x, p.y}, 0);
  EXPECT_NEAR(smp.V.x, v.x, 1e-12);
  EXPECT_NEAR(smp.V.y, v.y, 1e-12);
  EXPECT_LT(smp.d, 0);  // a midline point is inside its link
}

// The gap to the nearest boundary from the link end points and the half thickness, against hand values.
TEST(WallClearance, NearestBoundaryFromTheLinkEnds) {
  Geometry g;
  g.joint0_home = {3, 1.5};  // mid-domain in the default 6 x 3 L*: the walls are nearest
  const Domain d{6, 3};
  State q;
  EXPECT_NEAR(wall_clearance(g, q, 0.12, d), 1.5 - 0.06, 1e-12);
  q.y_links = -4;  // joint 0 at 1.5 - 4/3 L* from the bottom wall
  EXPECT_NEAR(wall_clearance(g, q, 0.12, d), 1.5 - 4.0 / 3 - 0.06, 1e-12);
  q = State{};
  q.theta_rad = {0, 0, -std::asin(0.9)};  // tail pointing down: its tip 0.3 L* lower
  EXPECT_NEAR(wall_clearance(g, q, 0.12, d), 1.5 - 0.3 - 0.06, 1e-12);
  q.theta_rad = {std::numbers::pi / 2, 0, 0};  // head turned 90 degrees: its tip L = 1/3 L* below joint 0
  EXPECT_NEAR(wall_clearance(g, q, 0, d), 1.5 - 1.0 / 3, 1e-12);
  g.joint0_home = {0.4, 1.5};  // head tip 0.0667 L* from the inlet
  EXPECT_NEAR(wall_clearance(g, State{}, 0, d), 0.4 - 1.0 / 3, 1e-12);
}
