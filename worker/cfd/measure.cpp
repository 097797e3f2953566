// Body measurement: μ0, μ1·n and V on the velocity faces near the body (Maertens & Weymouth 2015).
//
// For every face within (2 + ε) cells of a part's bounding box: d, n, V = the part's sample at the
// face; the union keeps the smallest d. Then μ0 = kern0(d/ε), μ1_aj = ε kern1(d/ε) n_j, V_a = V·e_a.
// Faces touched last time are reset to fluid (μ0 = 1, μ1 = 0, V = 0) first, so the cost follows
// the body, not the domain. The distance scratch reuses the f arrays (free between steps). Rows of the
// box are measured in parallel (parallel.h): each face's value depends on that face alone.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cfd/flow.h"
#include "cfd/kernel.h"
#include "cfd/parallel.h"

namespace fishrl::cfd {

Vec2 Flow::face_pos(int a, int i, int j) const {
  const int G = lay_.g;
  return a == 0 ? Vec2{prm_.origin.x + (i - G) * h_, prm_.origin.y + (j - G + 0.5) * h_}
                : Vec2{prm_.origin.x + (i - G + 0.5) * h_, prm_.origin.y + (j - G) * h_};
}

void Flow::measure(double t) {
  const int sx = lay_.sx;
  const int G = lay_.g;
  struct Faces {
    int i0, i1, j0, j1;  // half-open
  };
  // The interior faces of component a inside the index box [bi0, bi1] x [bj0, bj1].
  auto interior_faces = [&](int a, int bi0, int bi1, int bj0, int bj1) {
    Faces f;
    face_range(a, 0, f.i0, f.i1);
    face_range(a, 1, f.j0, f.j1);
    f.i0 = std::max(f.i0, bi0), f.i1 = std::min(f.i1, bi1 + 1);
    f.j0 = std::max(f.j0, bj0), f.j1 = std::min(f.j1, bj1 + 1);
    return f;
  };
  // 1. Reset the previous band to fluid.
  const long band_faces = 2L * (band_i1_ - band_i0_ + 1) * (band_j1_ - band_j0_ + 1);
  for_rows(threads_, band_j0_, band_j1_ + 1, band_faces, [&](int ja, int jb, int) {
    for (int a = 0; a < 2; ++a) {
      const auto [i0, i1, j0, j1] = interior_faces(a, band_i0_, band_i1_, band_j0_, band_j1_);
      for (int j = std::max(j0, ja); j < std::min(j1, jb); ++j)
        for (int k = j * sx + i0; k < j * sx + i1; ++k) {
          mu0_[a][k] = 1.f, V_[a][k] = 0.f, mu1_[a][0][k] = 0.f, mu1_[a][1][k] = 0.f;
        }
    }
  });
  band_i0_ = 0, band_i1_ = -1, band_j0_ = 0, band_j1_ = -1;
  if (!body_) return;
  const double eps = prm_.eps;
  const double margin = (2 + eps) * h_;
  // 2. Index boxes of the parts, and their union.
  auto to_index = [&](double x, double o) { return int(std::floor((x - o) / h_)) + G; };
  const int nparts = body_->num_parts();
  int ui0 = lay_.sx, ui1 = -1, uj0 = lay_.sy, uj1 = -1;
  struct IBox {
    int i0, i1, j0, j1;
  };
  IBox boxes[64];
  const int nb = std::min(nparts, 64);
  for (int k = 0; k < nb; ++k) {
    const Box b = body_->bounds_part(k, t);
    IBox ib{std::max(1, to_index(b.lo.x - margin, prm_.origin.x)),
            std::min(lay_.sx - 2, to_index(b.hi.x + margin, prm_.origin.x) + 1),
            std::max(1, to_index(b.lo.y - margin, prm_.origin.y)),
            std::min(lay_.sy - 2, to_index(b.hi.y + margin, prm_.origin.y) + 1)};
    boxes[k] = ib;
    ui0 = std::min(ui0, ib.i0), ui1 = std::max(ui1, ib.i1), uj0 = std::min(uj0, ib.j0),
    uj1 = std::max(uj1, ib.j1);
  }
  const bool any = ui1 >= ui0 && uj1 >= uj0;
  // The projection's band sweeps (MultiLevelPoisson::set_focus): the cells beside these faces and one more.
  if (pois_) pois_->set_focus(ui0 - G - 2, ui1 - G + 2, uj0 - G - 2, uj1 - G + 2);
  if (!any) return;
  band_i0_ = ui0, band_i1_ = ui1, band_j0_ = uj0, band_j1_ = uj1;
  // 3. Row by row of the union box (rows are independent; their costs differ, so they are dealt out one at
  // a time): first the distance scratch, then every part on its faces in this row, in part order, the
  // nearest winning (a tie keeps the lower part). The scratch is filled on interior faces only:
  // conv_diff overwrites exactly those before the blend reads f, while the wall and inlet faces keep
  // f = 0, and the blend's dn f stencil reads them at the first interior faces. (Filling the whole box put
  // inf there once a body came within 3 + eps cells of a wall: 0 * inf = NaN in one step, found as TPPO's
  // "flow: non-finite" slide into the bottom wall.) A face that the part's frame box puts beyond the margin
  // is not sampled (Body::farther_than): the shape's distance is most of the measurement's cost.
  const float inf = std::numeric_limits<float>::infinity();
  const double skip_r = margin;
  body_->prepare(t);
  const long work = 2L * (ui1 - ui0 + 1) * (uj1 - uj0 + 1) * kSampleWork;
  for_each_row(threads_, uj0, uj1 + 1, work, [&](int j, int) {
    for (int a = 0; a < 2; ++a) {
      const auto [i0, i1, j0, j1] = interior_faces(a, ui0, ui1, uj0, uj1);
      if (j >= j0 && j < j1 && i0 < i1)
        std::fill(f_[a].data() + j * sx + i0, f_[a].data() + j * sx + i1, inf);
    }
    for (int part = 0; part < nparts; ++part) {
      const IBox ib = part < 64 ? boxes[part] : IBox{ui0, ui1, uj0, uj1};
      for (int a = 0; a < 2; ++a) {
        const auto [i0, i1, j0, j1] = interior_faces(a, ib.i0, ib.i1, ib.j0, ib.j1);
        if (j < j0 || j >= j1) continue;
        float* dbest = f_[a].data();
        for (int i = i0; i < i1; ++i) {
          const int k = j * sx + i;
          const Vec2 x = face_pos(a, i, j);
          // Beyond ε + 2 cells of the surface μ0 = 1 and μ1 = 0 there and at every face the blend's ∂n f
          // stencil reads from a face within ε, so the reset's fluid values do (f = u* − V must carry the
          // body's V one face beyond the band: Flow.BodyMovingWithTheStreamLeavesItUniform fails at ε).
          if (body_->farther_than(part, x, t, skip_r)) continue;
          const BodySample s = body_->sample_part(part, x, t);
          const double dg = s.d / h_;
          if (!(dg < dbest[k])) continue;
          dbest[k] = float(dg);
          mu0_[a][k] = float(mu0(dg, eps));
          const double m1 = mu1(dg, eps);
          mu1_[a][0][k] = float(m1 * s.n.x);
          mu1_[a][1][k] = float(m1 * s.n.y);
          V_[a][k] = float(a == 0 ? s.V.x : s.V.y);
        }
      }
    }
  });
}

void Flow::remeasure() {
  measure(t_);
  pois_->update();
}

}  // namespace fishrl::cfd
