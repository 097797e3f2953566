#include "control_volume.h"

#include "cfd/kernel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fishrl::validate {

using cfd::Vec2;

ControlVolume control_volume_around(const cfd::Flow& flow, Vec2 lo, Vec2 hi) {
  const auto& prm = flow.params();
  const double h = flow.h();
  ControlVolume b;
  b.i0 = int(std::floor((lo.x - prm.origin.x) / h));
  b.i1 = int(std::ceil((hi.x - prm.origin.x) / h));
  b.j0 = int(std::floor((lo.y - prm.origin.y) / h));
  b.j1 = int(std::ceil((hi.y - prm.origin.y) / h));
  if (b.i0 < 2 || b.j0 < 2 || b.i1 > prm.nx - 2 || b.j1 > prm.ny - 2 || b.i0 >= b.i1 || b.j0 >= b.j1)
    throw std::invalid_argument(
        "control volume: the box must lie at least 2 cells inside the domain (cells " + std::to_string(b.i0) +
        ".." + std::to_string(b.i1) + " x " + std::to_string(b.j0) + ".." + std::to_string(b.j1) + ")");
  return b;
}

Vec2 cv_momentum(const cfd::Flow& flow, const ControlVolume& b) {
  const auto& L = flow.layout();
  const float* u = flow.u().data();
  const float* v = flow.v().data();
  double mx = 0, my = 0;
  for (int j = b.j0; j < b.j1; ++j)
    for (int i = b.i0; i < b.i1; ++i) {
      const int k = L.cell(i, j);
      mx += 0.5 * (double(u[k]) + u[k + 1]);
      my += 0.5 * (double(v[k]) + v[k + L.sx]);
    }
  const double a = flow.h() * flow.h();
  return {mx * a, my * a};
}

// On the MAC grid (flow.h, grid.h): u[cell(i, j)] is the x-face at the left of cell (i, j), v[cell(i, j)] the
// y-face below it, p at the centre. Each face term is taken where its variables live without averaging
// across the box's boundary more than one cell, and derivatives are central over one cell.
Vec2 cv_outflux(const cfd::Flow& flow, const ControlVolume& b) {
  const auto& L = flow.layout();
  const int sx = L.sx;
  const float* u = flow.u().data();
  const float* v = flow.v().data();
  const float* p = flow.p().data();
  const double h = flow.h(), nu = flow.params().nu;
  double fx = 0, fy = 0;
  // Vertical faces x = i h (left: i0, n = -x; right: i1, n = +x), one per row j.
  for (const auto& [i, sgn] : {std::pair{b.i0, -1.0}, std::pair{b.i1, 1.0}})
    for (int j = b.j0; j < b.j1; ++j) {
      const int k = L.cell(i, j);  // face i of row j; cells i-1 and i on either side
      const double uf = u[k];
      const double pf = 0.5 * (double(p[k - 1]) + p[k]);
      const double dudx = (double(u[k + 1]) - u[k - 1]) / (2 * h);
      // v at the face centre: the four y-faces of cells i-1 and i in row j.
      const double vf = 0.25 * (double(v[k - 1]) + v[k] + v[k - 1 + sx] + v[k + sx]);
      const double dvdx = (0.5 * (double(v[k]) + v[k + sx]) - 0.5 * (double(v[k - 1]) + v[k - 1 + sx])) / h;
      const double dudy = (double(u[k + sx]) - u[k - sx]) / (2 * h);
      fx += sgn * (uf * uf + pf - 2 * nu * dudx) * h;
      fy += sgn * (uf * vf - nu * (dudy + dvdx)) * h;
    }
  // Horizontal faces y = j h (bottom: j0, n = -y; top: j1, n = +y), one per column i.
  for (const auto& [j, sgn] : {std::pair{b.j0, -1.0}, std::pair{b.j1, 1.0}})
    for (int i = b.i0; i < b.i1; ++i) {
      const int k = L.cell(i, j);  // face j of column i; cells j-1 and j on either side
      const double vf = v[k];
      const double pf = 0.5 * (double(p[k - sx]) + p[k]);
      const double dvdy = (double(v[k + sx]) - v[k - sx]) / (2 * h);
      const double uf = 0.25 * (double(u[k - sx]) + u[k - sx + 1] + u[k] + u[k + 1]);
      const double dudy = (0.5 * (double(u[k]) + u[k + 1]) - 0.5 * (double(u[k - sx]) + u[k - sx + 1])) / h;
      const double dvdx = (double(v[k + 1]) - v[k - 1]) / (2 * h);
      fx += sgn * (vf * uf - nu * (dudy + dvdx)) * h;
      fy += sgn * (vf * vf + pf - 2 * nu * dvdy) * h;
    }
  return {fx, fy};
}

namespace {
// derivative_weights(z) = w with p'(0) = Σ w_k p(z_k) for the polynomial p through the nodes z (Lagrange).
std::vector<double> derivative_weights(const std::vector<double>& z) {
  std::vector<double> w(z.size());
  for (std::size_t k = 0; k < z.size(); ++k) {
    double den = 1, num = 0;
    for (std::size_t j = 0; j < z.size(); ++j)
      if (j != k) den *= z[k] - z[j];
    for (std::size_t l = 0; l < z.size(); ++l) {
      if (l == k) continue;
      double prod = 1;
      for (std::size_t j = 0; j < z.size(); ++j)
        if (j != k && j != l) prod *= -z[j];
      num += prod;
    }
    w[k] = num / den;
  }
  return w;
}
}  // namespace

Vec2 wall_shear_viscous_force(const cfd::Flow& flow, int part, const std::vector<double>& d, bool no_slip) {
  const cfd::Body* body = flow.body();
  if (!body || part < 0 || part >= body->num_parts() || d.empty()) return {0, 0};
  std::vector<double> z = d;
  if (no_slip) z.insert(z.begin(), 0.0);  // the node u_t(0) = 0 adds nothing to the sum
  std::vector<double> wd = derivative_weights(z);
  if (no_slip) wd.erase(wd.begin());
  const auto& prm = flow.params();
  const double h = flow.h(), t = flow.time();
  const cfd::Box bx = body->bounds_part(part, t);
  const double m = 2 * h;
  const int i0 = std::max(0, int(std::floor((bx.lo.x - m - prm.origin.x) / h)));
  const int i1 = std::min(prm.nx - 1, int(std::floor((bx.hi.x + m - prm.origin.x) / h)));
  const int j0 = std::max(0, int(std::floor((bx.lo.y - m - prm.origin.y) / h)));
  const int j1 = std::min(prm.ny - 1, int(std::floor((bx.hi.y + m - prm.origin.y) / h)));
  double fx = 0, fy = 0;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const Vec2 x = flow.cell_centre(i, j);
      const cfd::BodySample s = body->sample_part(part, x, t);
      const double dg = s.d / h;
      const double w = cfd::kern(dg);
      if (w <= 0) continue;
      const Vec2 xs{x.x - s.d * s.n.x, x.y - s.d * s.n.y};  // the nearest surface point
      const Vec2 tan{-s.n.y, s.n.x};
      double a = 0;  // ∂u_t/∂d at the wall, d in cells
      for (std::size_t k = 0; k < d.size(); ++k) {
        const Vec2 q = flow.velocity_at({xs.x + d[k] * h * s.n.x, xs.y + d[k] * h * s.n.y});
        a += wd[k] * ((q.x - s.V.x) * tan.x + (q.y - s.V.y) * tan.y);
      }
      const double tau = prm.nu * a / h;
      fx += tau * tan.x * w * h, fy += tau * tan.y * w * h;
    }
  return {fx, fy};
}

}  // namespace fishrl::validate
