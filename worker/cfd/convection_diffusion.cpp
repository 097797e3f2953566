// Convection–diffusion right-hand side in conservative flux form, and the BDIM blend.
//
// For component a:  R_a = −∇·(u_a u) + ν∇²u_a  =  Σ_d (Φ_d(k) − Φ_d(k + δ_d)),  Φ from stencil.h.
// Each face flux is computed once: x-fluxes of a row into a row buffer, y-fluxes of the row's upper
// faces reused as the next row's lower faces (within a thread's block of rows, see parallel.h).
#include <algorithm>

#include "cfd/flow.h"
#include "cfd/parallel.h"
#include "cfd/stencil.h"

namespace fishrl::cfd {
namespace {

template <class S>
void rhs_component(const float* __restrict q, const float* __restrict wx, const float* __restrict wy,
                   const float* __restrict q0, const float* __restrict V, float* __restrict f, int sx, int sa,
                   int i0, int i1, int j0, int j1, float nu, float dt, float* __restrict fx,
                   float* __restrict lo, float* __restrict hi) {
  // Lower y-faces of the first row.
  for (int i = i0; i < i1; ++i) lo[i] = flux<S>(q, wy, j0 * sx + i, sx, sa, nu);
  for (int j = j0; j < j1; ++j) {
    const int r = j * sx;
    for (int i = i0; i <= i1; ++i) fx[i] = flux<S>(q, wx, r + i, 1, sa, nu);
    for (int i = i0; i < i1; ++i) hi[i] = flux<S>(q, wy, r + sx + i, sx, sa, nu);
    for (int i = i0; i < i1; ++i) {
      const int k = r + i;
      f[k] = q0[k] + dt * ((fx[i] - fx[i + 1]) + (lo[i] - hi[i])) - V[k];
    }
    std::swap(lo, hi);
  }
}

}  // namespace

void Flow::conv_diff(const std::array<Field, 2>& q, double dt_g) {
  const int sx = lay_.sx, G = lay_.g;
  // Rows [G, G + ny) hold every updated face of both components; each thread takes a block of rows with
  // its own flux buffers and computes the lower y-fluxes of its first row itself (the same numbers the
  // row below would have passed up).
  for_rows(threads_, G, G + lay_.ny, long(lay_.nx) * lay_.ny * 2, [&](int ja, int jb, int t) {
    float* fx = flux_.data() + std::size_t(3 * t) * (sx + 2);
    for (int a = 0; a < 2; ++a) {
      int i0, i1, j0, j1;
      face_range(a, 0, i0, i1);
      face_range(a, 1, j0, j1);
      j0 = std::max(j0, ja), j1 = std::min(j1, jb);
      if (j0 >= j1) continue;
      const int sa = a == 0 ? 1 : sx;
      auto run = [&](auto scheme) {
        using S = decltype(scheme);
        rhs_component<S>(q[a].data(), q[0].data(), q[1].data(), u0_[a].data(), V_[a].data(), f_[a].data(), sx,
                         sa, i0, i1, j0, j1, float(nu_g_), float(dt_g), fx, fx + (sx + 2), fx + 2 * (sx + 2));
      };
      if (prm_.convection == Convection::Quick)
        run(Quick{});
      else
        run(Central{});
    }
  });
}

// u = V + μ0 f + μ1·∂n f with f = u* − V (predictor); corrector: u = ½(u + that).
//
// That full update sets the band's slip g = u − V to B(g + dt R), B = μ0 + μ1·∂n: a relaxation towards the
// body at a rate the step sets. With a relaxation time τ (FlowParams::blend_tau > 0) a step removes the
// fraction θ = dt/τ of the slip instead: u = V + (1 − θ) g + B(θ g + dt R) with g = uⁿ − V, i.e. f is
// replaced by f − (1 − θ) g and (1 − θ) g is added. Its fixed point (1 − B) g = τ B R is the full update's at
// dt = τ, whatever dt; θ = 1 is the full update; θ ≤ kMaxBlendTheta (flow.h: cfl_dt() keeps dt ≤ 1.5 τ).
// Outside the band (μ0 = 1, μ1 = 0, V = 0) both give uⁿ + dt R, so only the band's box is touched. (A form
// implicit in the μ0 part, stable for any dt, was tried: its wall moved with dt again, by 6 % of the 48-cell
// fish's C_T from cfl 0.4 to 1.6; our reading, not measured: the pressure correction after the blend then
// enters the fixed point with dt.)
void Flow::bdim_blend(bool corrector, double dt_g) {
  const int sx = lay_.sx, G = lay_.g;
  // A step longer than the cap (a caller's fixed dt) takes the full update, stable at any dt: over-relaxing
  // by 1.5 at dt >> τ made the heaving cylinder's mean power negative at 25 steps a period.
  // The cap is compared with a relative tolerance: advance_to's sub-step is the CFL step to rounding, and a
  // step one rounding above the cap took the full update (the wall of τ = dt; test
  // Flow.ABlendRateStepAtTheCapUpToRoundingKeepsTheBlendRate).
  const double ratio = prm_.blend_tau > 0 ? dt_g / prm_.blend_tau : 1.0;
  const double theta = ratio <= kMaxBlendTheta * (1 + 1e-6) ? ratio : 1.0;
  const bool partial = theta != 1 && band_i1_ >= band_i0_;
  const float keep = float(1 - theta);
  if (partial)  // f −= (1 − θ) g over the band's box first: the ∂n f stencil reads the neighbour rows
    for_rows(threads_, band_j0_, band_j1_ + 1, long(band_i1_ - band_i0_ + 1) * (band_j1_ - band_j0_ + 1) * 2,
             [&](int ja, int jb, int) {
               for (int a = 0; a < 2; ++a) {
                 int i0, i1, j0, j1;
                 face_range(a, 0, i0, i1);
                 face_range(a, 1, j0, j1);
                 i0 = std::max(i0, band_i0_), i1 = std::min(i1, band_i1_ + 1);
                 float* __restrict f = f_[a].data();
                 const float* __restrict V = V_[a].data();
                 const float* __restrict u0 = u0_[a].data();
                 for (int j = std::max({j0, ja, band_j0_}); j < std::min({j1, jb, band_j1_ + 1}); ++j)
                   for (int k = j * sx + i0; k < j * sx + i1; ++k) f[k] -= keep * (u0[k] - V[k]);
               }
             });
  // Row by row: the zeroth-moment update of a row, then (in the band) its first-moment term. f is only
  // read, so a row's update needs no other row's.
  for_rows(threads_, G, G + lay_.ny, long(lay_.nx) * lay_.ny * 2, [&](int ja, int jb, int) {
    for (int a = 0; a < 2; ++a) {
      int i0, i1, j0, j1;
      face_range(a, 0, i0, i1);
      face_range(a, 1, j0, j1);
      const float* __restrict f = f_[a].data();
      const float* __restrict V = V_[a].data();
      const float* __restrict m0 = mu0_[a].data();
      const float* __restrict m1x = mu1_[a][0].data();
      const float* __restrict m1y = mu1_[a][1].data();
      const float* __restrict u0 = u0_[a].data();
      float* __restrict u = u_[a].data();
      // μ1 is zero outside the band: add the first-moment term there only.
      const int bi0 = std::max(i0, band_i0_), bi1 = std::min(i1, band_i1_ + 1);
      const int bj0 = std::max(j0, band_j0_), bj1 = std::min(j1, band_j1_ + 1);
      const float w = corrector ? 0.25f : 0.5f;  // ½ of the central difference, times ½ in the corrector
      const float wk = corrector ? 0.5f * keep : keep;
      for (int j = std::max(j0, ja); j < std::min(j1, jb); ++j) {
        const int r = j * sx;
        if (corrector)
          for (int k = r + i0; k < r + i1; ++k) u[k] = 0.5f * (u[k] + V[k] + m0[k] * f[k]);
        else
          for (int k = r + i0; k < r + i1; ++k) u[k] = V[k] + m0[k] * f[k];
        if (j < bj0 || j >= bj1) continue;
        if (partial)
          for (int k = r + bi0; k < r + bi1; ++k) u[k] += wk * (u0[k] - V[k]);
        for (int k = r + bi0; k < r + bi1; ++k)
          u[k] += w * (m1x[k] * (f[k + 1] - f[k - 1]) + m1y[k] * (f[k + sx] - f[k - sx]));
      }
    }
  });
}

}  // namespace fishrl::cfd
