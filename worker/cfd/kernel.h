// The BDIM kernel and its moments (Maertens & Weymouth 2015), as functions of the signed distance
// d measured in units of the kernel half-width ε (d > 0 in the fluid).
//
//   kern(d)  = (1 + cos πd)/2                         raised cosine, support |d| ≤ 1, ∫kern = 1
//   kern0(d) = (1 + d + sin(πd)/π)/2                  zeroth moment, ∫_{-1}^{d} kern: μ0 = kern0(d/ε)
//   kern1(d) = (1 − d²)/4 − (d sin πd + (1 + cos πd)/π)/(2π)   first moment: μ1 = ε kern1(d/ε)
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

namespace fishrl::cfd {

/// kern(d) = (1 + cos πd)/2 for |d| < 1, else 0.
inline double kern(double d) { return std::abs(d) >= 1 ? 0.0 : 0.5 * (1 + std::cos(std::numbers::pi * d)); }
/// kern0(d) = ∫_{−1}^{d} kern: 0 in the solid (d ≤ −1), ½ on the surface, 1 in the fluid (d ≥ 1).
inline double kern0(double d) {
  if (d <= -1) return 0.0;
  if (d >= 1) return 1.0;
  return 0.5 * (1 + d + std::sin(std::numbers::pi * d) / std::numbers::pi);
}
/// kern1(d) = −∫_{−1}^{d} s·kern(s) ds, the first moment (zero at |d| = 1, (1/4 − 1/π²) at d = 0).
inline double kern1(double d) {
  d = std::clamp(d, -1.0, 1.0);
  const double pi = std::numbers::pi;
  return 0.25 * (1 - d * d) - (d * std::sin(pi * d) + (1 + std::cos(pi * d)) / pi) / (2 * pi);
}
/// mu0(d, ε) = kern0(d/ε), thresholded to exactly 0 just above d/ε = −1 so 1/μ0 stays bounded.
inline double mu0(double d, double eps) {
  const double s = d / eps;
  return s < -1 + 1e-3 ? 0.0 : kern0(s);
}
/// mu1(d, ε) = ε kern1(d/ε); multiplied by the normal n_j it weights ∂f/∂x_j in the BDIM update.
inline double mu1(double d, double eps) { return eps * kern1(d / eps); }

}  // namespace fishrl::cfd
