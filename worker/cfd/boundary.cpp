// Domain boundary conditions on the staggered velocity (2 ghost layers).
//
//   x, InflowOutflow: u = U on the inflow face and its ghosts; ∂v/∂x = 0 (mirror) at both ends; the
//                     exit face is convective (exit_bc); ghosts beyond it copy it.
//   y, FreeSlip:      v = 0 on the walls, v odd and u even about each wall (∂u/∂y = 0).
//   Periodic:         ghosts copy the opposite interior layers (face n ≡ face 0).
#include <algorithm>

#include "cfd/flow.h"

namespace fishrl::cfd {

void Flow::apply_bc(std::array<Field, 2>& q) const {
  const int G = lay_.g, nx = lay_.nx, ny = lay_.ny, sx = lay_.sx, sy = lay_.sy;
  float* u = q[0].data();
  float* v = q[1].data();
  // x-direction ends, every row.
  for (int j = 0; j < sy; ++j) {
    float* ur = u + std::size_t(j) * sx;
    float* vr = v + std::size_t(j) * sx;
    if (px_) {
      for (float* c : {ur, vr}) {
        for (int m = 1; m <= G; ++m) c[G - m] = c[G + nx - m];
        for (int i = G + nx; i < sx; ++i) c[i] = c[i - nx];
      }
    } else {
      const float U = float(prm_.inflow_u);
      for (int i = 0; i <= G; ++i) ur[i] = U;
      for (int i = G + nx + 1; i < sx; ++i) ur[i] = ur[G + nx];
      for (int m = 1; m <= G; ++m) vr[G - m] = vr[G + m - 1];
      for (int i = G + nx; i < sx; ++i) vr[i] = vr[2 * (G + nx) - 1 - i];
    }
  }
  // y-direction ends, every column.
  auto row = [&](float* a, int j) { return a + std::size_t(j) * sx; };
  if (py_) {
    for (float* a : {u, v}) {
      for (int m = 1; m <= G; ++m) std::copy(row(a, G + ny - m), row(a, G + ny - m) + sx, row(a, G - m));
      for (int j = G + ny; j < sy; ++j) std::copy(row(a, j - ny), row(a, j - ny) + sx, row(a, j));
    }
  } else {
    for (int i = 0; i < sx; ++i) {
      v[G * sx + i] = 0.f;
      v[(G + ny) * sx + i] = 0.f;
      for (int m = 1; m <= G; ++m) {
        v[(G - m) * sx + i] = -v[(G + m) * sx + i];
        u[(G - m) * sx + i] = u[(G + m - 1) * sx + i];
      }
      for (int j = G + ny + 1; j < sy; ++j) v[j * sx + i] = -v[(2 * (G + ny) - j) * sx + i];
      for (int j = G + ny; j < sy; ++j) u[j * sx + i] = u[(2 * (G + ny) - 1 - j) * sx + i];
    }
  }
}

// Convective exit u_t + U_c u_x = 0 (first-order upwind from uⁿ), then a uniform correction so the
// exit flux equals the inflow flux (global mass conservation).
void Flow::exit_bc(double dt_g) {
  const int G = lay_.g, nx = lay_.nx, ny = lay_.ny, sx = lay_.sx;
  float* u = u_[0].data();
  const float* u0 = u0_[0].data();
  const int ie = G + nx;
  double in = 0, out = 0;
  for (int j = G; j < G + ny; ++j) in += u[j * sx + G];
  const double Uc = in / ny;
  for (int j = G; j < G + ny; ++j) {
    const int k = j * sx + ie;
    u[k] = float(u0[k] - Uc * dt_g * (u0[k] - u0[k - 1]));
    out += u[k];
  }
  const float corr = float((in - out) / ny);
  for (int j = 0; j < lay_.sy; ++j) {
    float* ur = u + std::size_t(j) * sx;
    if (j >= G && j < G + ny) ur[ie] += corr;
  }
  // Ghost rows/columns beyond the exit follow the new exit value.
  apply_bc(u_);
}

}  // namespace fishrl::cfd
