// The BDIM blend: u = V + μ0 f + μ1·∂n f with f = u* − V (predictor); corrector: u = ½(u + that).
//
// That full update sets the band's slip g = u − V to B(g + dt R), B = μ0 + μ1·∂n: a relaxation towards the
// body at a rate the step sets, so the effective wall moves with dt. With a relaxation time τ
// (FlowParams::blend_tau > 0) a step removes the fraction θ = dt/τ of the slip instead. Together with the
// projection that follows (u −= dt μ0 ∇p), one step is
//   s ← (1 − θ) s + B(θ s + dt R) − dt μ0 ∇p,   s = g at the start, u = V + s at the end,
// whose fixed point (1 − B) s = τ (B R − μ0 ∇p) does not depend on dt. θ > 1 would over-relax (the solid's
// slip times 1 − θ a step; unstable at θ ≥ 2), so a step with dt > τ applies that map m = ⌈dt/τ⌉ times with
// θ' = dt/(m τ) and dt/m each (m ≤ kMaxBlendMaps), with the pressure of the last projection (the projection's
// warm start) inside the maps; that pressure's dt μ0 ∇p is then added back, so the projection still solves
// for the whole pressure and at m = 1 the step is the single map above. Without the pressure inside the maps
// the step's fixed point depends on m (the steady Re 40 cylinder moved 1.5 %). Outside the band (μ0 = 1, μ1 =
// 0, V = 0) every form gives uⁿ + dt R, so only the band's box (grown by one face for the ∂n stencil) is
// touched: 2m short passes over it a stage.
//
// Each map is an explicit Euler step of ds/dt = −(1 − μ0) s/τ + F (F = μ0 R + μ1·∂n(s/τ + R) − μ0 ∇p). Its
// slip left after a jump of the body's velocity is (1 − θ')ᵐ of the jump: 0 at dt = τ, ¼ just above, where m
// becomes 2, so a jerky motion's loads move non-monotonically with dt (docs/cfd.md, "A jerky motion's time
// step and the blend's maps"). BlendIntegrator::Exponential integrates the decay exactly instead, e^(−a) with
// a = θ'(1 − μ0), and weighs F by its mean over the map, (1 − e^(−a))/a: the fixed point is the same.
#include <algorithm>
#include <cmath>

#include "cfd/flow.h"
#include "cfd/parallel.h"

namespace fishrl::cfd {
namespace {
// A component's updated faces [i0, i1) x [j0, j1) (Flow::face_range), their part in the band's box (b: the
// first-moment term's faces) and in the box grown by one face (w: where the blend rate keeps its slip).
struct BandFaces {
  int i0, i1, j0, j1, bi0, bi1, bj0, bj1, wi0, wi1, wj0, wj1;
};
BandFaces band_faces(int i0, int i1, int j0, int j1, int band_i0, int band_i1, int band_j0, int band_j1) {
  return {i0,
          i1,
          j0,
          j1,
          std::max(i0, band_i0),
          std::min(i1, band_i1 + 1),
          std::max(j0, band_j0),
          std::min(j1, band_j1 + 1),
          std::max(i0, band_i0 - 1),
          std::min(i1, band_i1 + 2),
          std::max(j0, band_j0 - 1),
          std::min(j1, band_j1 + 2)};
}
// One map's relaxation by its exact solution (BlendIntegrator::Exponential): the slip's decay e^(−a) over the
// map, a = θ'(1 − μ0), and the weight φ = (1 − e^(−a))/a of the forcing, its mean over the map (1 − a/2 +
// a²/6 near a = 0, where the quotient loses float's digits; fluid faces have a = 0 and get the Euler map).
struct Relaxation {
  float decay, weight;
};
inline Relaxation relaxation(float a) {
  if (a < 1e-3f) return {1.f - a + 0.5f * a * a, 1.f - 0.5f * a + a * a / 6.f};
  const float e = std::exp(-a);
  return {e, (1.f - e) / a};
}
}  // namespace

int blend_substeps(double dt_g, double blend_tau) {
  if (!(blend_tau > 0)) return 1;
  // A relative tolerance: advance_to's sub-step is the CFL step to rounding, and dt = m τ must not take one
  // map more.
  const int m = std::max(1, int(std::ceil(dt_g / blend_tau * (1 - 1e-9))));
  return m <= kMaxBlendMaps ? m : 0;
}

void Flow::bdim_blend(bool corrector, double dt_g) {
  const int sx = lay_.sx, G = lay_.g;
  const bool has_band = band_i1_ >= band_i0_ && band_j1_ >= band_j0_;
  // A step longer than kMaxBlendMaps τ (a fixed-dt caller; cfl_dt() stays below it) takes the full update.
  const bool rate = prm_.blend_tau > 0 && has_band && blend_substeps(dt_g, prm_.blend_tau) > 0;
  if (rate) blend_rate(dt_g, corrector);
  // Row by row: the zeroth-moment update, then (in the band) the first-moment term; with a blend rate the
  // band's box (grown by one) takes s from blend_rate instead. f is only read, so rows are independent.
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
      const float* __restrict sl = slip_[a].data();
      float* __restrict u = u_[a].data();
      // μ1 is zero outside the band: add the first-moment term there only.
      const BandFaces bf = band_faces(i0, i1, j0, j1, band_i0_, band_i1_, band_j0_, band_j1_);
      const int bi0 = bf.bi0, bi1 = bf.bi1, bj0 = bf.bj0, bj1 = bf.bj1;
      const int wi0 = bf.wi0, wi1 = bf.wi1, wj0 = bf.wj0, wj1 = bf.wj1;
      const float w = corrector ? 0.25f : 0.5f;  // ½ of the central difference, times ½ in the corrector
      for (int j = std::max(j0, ja); j < std::min(j1, jb); ++j) {
        const int r = j * sx;
        const bool in_box = rate && j >= wj0 && j < wj1;
        // Columns of the box are written from the slip; the loops beside them skip them.
        const int c0 = in_box ? wi0 : i1, c1 = in_box ? wi1 : i1;
        if (corrector) {
          for (int k = r + i0; k < r + c0; ++k) u[k] = 0.5f * (u[k] + V[k] + m0[k] * f[k]);
          for (int k = r + c0; k < r + c1; ++k) u[k] = 0.5f * (u[k] + V[k] + sl[k]);
          for (int k = r + c1; k < r + i1; ++k) u[k] = 0.5f * (u[k] + V[k] + m0[k] * f[k]);
        } else {
          for (int k = r + i0; k < r + c0; ++k) u[k] = V[k] + m0[k] * f[k];
          for (int k = r + c0; k < r + c1; ++k) u[k] = V[k] + sl[k];
          for (int k = r + c1; k < r + i1; ++k) u[k] = V[k] + m0[k] * f[k];
        }
        if (rate || j < bj0 || j >= bj1) continue;
        for (int k = r + bi0; k < r + bi1; ++k)
          u[k] += w * (m1x[k] * (f[k + 1] - f[k - 1]) + m1y[k] * (f[k + sx] - f[k - sx]));
      }
    }
  });
}

// slip_ = s after m maps s ← (1 − θ') s + B(θ' s + dt R / m) − (dt/m) μ0 ∇p from s = g = uⁿ − V, then + dt μ0
// ∇p (p the last projection's), over the band's box grown by one face (the ∂n stencil of a band face reads
// its neighbours' argument), with dt R = f − g.
void Flow::blend_rate(double dt_g, bool corrector) {
  const int sx = lay_.sx;
  const int m = blend_substeps(dt_g, prm_.blend_tau);
  const float theta = float(dt_g / (m * prm_.blend_tau)), keep = 1.f - theta, per = 1.f / float(m);
  const float dtp = float(dt_g) / float(m);
  const long work = long(band_i1_ - band_i0_ + 3) * (band_j1_ - band_j0_ + 3) * 2;
  const float* __restrict p = p_.data();
  const bool exponential = prm_.blend_integrator == BlendIntegrator::Exponential;
  // row(a, j, bf) for each component a and each of its rows j in the band's box grown by one (rows in
  // parallel).
  auto grown_rows = [&](auto&& row) {
    for_rows(threads_, band_j0_ - 1, band_j1_ + 2, work, [&](int ja, int jb, int) {
      for (int a = 0; a < 2; ++a) {
        int i0, i1, j0, j1;
        face_range(a, 0, i0, i1);
        face_range(a, 1, j0, j1);
        const BandFaces bf = band_faces(i0, i1, j0, j1, band_i0_, band_i1_, band_j0_, band_j1_);
        for (int j = std::max(j0, ja); j < std::min(j1, jb); ++j) row(a, j, bf);
      }
    });
  };
  if (exponential && !corrector)  // an exp a face once a step: std::exp does not vectorise
    grown_rows([&](int a, int j, const BandFaces& bf) {
      const float* __restrict m0 = mu0_[a].data();
      float* __restrict dec = relax_decay_[a].data();
      float* __restrict wgt = relax_weight_[a].data();
      for (int k = j * sx + bf.wi0; k < j * sx + bf.wi1; ++k) {
        const Relaxation e = relaxation(theta * (1.f - m0[k]));
        dec[k] = e.decay, wgt[k] = e.weight;
      }
    });
  for (int it = 0; it < m; ++it) {
    // The map's argument q = θ' s + dt R / m on the grown box.
    grown_rows([&](int a, int j, const BandFaces& bf) {
      const float* __restrict f = f_[a].data();
      const float* __restrict V = V_[a].data();
      const float* __restrict u0 = u0_[a].data();
      float* __restrict s = slip_[a].data();
      float* __restrict q = slip_arg_[a].data();
      for (int k = j * sx + bf.wi0; k < j * sx + bf.wi1; ++k) {
        const float g = u0[k] - V[k];
        if (it == 0) s[k] = g;
        q[k] = theta * s[k] + per * (f[k] - g);
      }
    });
    // s ← (1 − θ') s + μ0 q + μ1·∂n q − (dt/m) μ0 ∇p (the first-moment term on band faces only, as in the
    // full update); the last map also adds dt μ0 ∇p back, so its pressure weight is dt − dt/m (0 at m = 1).
    const float wp = it + 1 == m ? float(dt_g) - dtp : -dtp;
    const float back = it + 1 == m ? float(dt_g) : 0.f;  // the pressure added back by the last map
    grown_rows([&](int a, int j, const BandFaces& bf) {
      const int sa = a == 0 ? 1 : sx, r = j * sx;
      const int wi0 = bf.wi0, wi1 = bf.wi1, bi0 = bf.bi0, bi1 = bf.bi1;
      const bool band_row = j >= bf.bj0 && j < bf.bj1;
      const float* __restrict m0 = mu0_[a].data();
      const float* __restrict m1x = mu1_[a][0].data();
      const float* __restrict m1y = mu1_[a][1].data();
      const float* __restrict q = slip_arg_[a].data();
      float* __restrict s = slip_[a].data();
      if (exponential) {
        // s ← e^(−a) s + φ (μ0 dt R / m + μ1·∂n q − (dt/m) μ0 ∇p), a = θ'(1 − μ0), with μ0 dt R / m =
        // μ0 (q − θ' s); the last map adds dt μ0 ∇p back as above.
        const float* __restrict dec = relax_decay_[a].data();
        const float* __restrict wgt = relax_weight_[a].data();
        for (int k = r + wi0; k < r + wi1; ++k) {
          const float s0 = s[k], gp = p[k] - p[k - sa];
          s[k] = dec[k] * s0 + wgt[k] * (m0[k] * (q[k] - theta * s0) - dtp * m0[k] * gp) + back * m0[k] * gp;
        }
        if (band_row)
          for (int k = r + bi0; k < r + bi1; ++k)
            s[k] += wgt[k] * 0.5f * (m1x[k] * (q[k + 1] - q[k - 1]) + m1y[k] * (q[k + sx] - q[k - sx]));
        return;
      }
      if (wp != 0)
        for (int k = r + wi0; k < r + wi1; ++k)
          s[k] = keep * s[k] + m0[k] * q[k] + wp * m0[k] * (p[k] - p[k - sa]);
      else
        for (int k = r + wi0; k < r + wi1; ++k) s[k] = keep * s[k] + m0[k] * q[k];
      if (band_row)
        for (int k = r + bi0; k < r + bi1; ++k)
          s[k] += 0.5f * (m1x[k] * (q[k + 1] - q[k - 1]) + m1y[k] * (q[k + sx] - q[k - sx]));
    });
  }
}

}  // namespace fishrl::cfd
