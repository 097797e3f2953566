// NACA 4-digit foil (or a chord-wise section of one) as an exact distance to a fine polyline.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "cfd/body.h"
#include "cfd/naca.h"

namespace fishrl::cfd {
namespace {

double camber_line(double s, double m, double p) {
  if (m == 0 || p <= 0 || p >= 1) return 0;
  return s < p ? m / (p * p) * (2 * p * s - s * s)
               : m / ((1 - p) * (1 - p)) * ((1 - 2 * p) + 2 * p * s - s * s);
}
}  // namespace

double NacaFoil::half_thickness(double s) const { return naca_half_thickness(s, t_, chord_); }

NacaFoil::NacaFoil(double chord, double thickness, double pivot, double camber, double camber_pos, double s0,
                   double s1)
    : chord_(chord),
      t_(thickness),
      pivot_(pivot),
      m_(camber),
      p_(camber_pos),
      s0_(std::clamp(s0, 0.0, 1.0)),
      s1_(std::clamp(s1, 0.0, 1.0)) {
  if (s1_ <= s0_) s1_ = std::min(1.0, s0_ + 1e-6);
  // Nodes: quadratic clustering s = s1 (k/M)² with M = 512 when the section contains the leading
  // edge, else uniform with ~256 segments per chord (segments ≪ a cell at any practical grid).
  nseg_ = s0_ == 0 ? 512 : std::max(64, int(std::lround(256 * (s1_ - s0_))));
  const int kSegments = nseg_;
  upper_.resize(kSegments + 1);
  lower_.resize(kSegments + 1);
  for (int k = 0; k <= kSegments; ++k) {
    const double u = double(k) / kSegments;
    const double s = s0_ == 0 ? s1_ * u * u : s0_ + (s1_ - s0_) * u;
    const double x = (s - pivot_) * chord_;
    const double yc = camber_line(s, m_, p_) * chord_, yt = half_thickness(s);
    upper_[k] = {x, yc + yt};
    lower_[k] = {x, yc - yt};
  }
  // Circular caps of the local half-thickness where the chord is cut (not at the LE or a closed TE).
  if (s0_ > 0) {
    cap_r0_ = half_thickness(s0_);
    cap0_ = {(s0_ - pivot_) * chord_, camber_line(s0_, m_, p_) * chord_};
  }
  if (s1_ < 1) {
    cap_r1_ = half_thickness(s1_);
    cap1_ = {(s1_ - pivot_) * chord_, camber_line(s1_, m_, p_) * chord_};
  }
  box_ = {{1e300, 1e300}, {-1e300, -1e300}};
  auto grow = [&](Vec2 q, double r) {
    box_.lo = {std::min(box_.lo.x, q.x - r), std::min(box_.lo.y, q.y - r)};
    box_.hi = {std::max(box_.hi.x, q.x + r), std::max(box_.hi.y, q.y + r)};
    radius_ = std::max(radius_, norm(q) + r);
  };
  for (int k = 0; k <= kSegments; ++k) grow(upper_[k], 0), grow(lower_[k], 0);
  inv_up_.resize(kSegments), inv_lo_.resize(kSegments);
  for (int k = 0; k < kSegments; ++k) {
    const Vec2 a = upper_[k + 1] - upper_[k], b = lower_[k + 1] - lower_[k];
    inv_up_[k] = dot(a, a) > 0 ? 1 / dot(a, a) : 0;
    inv_lo_[k] = dot(b, b) > 0 ? 1 / dot(b, b) : 0;
  }
  upper_ymin_ = 1e300, lower_ymax_ = -1e300;
  for (int k = 0; k <= kSegments; ++k)
    upper_ymin_ = std::min(upper_ymin_, upper_[k].y), lower_ymax_ = std::max(lower_ymax_, lower_[k].y);
  if (cap_r0_ > 0) grow(cap0_, cap_r0_);
  if (cap_r1_ > 0) grow(cap1_, cap_r1_);
}

double NacaFoil::distance(Vec2 xi, Vec2& n) const {
  const int kSegments = nseg_;
  const double s = xi.x / chord_ + pivot_;
  const double sc = std::clamp(s, s0_, s1_);
  // Node index (fractional) of a chord fraction, inverse of the node spacing above.
  auto index_of = [&](double sv) {
    sv = std::clamp(sv, s0_, s1_);
    const double u = s0_ == 0 ? std::sqrt(sv / s1_) : (sv - s0_) / (s1_ - s0_);
    return u * kSegments;
  };
  // Surface heights at sc from the polylines (consistent with the segments searched below).
  const int kc = std::clamp(int(index_of(sc)), 0, kSegments - 1);
  const double w = (upper_[kc + 1].x > upper_[kc].x) ? std::clamp((sc - pivot_) * chord_ - upper_[kc].x, 0.0,
                                                                  upper_[kc + 1].x - upper_[kc].x) /
                                                           (upper_[kc + 1].x - upper_[kc].x)
                                                     : 0.0;
  const double yu = upper_[kc].y + w * (upper_[kc + 1].y - upper_[kc].y);
  const double yl = lower_[kc].y + w * (lower_[kc + 1].y - lower_[kc].y);
  const bool inside = s >= s0_ && s <= s1_ && xi.y <= yu && xi.y >= yl;
  // Nearest point on each polyline: walk from the segment under the point while the distance
  // decreases (unimodal along a smooth outline for points within its curvature radius).
  double d2s[2];
  Vec2 cs[2], segn[2];
  auto walk = [&](int side) __attribute__((always_inline)) {
    const std::vector<Vec2>& line = side == 0 ? upper_ : lower_;
    const std::vector<double>& inv = side == 0 ? inv_up_ : inv_lo_;
    auto seg = [&](int k, Vec2& c) {
      const Vec2 a = line[k], ab = line[k + 1] - a;
      const double tt = std::clamp(dot(xi - a, ab) * inv[k], 0.0, 1.0);
      c = a + tt * ab;
      const Vec2 e = xi - c;
      return dot(e, e);
    };
    Vec2 c, cn;
    int k = kc;
    double d2 = seg(k, c);
    int step = 0;
    if (k > 0) {
      const double dl = seg(k - 1, cn);
      if (dl < d2) step = -1, d2 = dl, c = cn, k = k - 1;
    }
    if (step == 0) step = 1;
    while (k + step >= 0 && k + step < kSegments) {
      const double dn = seg(k + step, cn);
      if (!(dn < d2)) break;
      d2 = dn, c = cn, k += step;
    }
    const Vec2 ab = line[k + 1] - line[k];
    d2s[side] = d2, cs[side] = c;
    segn[side] = side == 0 ? Vec2{-ab.y, ab.x} : Vec2{ab.y, -ab.x};  // outward: left of upper, right of lower
  };
  // The side facing the point first. Every point of the lower polyline lies at or below lower_ymax_, so its
  // distance is at least y − lower_ymax_ (and the upper's at least upper_ymin_ − y). Where that bound clears
  // the first side's distance by more than the tie tolerance below, the other side can neither win nor tie:
  // it is not walked (that walk ran to the leading edge from above the foil: 19 segments a call on average),
  // and the result is the one both walks gave, to the bit.
  const int first = xi.y >= 0.5 * (yu + yl) ? 0 : 1;
  walk(first);
  const double bound = first == 0 ? xi.y - lower_ymax_ : upper_ymin_ - xi.y;
  if (bound > std::sqrt(d2s[first]) + 1e-8 * chord_) {
    d2s[1 - first] = std::numeric_limits<double>::infinity();
    cs[1 - first] = segn[1 - first] = Vec2{0, 0};
  } else {
    walk(1 - first);
  }
  // Outward unit normal from the nearest point of one side (the segment's normal if ξ is on it).
  auto normal_of = [&](int side) {
    const Vec2 e = xi - cs[side];
    const double m = norm(e);
    if (m > 1e-12 * chord_) return (inside ? -1.0 : 1.0) / m * e;
    const double ms = norm(segn[side]);
    return ms > 0 ? (1.0 / ms) * segn[side] : Vec2{0, 1};
  };
  const int best = d2s[1] < d2s[0] ? 1 : 0;
  double d = std::sqrt(d2s[best]);
  n = normal_of(best);
  // On the medial axis (equidistant from both sides, e.g. the chord line of a symmetric foil, where a
  // grid centred on the foil has its v-faces) the normal jumps from one side's to the other's. Take
  // their mean there, so that mirror points get mirror normals; otherwise the upper side would win
  // every tie and the BDIM first moment (μ1 n·∇f) would push the flow one way across a thin body.
  if (std::abs(std::sqrt(d2s[1 - best]) - d) <= 1e-9 * chord_) n = 0.5 * (normal_of(0) + normal_of(1));
  if (inside) d = -d;
  // Caps at cut ends: union with discs.
  auto cap = [&](Vec2 c, double rad) {
    if (rad <= 0) return;
    const Vec2 rr = xi - c;
    const double mm = norm(rr);
    const double dc = mm - rad;
    if (dc < d) {
      d = dc;
      n = mm > 0 ? (1.0 / mm) * rr : Vec2{1, 0};
    }
  };
  cap(cap0_, cap_r0_);
  cap(cap1_, cap_r1_);
  return d;
}

std::shared_ptr<RigidBody> make_three_section_foil(Vec2 first_pivot, double frequency) {
  auto body = std::make_shared<RigidBody>();
  for (int i = 0; i < 3; ++i) {
    auto m = std::make_shared<HarmonicMotion>();
    m->pivot0 = {first_pivot.x + i / 3.0, first_pivot.y};
    m->frequency = frequency;
    m->heave_amp = 0.02 * (i + 1);
    m->heave_phase = 0.6 * i;
    m->pitch_amp = 0.1 * (i + 1);
    m->pitch_phase = 0.6 * i + 0.5;
    body->add(std::make_shared<NacaFoil>(1.0, 0.12, i / 3.0, 0.0, 0.4, i / 3.0, (i + 1) / 3.0), m);
  }
  return body;
}

}  // namespace fishrl::cfd
