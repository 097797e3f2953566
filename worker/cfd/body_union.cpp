// Union semantics of bodies and rigid parts: d = min over parts, n and V of the nearest part.
#include <algorithm>
#include <cmath>

#include "cfd/body.h"

namespace fishrl::cfd {

BodySample Body::sample(Vec2 x, double t) const {
  BodySample best;
  for (int k = 0; k < num_parts(); ++k) {
    const BodySample s = sample_part(k, x, t);
    if (s.d < best.d) best = s;
  }
  return best;
}

int RigidBody::add(std::shared_ptr<const Shape> shape, std::shared_ptr<const Motion> motion) {
  parts_.push_back({std::move(shape), std::move(motion)});
  cache_.resize(parts_.size());
  return int(parts_.size()) - 1;
}

const RigidBody::PoseCache& RigidBody::pose_of(int k, double t) const {
  PoseCache& pc = cache_[k];
  const long rev = parts_[k].motion->revision();
  if (pc.rev != rev || pc.t != t) {
    pc.pose = parts_[k].motion->pose(t);
    pc.c = std::cos(pc.pose.angle), pc.s = std::sin(pc.pose.angle);
    pc.t = t, pc.rev = rev;
  }
  return pc;
}

void RigidBody::prepare(double t) const {
  for (int k = 0; k < num_parts(); ++k) pose_of(k, t);
}

BodySample RigidBody::sample_part(int k, Vec2 x, double t) const {
  const RigidPart& part = parts_[k];
  const PoseCache& pc = pose_of(k, t);
  const Pose& p = pc.pose;
  const double c = pc.c, s = pc.s;
  const Vec2 r = x - p.origin;
  const Vec2 xi = rotate(r, c, -s);  // R(−θ) r
  Vec2 n_xi;
  BodySample out;
  out.d = part.shape->distance(xi, n_xi);
  out.n = rotate(n_xi, c, s);
  out.V = p.velocity + p.omega * perp(r);
  return out;
}

bool RigidBody::farther_than(int k, Vec2 x, double t, double r) const {
  const PoseCache& pc = pose_of(k, t);
  const Vec2 xi = rotate(x - pc.pose.origin, pc.c, -pc.s);
  const Box fb = parts_[k].shape->frame_box();
  const double dx = std::max({fb.lo.x - xi.x, 0.0, xi.x - fb.hi.x});
  const double dy = std::max({fb.lo.y - xi.y, 0.0, xi.y - fb.hi.y});
  return dx * dx + dy * dy >= r * r;
}

Box RigidBody::bounds_part(int k, double t) const {
  const RigidPart& part = parts_[k];
  const Pose p = part.motion->pose(t);
  const Box fb = part.shape->frame_box();
  const double c = std::cos(p.angle), s = std::sin(p.angle);
  Box b{{1e300, 1e300}, {-1e300, -1e300}};
  for (int corner = 0; corner < 4; ++corner) {
    const Vec2 xi{corner & 1 ? fb.hi.x : fb.lo.x, corner & 2 ? fb.hi.y : fb.lo.y};
    const Vec2 x = p.origin + rotate(xi, c, s);
    b.lo = {std::min(b.lo.x, x.x), std::min(b.lo.y, x.y)};
    b.hi = {std::max(b.hi.x, x.x), std::max(b.hi.y, x.y)};
  }
  return b;
}

Vec2 RigidBody::velocity_part(int k, Vec2 x, double t) const {
  const Pose& p = pose_of(k, t).pose;
  return p.velocity + p.omega * perp(x - p.origin);
}

int BodyUnion::add(std::shared_ptr<const Body> body) {
  const int first = int(part_of_.size());
  for (int k = 0; k < body->num_parts(); ++k) part_of_.push_back({int(members_.size()), k});
  members_.push_back(std::move(body));
  return first;
}

bool BodyUnion::farther_than(int k, Vec2 x, double t, double r) const {
  const auto [m, j] = part_of_[k];
  return members_[m]->farther_than(j, x, t, r);
}

BodySample BodyUnion::sample_part(int k, Vec2 x, double t) const {
  const auto [m, j] = part_of_[k];
  return members_[m]->sample_part(j, x, t);
}

void BodyUnion::prepare(double t) const {
  for (const auto& m : members_) m->prepare(t);
}

Box BodyUnion::bounds_part(int k, double t) const {
  const auto [m, j] = part_of_[k];
  return members_[m]->bounds_part(j, t);
}

Vec2 BodyUnion::velocity_part(int k, Vec2 x, double t) const {
  const auto [m, j] = part_of_[k];
  return members_[m]->velocity_part(j, x, t);
}

std::shared_ptr<RigidBody> make_fixed_circle(Vec2 centre, double diameter) {
  auto body = std::make_shared<RigidBody>();
  auto motion = std::make_shared<HarmonicMotion>();
  motion->pivot0 = centre;
  body->add(std::make_shared<Circle>(0.5 * diameter), motion);
  return body;
}

}  // namespace fishrl::cfd
