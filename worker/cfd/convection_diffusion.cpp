// Convection–diffusion right-hand side in conservative flux form (the BDIM blend is in blend.cpp).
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

}  // namespace fishrl::cfd
