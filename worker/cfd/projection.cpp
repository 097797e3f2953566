// Projection: solve ∇·(μ0 ∇p) = ∇·u*/Δt by multigrid (warm start from the last p, i.e. the
// previous stage: measured cheaper than separate predictor/corrector pressures), then
// u = u* − Δt μ0 ∇p. Grid units; Δt = w·dt with w = 1 (predictor) or ½ (corrector).
#include <algorithm>

#include "cfd/flow.h"
#include "cfd/parallel.h"

namespace fishrl::cfd {

int Flow::project(double dt_g) {
  const int sx = lay_.sx, G = lay_.g;
  const long cells = long(lay_.nx) * lay_.ny;
  const float idt = float(1.0 / dt_g);
  for_rows(threads_, 0, lay_.ny, cells, [&](int ja, int jb, int) {
    const float* __restrict u = u_[0].data();
    const float* __restrict v = u_[1].data();
    float* __restrict s = sigma_.data();
    for (int j = ja; j < jb; ++j) {
      const int k0 = lay_.cell(0, j);
      for (int k = k0; k < k0 + lay_.nx; ++k) s[k] = ((u[k + 1] - u[k]) + (v[k + sx] - v[k])) * idt;
    }
  });
  last_pois_ = pois_->solve(prm_.poisson_tol, prm_.poisson_max_cycles, dt_g, prm_.poisson_min_cycles,
                            prm_.poisson_max_ratio);
  const float dt = float(dt_g);
  const float* __restrict p = p_.data();
  for_rows(threads_, G, G + lay_.ny, 2 * cells, [&](int ja, int jb, int) {
    for (int a = 0; a < 2; ++a) {
      int i0, i1, j0, j1;
      face_range(a, 0, i0, i1);
      face_range(a, 1, j0, j1);
      const int s = a == 0 ? 1 : sx;
      float* __restrict u = u_[a].data();
      const float* __restrict m0 = mu0_[a].data();
      for (int j = std::max(j0, ja); j < std::min(j1, jb); ++j) {
        const int r = j * sx;
        for (int k = r + i0; k < r + i1; ++k) u[k] -= dt * m0[k] * (p[k] - p[k - s]);
      }
    }
  });
  apply_bc(u_);
  return last_pois_.cycles;
}

}  // namespace fishrl::cfd
