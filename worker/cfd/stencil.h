// Point-wise stencils of the momentum equation (grid units, Δx = 1), each a tiny inline function.
#pragma once
#include <algorithm>

namespace fishrl::cfd {

/// median(a, b, c) = the middle value of three.
inline float median(float a, float b, float c) {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
}

/// quick(u, c, d): face value between c (upwind cell) and d (downwind), u the cell before c.
/// κ = 1/3 upwind interpolation (5c + 2d − u)/6 bounded by a median limiter of steepness 10:
///   median((5c + 2d − u)/6, c, median(10c − 9u, c, d))
inline float quick(float u, float c, float d) {
  return median((5.f * c + 2.f * d - u) * (1.f / 6.f), c, median(10.f * c - 9.f * u, c, d));
}
/// central(u, c, d) = (c + d)/2.
inline float central(float, float c, float d) { return 0.5f * (c + d); }

struct Quick {
  static float face(float u, float c, float d) { return quick(u, c, d); }
};
struct Central {
  static float face(float u, float c, float d) { return central(u, c, d); }
};

/// flux<S>(q, w, k, sd, sa, nu): momentum flux of component q through the lower face (direction
/// stride sd) of its control volume at k, with the transport velocity averaged from component w
/// (the velocity normal to that face) over the stride sa of q's own direction:
///   vel = ½(w[k] + w[k − sa]),  Φ = vel · S(q upwind stencil) − ν (q[k] − q[k − sd]).
template <class S>
inline float flux(const float* __restrict q, const float* __restrict w, int k, int sd, int sa, float nu) {
  const float vel = 0.5f * (w[k] + w[k - sa]);
  // The upwind side's three values first, then one face value (selecting the inputs, not the two outputs,
  // halves the limiter's arithmetic; the same operations on the same values, so the same bits).
  // (All four loads first: selecting addresses made GCC gather, 3x slower.)
  const float qm2 = q[k - 2 * sd], qm1 = q[k - sd], q0 = q[k], qp1 = q[k + sd];
  const bool pos = vel > 0.f;
  const float a = pos ? qm2 : qp1;
  const float c = pos ? qm1 : q0;
  const float d = pos ? q0 : qm1;
  return vel * S::face(a, c, d) - nu * (q[k] - q[k - sd]);
}

}  // namespace fishrl::cfd
