// Bodies immersed in the flow: signed distance, outward normal and body velocity at (x, t).
//
// Units: positions in units of the reference length (the same as Flow coordinates), time in
// reference-length / U, velocities in U. The signed distance d is positive in the fluid, negative
// inside the body; n is the outward unit normal (∇d; on a medial axis, where two sides of a shape are
// equally near and ∇d jumps, the mean of their normals, shorter than 1, so mirror points of a symmetric
// shape get mirror normals); V is the velocity of the body material at x,
// taken from the motion itself (analytic), never from differencing positions.
//
// A Body may have several parts (e.g. the links of a fish). Every part keeps its identity:
// sample_part(k, x, t) is that part alone; sample(x, t) is the union (the nearest part wins).
#pragma once
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "cfd/vec2.h"

namespace fishrl::cfd {

/// What a body answers at a point: signed distance d, outward normal n, body velocity V.
struct BodySample {
  double d = std::numeric_limits<double>::infinity();
  Vec2 n{0, 0};
  Vec2 V{0, 0};
};

/// Axis-aligned box [lo, hi] that contains a part at time t (used to skip far cells).
struct Box {
  Vec2 lo{0, 0}, hi{0, 0};
};

/// Abstract body: anything that answers sample(x, t). Implementations must not allocate in
/// sample/sample_part/bounds (they are called inside the time step). A flow with several threads calls
/// prepare(t) once, then sample_part(k, x, t) and bounds_part(k, t) from all its threads at once.
class Body {
 public:
  virtual ~Body() = default;
  /// prepare(t): make sample_part(k, x, t) and bounds_part(k, t) safe to call from several threads at once
  /// for this t (until the next prepare, or until a part's motion changes); a body without caches has
  /// nothing to do.
  virtual void prepare(double t) const {}
  /// num_parts() = number of parts whose loads are reported separately (≥ 1).
  virtual int num_parts() const { return 1; }
  /// sample_part(k, x, t) = (d, n, V) of part k alone.
  virtual BodySample sample_part(int k, Vec2 x, double t) const = 0;
  /// bounds_part(k, t) = a box containing part k at time t.
  virtual Box bounds_part(int k, double t) const = 0;
  /// farther_than(k, x, t, r) = true only if x is certainly at least r from part k's surface, outside it (a
  /// cheap bound that lets the measurement skip faces beyond the kernel; false when unsure).
  virtual bool farther_than(int k, Vec2 x, double t, double r) const { return false; }
  /// sample(x, t) = the part with the smallest d (union: d = min_k d_k, n and V of that part).
  virtual BodySample sample(Vec2 x, double t) const;
  /// velocity_part(k, x, t) = sample_part(k, x, t).V, the velocity of part k's material (continued
  /// outside the part by its rigid motion), without the distance; the loads sample it near the surface.
  virtual Vec2 velocity_part(int k, Vec2 x, double t) const { return sample_part(k, x, t).V; }
};

/// Pose of a rigid part at time t: body-frame point ξ maps to x = origin + R(angle) ξ; the body
/// moves with linear velocity `velocity` (of the origin) and angular velocity `omega` (rad per
/// time unit, counter-clockwise positive), so V(x) = velocity + omega ẑ × (x − origin).
struct Pose {
  Vec2 origin{0, 0};
  double angle = 0;
  Vec2 velocity{0, 0};
  double omega = 0;
};

/// A rigid motion: the pose as an analytic function of time.
class Motion {
 public:
  virtual ~Motion() = default;
  /// pose(t) = position, angle and their time derivatives at time t.
  virtual Pose pose(double t) const = 0;
  /// revision() changes whenever pose(t) may have changed for a given t (user-set motions).
  virtual long revision() const { return 0; }
};

/// Harmonic heave and pitch about a pivot, plus uniform translation and acceleration:
///   pivot(t) = pivot0 + velocity t + ½ acceleration t² + (0, heave_amp sin(2π f t + heave_phase))
///   angle(t) = angle0 + pitch_amp sin(2π f t + pitch_phase)
/// The body-frame origin is the pivot (put the shape's pivot at ξ = 0 with Shape offsets).
struct HarmonicMotion : Motion {
  Vec2 pivot0{0, 0};
  Vec2 velocity{0, 0};
  Vec2 acceleration{0, 0};
  double angle0 = 0;
  double frequency = 0;  ///< f, cycles per time unit
  double heave_amp = 0, heave_phase = 0;
  double pitch_amp = 0, pitch_phase = 0;
  /// pose(t): the formulas above, derivatives analytic.
  Pose pose(double t) const override;
};

/// A pose set by user code, typically once per control step: the pose at time t0 and constant
/// rates over the step, pose(t) = (origin0 + velocity (t − t0), angle0 + omega (t − t0)).
struct ProgrammedMotion : Motion {
  Pose at_t0;
  double t0 = 0;
  /// set(t0, pose) = the part is at `pose` at time t0 and moves at pose.velocity, pose.omega.
  void set(double t0_, const Pose& p) {
    t0 = t0_;
    at_t0 = p;
    ++rev_;
  }
  /// pose(t) = linear extrapolation from t0; revision() counts set() calls.
  Pose pose(double t) const override;
  long revision() const override { return rev_; }

 private:
  long rev_ = 0;
};

/// A shape in its own (body) frame: signed distance and outward normal at body-frame point ξ.
class Shape {
 public:
  virtual ~Shape() = default;
  /// distance(ξ, n) = signed distance of ξ, writes the outward unit normal to n (the mean of both sides'
  /// normals on a medial axis, see the file comment).
  virtual double distance(Vec2 xi, Vec2& n) const = 0;
  /// radius() = max |ξ| over the shape (a bound used for boxes).
  virtual double radius() const = 0;
  /// frame_box() = the shape's bounding box in its own frame.
  virtual Box frame_box() const = 0;
};

/// Circle of radius r centred at body-frame point `centre`: d = |ξ − c| − r.
class Circle : public Shape {
 public:
  explicit Circle(double r, Vec2 centre = {0, 0}) : r_(r), c_(centre) {}
  /// distance, radius, frame_box: see Shape (exact for a circle).
  double distance(Vec2 xi, Vec2& n) const override;
  double radius() const override { return norm(c_) + r_; }
  Box frame_box() const override { return {{c_.x - r_, c_.y - r_}, {c_.x + r_, c_.y + r_}}; }

 private:
  double r_;
  Vec2 c_;
};

/// NACA 4-digit foil (camber m, its position p, thickness t as fractions of the chord, e.g.
/// NACA0016: m = 0, p = 0, t = 0.16), closed trailing edge (the −0.1036 x⁴ coefficient):
///   y_t(s) = 5 t c (0.2969√s − 0.1260 s − 0.3516 s² + 0.2843 s³ − 0.1036 s⁴),  s = x/c ∈ [0, 1]
/// (naca_half_thickness, cfd/naca.h).
/// Body frame: leading edge at ξ = (−pivot·c, 0), chord along +ξ_x, so the pivot (a fraction of
/// the chord from the leading edge) is the origin. A section [s0, s1] ⊂ [0, 1] keeps only that
/// part of the chord; cut ends get a circular cap of the local half-thickness (so bent links of a
/// fish stay closed at the joints). Distance: exact to a fine polyline (512 segments with s = u²
/// spacing if the section holds the leading edge, else uniform, ~256 per chord). Where the upper and
/// lower sides are equally near (within 1e-9 chord: the chord line of a symmetric foil, where a grid
/// centred on it has v-faces), n is the mean of the two sides' normals.
class NacaFoil : public Shape {
 public:
  NacaFoil(double chord, double thickness, double pivot = 0.0, double camber = 0.0, double camber_pos = 0.4,
           double s0 = 0.0, double s1 = 1.0);
  /// distance, radius, frame_box: see Shape.
  double distance(Vec2 xi, Vec2& n) const override;
  double radius() const override { return radius_; }
  Box frame_box() const override { return box_; }
  /// half_thickness(s) = y_t at chord fraction s (times the chord), for s in [0, 1].
  double half_thickness(double s) const;

 private:
  double chord_, t_, pivot_, m_, p_, s0_, s1_;
  int nseg_ = 0;
  std::vector<Vec2> upper_, lower_;      // body-frame polylines (leading edge to trailing edge)
  std::vector<double> inv_up_, inv_lo_;  // 1/|segment|²
  // The lowest vertex of the upper polyline and the highest of the lower one: bounds on each side's distance.
  double upper_ymin_ = 0, lower_ymax_ = 0;
  Vec2 cap0_{}, cap1_{};
  double cap_r0_ = 0, cap_r1_ = 0;
  double radius_ = 0;
  Box box_{};
};

/// One rigid part: a Shape moved by a Motion.
struct RigidPart {
  std::shared_ptr<const Shape> shape;
  std::shared_ptr<const Motion> motion;
};

/// A body of rigid parts, each with its own shape and motion (circle, foil, fish links, ...).
/// sample_part(k) maps x to the part's frame, ξ = R(−angle)(x − origin), and returns
/// d = shape.distance(ξ), n = R(angle) n_ξ, V = velocity + omega ẑ × (x − origin).
/// The pose of each part is cached per (t, motion revision): prepare(t) fills the caches, after which
/// sampling at t only reads them and may run on several threads; without it, one RigidBody must not be
/// sampled from two threads at once.
class RigidBody : public Body {
 public:
  RigidBody() = default;
  explicit RigidBody(std::vector<RigidPart> parts) : parts_(std::move(parts)), cache_(parts_.size()) {}
  /// add(shape, motion) appends a part and returns its index.
  int add(std::shared_ptr<const Shape> shape, std::shared_ptr<const Motion> motion);
  /// num_parts(), sample_part(k, x, t), bounds_part(k, t): see Body.
  int num_parts() const override { return int(parts_.size()); }
  BodySample sample_part(int k, Vec2 x, double t) const override;
  Box bounds_part(int k, double t) const override;
  /// farther_than(k, x, t, r): the distance of ξ to the shape's frame box is at least r.
  bool farther_than(int k, Vec2 x, double t, double r) const override;
  /// prepare(t): every part's pose at t into its cache.
  void prepare(double t) const override;
  /// part(k) = shape and motion of part k.
  const RigidPart& part(int k) const { return parts_[k]; }
  /// velocity_part(k, x, t) = velocity + omega ẑ × (x − origin) of part k's pose (no distance).
  Vec2 velocity_part(int k, Vec2 x, double t) const override;

 private:
  std::vector<RigidPart> parts_;
  struct PoseCache {
    double t = 0;
    long rev = -1;
    Pose pose;
    double c = 1, s = 0;
  };
  mutable std::vector<PoseCache> cache_;
  const PoseCache& pose_of(int k, double t) const;
};

/// Union of bodies: the parts of every member, numbered in the order added (member 0's parts
/// first). Lets a fish and, say, a cylinder share one flow while loads stay per part.
class BodyUnion : public Body {
 public:
  /// add(body) appends a member and returns the index of its first part in the union.
  int add(std::shared_ptr<const Body> body);
  /// num_parts(), sample_part(k, x, t), bounds_part(k, t): part k of the union, see Body.
  int num_parts() const override { return int(part_of_.size()); }
  BodySample sample_part(int k, Vec2 x, double t) const override;
  Box bounds_part(int k, double t) const override;
  bool farther_than(int k, Vec2 x, double t, double r) const override;
  /// prepare(t): every member's.
  void prepare(double t) const override;
  /// velocity_part(k, x, t): part k of the union, see Body.
  Vec2 velocity_part(int k, Vec2 x, double t) const override;

 private:
  std::vector<std::shared_ptr<const Body>> members_;
  std::vector<std::pair<int, int>> part_of_;  // union part -> (member, member's part)
};

/// Convenience: a circle of diameter D centred at `centre`, fixed.
std::shared_ptr<RigidBody> make_fixed_circle(Vec2 centre, double diameter);
/// Convenience: a unit-chord NACA0012 cut into three sections (a fish-like moving body), section i pivoting
/// about its leading edge at first_pivot + (i/3, 0), heaving 0.02 (i + 1) and pitching 0.1 (i + 1) rad at
/// `frequency`, with phases 0.6 i and 0.6 i + 0.5: the solver benchmark's and the thread tests' moving body.
std::shared_ptr<RigidBody> make_three_section_foil(Vec2 first_pivot, double frequency);

}  // namespace fishrl::cfd
