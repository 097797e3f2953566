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
  loads_pass(part, about, &out);
  return out;
}

void Flow::all_loads(Vec2 about, std::vector<PartLoads>& out) const {
  out.assign(std::size_t(body_ ? body_->num_parts() : 0), PartLoads{});
  if (!out.empty()) loads_pass(-1, about, out.data());
}

PartLoads Flow::total_loads(Vec2 about) const {
  PartLoads sum;
  std::vector<PartLoads> parts;
  all_loads(about, parts);
  for (const PartLoads& l : parts) {
    sum.pressure_force += l.pressure_force;
    sum.viscous_force += l.viscous_force;
    sum.moment += l.moment;
    sum.power += l.power;
    sum.pressure_power += l.pressure_power;
  }
  return sum;
}

// One pass for one part (only >= 0: out[0]) or for every part (only < 0: out[k]). A cell belongs to the
// nearest part, so each part's distance is sampled once per cell, and the owner's loads are the ones added.
// A part's cells are visited in the same order, and its rows summed in the same order, whether it is
// computed alone or with the others, so loads(k) and all_loads()[k] are the same bits.
void Flow::loads_pass(int only, Vec2 about, PartLoads* out) const {
  const int sx = lay_.sx;
  const int nparts = body_->num_parts();
  const double tl = loads_time();  // the body where the step's pressure acts (LoadTime)
  const double eps = prm_.eps;
  const bool wall_shear = prm_.viscous_stress == ViscousStress::WallShear;
  const double d_max = wall_shear ? 1 : eps + 1;  // the outer end of the deltas, cells
  const double m = (d_max + 1) * h_;              // cells with d < d_max lie this close to a part's box
  // Each part's box grown by m, and its cell range in the domain (empty if it lies outside).
  load_boxes_.resize(std::size_t(nparts));
  CellRange visit{lay_.nx, -1, lay_.ny, -1};
  for (int k = 0; k < nparts; ++k) {
    LoadBox& lb = load_boxes_[std::size_t(k)];
    const Box b = body_->bounds_part(k, tl);
    lb.lo = {b.lo.x - m, b.lo.y - m}, lb.hi = {b.hi.x + m, b.hi.y + m};
    lb.cells = {std::max(0, int(std::floor((lb.lo.x - prm_.origin.x) / h_))),
                std::min(lay_.nx - 1, int(std::floor((lb.hi.x - prm_.origin.x) / h_))),
                std::max(0, int(std::floor((lb.lo.y - prm_.origin.y) / h_))),
                std::min(lay_.ny - 1, int(std::floor((lb.hi.y - prm_.origin.y) / h_)))};
    if (only >= 0 && k != only) continue;
    const CellRange& c = lb.cells;
    if (c.i1 < c.i0 || c.j1 < c.j0) continue;
    visit = {std::min(visit.i0, c.i0), std::max(visit.i1, c.i1), std::min(visit.j0, c.j0),
             std::max(visit.j1, c.j1)};
  }
  if (visit.i1 < visit.i0 || visit.j1 < visit.j0) return;
  const int ny = lay_.ny;
  load_rows_.resize(std::size_t(nparts) * std::size_t(ny));
  const double two_nu = 2 * nu_g_;  // 2ν_g S_g = physical stress (ν_g = ν/h, S_g = S h)
  const std::array<double, kWallShearSamples> ws = wall_shear_weights(eps);
  const float* u = u_[0].data();
  const float* v = u_[1].data();
  body_->prepare(tl);
  // Each row's sums on its own (rows in parallel, parallel.h), then the rows added in order.
  const long work = long(visit.i1 - visit.i0 + 1) * (visit.j1 - visit.j0 + 1) * kSampleWork;
  for_each_row(threads_, visit.j0, visit.j1 + 1, work, [&](int j, int) {
    for (int k = 0; k < nparts; ++k) load_rows_[std::size_t(k) * ny + j] = {};
    for (int i = visit.i0; i <= visit.i1; ++i) {
      const Vec2 x = cell_centre(i, j);
      // The nearest part (smallest d, ties to the lower index): the parts' sums then add up exactly to the
      // union's, and surface hidden inside another part is skipped. A part whose grown box misses x, or
      // that is certainly beyond the deltas, cannot be nearer than one that counts.
      int part = -1;
      BodySample s{};
      double dg = 0;
      for (int k = 0; k < nparts; ++k) {
        const LoadBox& lb = load_boxes_[std::size_t(k)];
        if (x.x < lb.lo.x || x.x > lb.hi.x || x.y < lb.lo.y || x.y > lb.hi.y) continue;
        if (body_->farther_than(k, x, tl, d_max * h_)) continue;
        const BodySample sk = body_->sample_part(k, x, tl);
        if (part < 0 || sk.d / h_ < dg) part = k, s = sk, dg = sk.d / h_;
      }
      if (part < 0 || (only >= 0 && part != only) || !(dg > -1 && dg < d_max)) continue;
      const double w = kern(dg);                          // two-sided delta at the surface
      const double wv = wall_shear ? w : kern(dg - eps);  // band edge: one-cell delta at its outer edge
      if (w <= 0 && wv <= 0) continue;
      std::array<double, 7>& row = load_rows_[std::size_t(part) * ny + j];
      double &fpx = row[0], &fpy = row[1], &fvx = row[2], &fvy = row[3], &mz = row[4], &pw = row[5],
             &pwp = row[6];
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
  });
  for (int k = 0; k < nparts; ++k) {
    if (only >= 0 && k != only) continue;
    const CellRange& c = load_boxes_[std::size_t(k)].cells;
    if (c.i1 < c.i0 || c.j1 < c.j0) continue;
    std::array<double, 7> sum{};
    for (int j = c.j0; j <= c.j1; ++j)
      for (int q = 0; q < 7; ++q) sum[q] += load_rows_[std::size_t(k) * ny + j][q];
    PartLoads& o = out[only >= 0 ? 0 : k];
    o.pressure_force = {sum[0], sum[1]};
    o.viscous_force = {sum[2], sum[3]};
    o.moment = sum[4];
    o.power = sum[5];
    o.pressure_power = sum[6];
  }
}

}  // namespace fishrl::cfd
