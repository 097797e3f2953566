// Bodies: signed distances, normals and analytic velocities against independent computations.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "cfd/body.h"

using namespace fishrl::cfd;

TEST(Circle, DistanceNormalAndRigidVelocity) {
  auto body = std::make_shared<RigidBody>();
  auto m = std::make_shared<HarmonicMotion>();
  m->pivot0 = {1, 2};
  m->velocity = {0.5, -0.25};
  m->angle0 = 0.3;
  body->add(std::make_shared<Circle>(0.5, Vec2{0.2, 0}), m);  // off-pivot centre
  const double t = 0.0;
  const Vec2 c = Vec2{1, 2} + rotate(Vec2{0.2, 0}, 0.3);
  const Vec2 x = c + Vec2{0.6, 0.8};  // |x − c| = 1
  const BodySample s = body->sample(x, t);
  EXPECT_NEAR(s.d, 0.5, 1e-12);
  EXPECT_NEAR(s.n.x, 0.6, 1e-12);
  EXPECT_NEAR(s.n.y, 0.8, 1e-12);
  EXPECT_NEAR(s.V.x, 0.5, 1e-12);
  EXPECT_NEAR(s.V.y, -0.25, 1e-12);
}

TEST(Motion, VelocityIsTheTimeDerivativeOfThePose) {
  // The body velocity comes from the motion analytically; compare with a central difference of
  // the material point's position x(t) = origin(t) + R(θ(t)) ξ.
  HarmonicMotion m;
  m.pivot0 = {0.3, 0.1};
  m.velocity = {0.2, 0};
  m.acceleration = {0.5, 0.1};
  m.frequency = 1.3;
  m.heave_amp = 0.2, m.heave_phase = 0.4;
  m.pitch_amp = 0.35, m.pitch_phase = 1.1;
  auto body = std::make_shared<RigidBody>();
  body->add(std::make_shared<Circle>(0.1), std::make_shared<HarmonicMotion>(m));
  const Vec2 xi{0.7, -0.2};
  for (double t : {0.0, 0.37, 1.9}) {
    auto pos = [&](double tt) {
      const Pose p = m.pose(tt);
      return p.origin + rotate(xi, p.angle);
    };
    const double e = 1e-6;
    const Vec2 fd = (1 / (2 * e)) * (pos(t + e) - pos(t - e));
    const BodySample s = body->sample_part(0, pos(t), t);
    EXPECT_NEAR(s.V.x, fd.x, 1e-7);
    EXPECT_NEAR(s.V.y, fd.y, 1e-7);
  }
}

TEST(Motion, ProgrammedPoseMovesAtTheGivenRates) {
  ProgrammedMotion m;
  Pose p;
  p.origin = {1, 1};
  p.angle = 0.1;
  p.velocity = {0, 2};
  p.omega = -1;
  m.set(5.0, p);
  const Pose q = m.pose(5.01);
  EXPECT_NEAR(q.origin.y, 1.02, 1e-12);
  EXPECT_NEAR(q.angle, 0.09, 1e-12);
  EXPECT_NEAR(q.velocity.y, 2, 1e-12);
}

namespace {
// Brute-force distance to the analytic NACA00xx outline (closed TE), n samples clustered at the leading edge
// (s = u²), where the outline curves most.
double brute_naca(double t, Vec2 x, int n = 200000) {
  double best = 1e300;
  for (int i = 0; i <= n; ++i) {
    const double u = double(i) / n, s = u * u;
    const double yt =
        5 * t *
        (0.2969 * std::sqrt(s) - 0.1260 * s - 0.3516 * s * s + 0.2843 * s * s * s - 0.1036 * s * s * s * s);
    best = std::min(best, std::min(std::hypot(x.x - s, x.y - yt), std::hypot(x.x - s, x.y + yt)));
  }
  return best;
}
}  // namespace

TEST(Naca, DistanceMatchesTheAnalyticOutline) {
  NacaFoil foil(1.0, 0.12, 0.0);
  EXPECT_NEAR(foil.half_thickness(0.3), 0.06, 0.0005);  // max thickness 12 % near 30 % chord
  const Vec2 pts[] = {{-0.05, 0.0}, {0.01, 0.03}, {0.3, 0.1}, {0.3, 0.03},
                      {0.7, -0.05}, {1.02, 0.01}, {0.5, 0.0}, {0.95, 0.002}};
  for (Vec2 p : pts) {
    Vec2 n;
    const double d = foil.distance(p, n);
    const double ref = brute_naca(0.12, p);
    const bool inside = p.x > 0 && p.x < 1 && std::abs(p.y) < foil.half_thickness(p.x);
    EXPECT_NEAR(std::abs(d), ref, 2e-5) << p.x << "," << p.y;
    EXPECT_EQ(d < 0, inside) << p.x << "," << p.y;
    if (p.y != 0 || !inside) {
      EXPECT_NEAR(norm(n), 1.0, 1e-9);
    }
  }
  Vec2 n_axis;
  foil.distance({0.5, 0.0}, n_axis);  // on the chord line, inside: the mean of the two sides' normals
  EXPECT_EQ(n_axis.y, 0.0);
  EXPECT_GT(n_axis.x, 0.0);  // the foil thins downstream of 30 % chord: d grows along +x
  EXPECT_LT(n_axis.x, 0.2);
  Vec2 n;
  foil.distance({0.3, 0.2}, n);  // straight above the thickest point: normal ≈ +y
  EXPECT_NEAR(n.y, 1.0, 1e-3);
  foil.distance({-0.2, 0.0}, n);  // ahead of the leading edge: normal −x
  EXPECT_NEAR(n.x, -1.0, 1e-6);
}

// Over the band around the whole outline, inside and out, on both sides: the distance is the nearer side's.
// (The walk skips the far side where a bound says it cannot win; a wrong skip would be off by the thickness.)
TEST(Naca, DistanceInTheBandIsTheNearerSidesEverywhere) {
  NacaFoil foil(1.0, 0.12, 0.0);
  int checked = 0;
  for (double x = -0.05; x < 1.05; x += 0.0113)
    for (double y : {-0.08, -0.05, -0.03, -0.01, -0.001, 0.001, 0.01, 0.03, 0.05, 0.08}) {
      Vec2 n;
      const double d = foil.distance({x, y}, n), ref = brute_naca(0.12, {x, y}, 20000);
      if (ref > 0.08) continue;
      EXPECT_NEAR(std::abs(d), ref, 3e-5) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, 500);
}

// A symmetric foil's distance and normal are mirror-symmetric, ξ_y → −ξ_y, to the last bit, also on the
// chord line, where both sides are equally near and the normal is their mean (n_y = 0): were it either
// side's, the BDIM first moment μ1 n·∇f would push the flow across a thin foil one way (the straight fish
// then had C_L = 0.035 at 16 cells per length).
TEST(Naca, MirrorPointsGetMirrorDistancesAndNormals) {
  NacaFoil whole(1.0, 0.12, 0.0), trunk(1.0, 0.12, 1.0 / 3, 0, 0.4, 1.0 / 3, 2.0 / 3);
  for (const NacaFoil* foil : {&whole, &trunk})
    for (double x = -0.4; x < 1.1; x += 0.0137)
      for (double y : {0.0, 0.004, 0.021, 0.05, 0.09}) {
        Vec2 n_up, n_lo;
        const double d_up = foil->distance({x, y}, n_up), d_lo = foil->distance({x, -y}, n_lo);
        EXPECT_EQ(d_up, d_lo) << x << "," << y;
        EXPECT_EQ(n_up.x, n_lo.x) << x << "," << y;
        EXPECT_EQ(n_up.y, -n_lo.y) << x << "," << y;
        if (y == 0) {
          EXPECT_EQ(n_up.y, 0.0) << x;
        }
      }
}

TEST(Naca, PivotShiftsTheBodyFrame) {
  NacaFoil lead(1.0, 0.16, 0.0), quarter(1.0, 0.16, 0.25);
  Vec2 n1, n2;
  EXPECT_NEAR(lead.distance({0.5, 0.1}, n1), quarter.distance({0.25, 0.1}, n2), 1e-12);
}

TEST(Naca, SectionsOfAStraightFishReproduceTheWholeFoil) {
  // Three links, each a third of a NACA0012 with capped cut ends: outside the body the union's
  // distance equals the whole foil's (caps only bulge by ≲ 1e-3 of the chord near the joints).
  NacaFoil whole(1.0, 0.12, 0.0);
  NacaFoil a(1.0, 0.12, 0.0, 0, 0.4, 0.0, 1.0 / 3), b(1.0, 0.12, 0.0, 0, 0.4, 1.0 / 3, 2.0 / 3),
      c(1.0, 0.12, 0.0, 0, 0.4, 2.0 / 3, 1.0);
  for (double x = -0.05; x < 1.05; x += 0.0173)
    for (double y : {-0.08, -0.05, 0.04, 0.07, 0.1}) {
      Vec2 n;
      const double dw = whole.distance({x, y}, n);
      if (dw < 0.003) continue;
      const double du = std::min({a.distance({x, y}, n), b.distance({x, y}, n), c.distance({x, y}, n)});
      EXPECT_NEAR(du, dw, 1e-3) << x << "," << y;
    }
}

TEST(BodyUnion, KeepsPartIdentityAndTakesTheNearest) {
  auto m1 = std::make_shared<HarmonicMotion>();
  m1->pivot0 = {0, 0};
  auto m2 = std::make_shared<HarmonicMotion>();
  m2->pivot0 = {3, 0};
  m2->velocity = {1, 0};
  auto rb = std::make_shared<RigidBody>();
  rb->add(std::make_shared<Circle>(1.0), m1);
  auto other = std::make_shared<RigidBody>();
  other->add(std::make_shared<Circle>(0.5), m2);
  BodyUnion u;
  EXPECT_EQ(u.add(rb), 0);
  EXPECT_EQ(u.add(other), 1);
  EXPECT_EQ(u.num_parts(), 2);
  const BodySample near2 = u.sample({2.0, 0}, 0);  // 1.0 from part 0's surface, 0.5 from part 1's
  EXPECT_NEAR(near2.d, 0.5, 1e-12);
  EXPECT_NEAR(near2.V.x, 1.0, 1e-12);
  EXPECT_NEAR(u.sample_part(0, {2.0, 0}, 0).d, 1.0, 1e-12);
}

// farther_than is the measurement's licence to skip a face: it may say "unsure" (false) anywhere, but
// "farther" only where the true distance is at least r (and the point outside). A pitched, heaving foil
// section on a union, sampled over a grid around it, with r from a tenth of a cell to several cells.
TEST(BodyUnion, FartherThanNeverSkipsAPointWithinTheRadius) {
  auto m = std::make_shared<HarmonicMotion>();
  m->pivot0 = {1.0, 0.5};
  m->frequency = 1.0;
  m->heave_amp = 0.05;
  m->pitch_amp = 0.4;
  m->pitch_phase = 0.3;
  auto rb = std::make_shared<RigidBody>();
  rb->add(std::make_shared<NacaFoil>(1.0, 0.12, 0.25, 0.0, 0.4, 0.3, 0.7), m);
  BodyUnion u;
  u.add(rb);
  int skipped = 0, points = 0;
  for (double t : {0.0, 0.17, 0.6}) {
    u.prepare(t);
    for (double r : {0.001, 0.01, 0.05})
      for (double x = 0.3; x <= 1.7; x += 0.0125)
        for (double y = 0.0; y <= 1.0; y += 0.0125) {
          ++points;
          if (!u.farther_than(0, {x, y}, t, r)) continue;
          ++skipped;
          EXPECT_GE(u.sample_part(0, {x, y}, t).d, r) << x << "," << y << " t " << t << " r " << r;
        }
  }
  // The bound must also be useful: most of this box is far from a 0.4-chord section.
  EXPECT_GT(skipped, points / 2);
}
