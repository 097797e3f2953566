// Point sampling (sensors): bilinear interpolation of the staggered fields, and cell-centre values.
#include <algorithm>
#include <cmath>

#include "cfd/flow.h"

namespace fishrl::cfd {
namespace {
// Bilinear interpolation of a field whose sample (0,0) sits at grid coordinate (ox, oy).
double bilinear(const Field& a, const Layout& L, double gx, double gy, double ox, double oy, int ni, int nj) {
  const double xi = std::clamp(gx - ox, 0.0, double(ni - 1) - 1e-9);
  const double yj = std::clamp(gy - oy, 0.0, double(nj - 1) - 1e-9);
  const int i = int(xi), j = int(yj);
  const double wx = xi - i, wy = yj - j;
  const int k = L.cell(i, j);
  return (1 - wy) * ((1 - wx) * a[k] + wx * a[k + 1]) + wy * ((1 - wx) * a[k + L.sx] + wx * a[k + L.sx + 1]);
}
}  // namespace

double Flow::pressure_at(Vec2 x) const {
  const double gx = (x.x - prm_.origin.x) / h_, gy = (x.y - prm_.origin.y) / h_;
  return bilinear(p_, lay_, gx, gy, 0.5, 0.5, lay_.nx, lay_.ny);
}

Vec2 Flow::velocity_at(Vec2 x) const {
  const double gx = (x.x - prm_.origin.x) / h_, gy = (x.y - prm_.origin.y) / h_;
  return {bilinear(u_[0], lay_, gx, gy, 0.0, 0.5, lay_.nx + 1, lay_.ny),
          bilinear(u_[1], lay_, gx, gy, 0.5, 0.0, lay_.nx, lay_.ny + 1)};
}

double Flow::vorticity_cell(int i, int j) const {
  const int sx = lay_.sx;
  const int k = lay_.cell(i, j);
  const float* u = u_[0].data();
  const float* v = u_[1].data();
  auto corner = [&](int c) { return (v[c] - v[c - 1]) - (u[c] - u[c - sx]); };
  return 0.25 * (corner(k) + corner(k + 1) + corner(k + sx) + corner(k + sx + 1)) / h_;
}

Vec2 Flow::velocity_cell(int i, int j) const {
  const int k = lay_.cell(i, j);
  return {0.5 * (u_[0][k] + u_[0][k + 1]), 0.5 * (u_[1][k] + u_[1][k + lay_.sx])};
}

double Flow::mu0_cell(int i, int j) const {
  const int k = lay_.cell(i, j);
  return 0.25 * (mu0_[0][k] + mu0_[0][k + 1] + mu0_[1][k] + mu0_[1][k + lay_.sx]);
}

}  // namespace fishrl::cfd
