// Loads on each part through the BDIM kernel: a smoothed surface delta turns the surface
// integrals into sums over cells near the surface (d in cells, ε the BDIM half-width, n the outward
// normal, t = ẑ × n, x_s = x − d h n the nearest surface point):
//   F_p = −Σ p n kern(d) Δx                 (WaterLily's nds, two-sided, width ±1 cell)
//   F_v =  Σ τ_w t kern(d) Δx,  τ_w = ν ∂u_t/∂n at x_s  (ViscousStress::WallShear, the default)
//   M = Σ (x − about) × dF_p + (x_s − about) × dF_v,   P = −Σ dF_p·V(x) + dF_v·V(x_s),   P_p = −Σ dF_p·V.
// The wall shear is reconstructed outside the band, because BDIM smooths the velocity over ±ε and the
// strain inside or at the edge of the band is the smoothed one: u_t, the tangential velocity relative to
// the part's rigid motion (V continued to the sample point, so a rotating part's own strain-free motion
// adds nothing), is sampled (bilinear) at d_k = ε + kWallShearOffsets[k] cells out along the normal from
// x_s and interpolated by the cubic through the four samples; τ_w = ν p'(0). The fit is not pinned to
// u_t(0) = 0: the BDIM flow's no-slip point is not exactly at d = 0, and fits pinned there drift away from
// a momentum balance as the resolution rises, while this one converges to it (docs/cfd.md, Near-body
// accuracy, has the measured alternatives).
// ViscousStress::BandEdge (before issue 12, to reproduce): F_v = Σ 2ν S·n kern(d − ε) Δx, a one-cell
// delta at the band's outer edge, M and P with dF_v at the cell centre x; it reads the Re 100 cylinder's
// skin friction about 1/3 low.
// Each cell counts for the nearest part only (smallest d), so the parts' loads add up to the
// union's and where two links overlap at a joint neither counts the surface hidden in the other.
// Sums are kept per row and the rows added in row order, so the loads do not depend on the thread count.
// The body is placed at loads_time() (LoadTime::MidStep: the middle of the last step, where its pressure
// acts; the projection's pressure is the impulse over the step divided by dt), the velocity field is the
// step's end: the free wall-shear fit does not care where the wall sits within a fraction of a cell.
#include <algorithm>
#include <array>
#include <cmath>

#include "cfd/flow.h"
#include "cfd/kernel.h"
#include "cfd/parallel.h"

namespace fishrl::cfd {
namespace {
// The wall-shear samples, in cells beyond the band's outer edge ε (forces.cpp header).
constexpr std::array<double, 4> kWallShearOffsets = {0.5, 1.5, 2.5, 3.5};
constexpr int kWallShearSamples = int(kWallShearOffsets.size());

// wall_shear_weights(eps) = w with p'(0) = Σ w_k p(d_k) for the polynomial p of degree K − 1 through
// the K samples at d_k = eps + kWallShearOffsets[k]; Lagrange:
//   w_k = L_k'(0) = Σ_{l≠k} Π_{j≠k,l} (−d_j) / Π_{j≠k} (d_k − d_j).
std::array<double, kWallShearSamples> wall_shear_weights(double eps) {
  std::array<double, kWallShearSamples> d{}, w{};
  for (int k = 0; k < kWallShearSamples; ++k) d[k] = eps + kWallShearOffsets[k];
  for (int k = 0; k < kWallShearSamples; ++k) {
    double num = 0, den = 1;
    for (int j = 0; j < kWallShearSamples; ++j)
      if (j != k) den *= d[k] - d[j];
    for (int l = 0; l < kWallShearSamples; ++l) {
      if (l == k) continue;
      double prod = 1;
      for (int j = 0; j < kWallShearSamples; ++j)
        if (j != k && j != l) prod *= -d[j];
      num += prod;
    }
    w[k] = num / den;
  }
  return w;
}
}  // namespace

PartLoads Flow::loads(int part, Vec2 about) const {
  PartLoads out;
  if (!body_ || part < 0 || part >= body_->num_parts()) return out;
  const int sx = lay_.sx;
  const double tl = loads_time();  // the body where the step's pressure acts (LoadTime)
  const Box b = body_->bounds_part(part, tl);
  const double eps = prm_.eps;
  const bool wall_shear = prm_.viscous_stress == ViscousStress::WallShear;
  const double d_max = wall_shear ? 1 : eps + 1;  // the outer end of the deltas, cells
  const double m = (d_max + 1) * h_;              // cells with d < d_max lie this close to the box
  const int i0 = std::max(0, int(std::floor((b.lo.x - m - prm_.origin.x) / h_)));
  const int i1 = std::min(lay_.nx - 1, int(std::floor((b.hi.x + m - prm_.origin.x) / h_)));
  const int j0 = std::max(0, int(std::floor((b.lo.y - m - prm_.origin.y) / h_)));
  const int j1 = std::min(lay_.ny - 1, int(std::floor((b.hi.y + m - prm_.origin.y) / h_)));
  if (i1 < i0 || j1 < j0) return out;
  const int nparts = body_->num_parts();
  Box boxes[64];  // the other parts' boxes, for the nearest-part test
  for (int o = 0; o < std::min(nparts, 64); ++o) boxes[o] = body_->bounds_part(o, tl);
  const double two_nu = 2 * nu_g_;  // 2ν_g S_g = physical stress (ν_g = ν/h, S_g = S h)
  const std::array<double, kWallShearSamples> ws = wall_shear_weights(eps);
  const float* u = u_[0].data();
  const float* v = u_[1].data();
  body_->prepare(tl);
  // Each row's sums on its own (rows in parallel, parallel.h), then the rows added in order.
  const long work = long(i1 - i0 + 1) * (j1 - j0 + 1) * kSampleWork;
  for_each_row(threads_, j0, j1 + 1, work, [&](int j, int) {
    double fpx = 0, fpy = 0, fvx = 0, fvy = 0, mz = 0, pw = 0, pwp = 0;
    for (int i = i0; i <= i1; ++i) {
      const Vec2 x = cell_centre(i, j);
      if (body_->farther_than(part, x, tl, d_max * h_)) continue;  // no delta reaches it: skip the distance
      const BodySample s = body_->sample_part(part, x, tl);
      const double dg = s.d / h_;
      if (!(dg > -1 && dg < d_max)) continue;
      const double w = kern(dg);                          // two-sided delta at the surface
      const double wv = wall_shear ? w : kern(dg - eps);  // band edge: one-cell delta at its outer edge
      // The cell belongs to the nearest part (smallest d, ties to the lower index): the parts'
      // sums then add up exactly to the union's, and surface hidden inside another part is skipped.
      bool mine = true;
      for (int o = 0; o < nparts && mine; ++o) {
        if (o == part) continue;
        const Box bo = o < 64 ? boxes[o] : body_->bounds_part(o, tl);
        if (x.x < bo.lo.x - m || x.x > bo.hi.x + m || x.y < bo.lo.y - m || x.y > bo.hi.y + m) continue;
        const double dog = body_->sample_part(o, x, tl).d / h_;
        mine = o < part ? dog > dg : dog >= dg;
      }
      if (!mine || (w <= 0 && wv <= 0)) continue;
      const int k = lay_.cell(i, j);
      const double p = p_[k];
      const double wh = w * h_;
      const Vec2 dFp{-p * s.n.x * wh, -p * s.n.y * wh};
      if (wall_shear) {
        const double nn = norm(s.n);  // < 1 on a medial axis (body.h): the fit wants a unit normal
        Vec2 dFv{0, 0}, xs = x;
        if (nn > 0) {
          const Vec2 n = (1 / nn) * s.n, tn = perp(n);
          xs = x - s.d * n;
          double a = 0;  // ∂u_t/∂d at the wall, d in cells
          for (int q = 0; q < kWallShearSamples; ++q) {
            const Vec2 xq = xs + ((eps + kWallShearOffsets[q]) * h_) * n;
            a += ws[q] * dot(velocity_at(xq) - body_->velocity_part(part, xq, tl), tn);
          }
          dFv = (prm_.nu * a / h_ * wh) * tn;
        }
        fpx += dFp.x, fpy += dFp.y, fvx += dFv.x, fvy += dFv.y;
        mz += cross(x - about, dFp) + cross(xs - about, dFv);
        pw -= dot(dFp, s.V) + dot(dFv, body_->velocity_part(part, xs, tl));
      } else {
        const double sxx = u[k + 1] - u[k], syy = v[k + sx] - v[k];
        const double sxy = 0.5 * (0.25 * (u[k + sx] + u[k + 1 + sx] - u[k - sx] - u[k + 1 - sx]) +
                                  0.25 * (v[k + 1] + v[k + 1 + sx] - v[k - 1] - v[k - 1 + sx]));
        const double wvh = wv * h_;
        const Vec2 dFv{two_nu * (sxx * s.n.x + sxy * s.n.y) * wvh,
                       two_nu * (sxy * s.n.x + syy * s.n.y) * wvh};
        const Vec2 dF = dFp + dFv;
        fpx += dFp.x, fpy += dFp.y, fvx += dFv.x, fvy += dFv.y;
        mz += cross(x - about, dF);
        pw -= dot(dF, s.V);
      }
      pwp -= dot(dFp, s.V);
    }
    load_rows_[j] = {fpx, fpy, fvx, fvy, mz, pw, pwp};
  });
  std::array<double, 7> sum{};
  for (int j = j0; j <= j1; ++j)
    for (int c = 0; c < 7; ++c) sum[c] += load_rows_[j][c];
  out.pressure_force = {sum[0], sum[1]};
  out.viscous_force = {sum[2], sum[3]};
  out.moment = sum[4];
  out.power = sum[5];
  out.pressure_power = sum[6];
  return out;
}

PartLoads Flow::total_loads(Vec2 about) const {
  PartLoads sum;
  if (!body_) return sum;
  for (int k = 0; k < body_->num_parts(); ++k) {
    const PartLoads l = loads(k, about);
    sum.pressure_force += l.pressure_force;
    sum.viscous_force += l.viscous_force;
    sum.moment += l.moment;
    sum.power += l.power;
    sum.pressure_power += l.pressure_power;
  }
  return sum;
}

}  // namespace fishrl::cfd
