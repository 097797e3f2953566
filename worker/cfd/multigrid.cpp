// Geometric multigrid V-cycles (see multigrid.h for the scheme).
#include "cfd/multigrid.h"

#include <algorithm>
#include <cmath>

#include "cfd/parallel.h"
#include "cfd/reduce.h"

namespace fishrl::cfd {
namespace {
// The stop: rms(r)·scale < tol and max|r|·scale < max_ratio·tol.
inline bool meets(double rms, double rmax, double scale, double tol, double max_ratio) {
  return rms * scale < tol && rmax * scale < max_ratio * tol;
}
}  // namespace

template <class T>
MultiLevelPoissonT<T>::MultiLevelPoissonT(const Layout& fine, bool periodic_x, bool periodic_y, T* Lx, T* Ly,
                                          T* x, T* b, ThreadPolicy threads)
    : px_(periodic_x), py_(periodic_y), threads_(threads) {
  threads_.count = std::clamp(threads_.count, 1, kMaxThreads);
  const std::size_t nt = std::size_t(threads_.count);
  auto per_row = [&](Level& lv) {
    lv.row.assign(2 * nt * std::size_t(lv.lay.sx), T(0));  // two row buffers per thread for the smoother
    lv.row_sum.assign(std::size_t(lv.lay.ny), 0.0);
    lv.row_sum2.assign(std::size_t(lv.lay.ny), 0.0);
    lv.row_max.assign(std::size_t(lv.lay.ny), 0.0);
    lv.row_active.assign(std::size_t(lv.lay.ny + 1), 0);
  };
  Level l0;
  l0.lay = fine;
  l0.Lx = Lx, l0.Ly = Ly, l0.x = x, l0.b = b;
  l0.iD.assign(fine.size(), T(0));
  l0.r.assign(fine.size(), T(0));
  l0.kz.assign(fine.size(), T(0)), l0.kd.assign(fine.size(), T(0)), l0.kq.assign(fine.size(), T(0));
  per_row(l0);
  levels_.push_back(std::move(l0));
  int nx = fine.nx, ny = fine.ny;
  while (nx % 2 == 0 && ny % 2 == 0 && nx / 2 >= 4 && ny / 2 >= 4) {
    nx /= 2, ny /= 2;
    Level c;
    c.lay = Layout(nx, ny, 1);
    const std::size_t n = c.lay.size();
    c.own_Lx.assign(n, T(0)), c.own_Ly.assign(n, T(0)), c.own_x.assign(n, T(0)), c.own_b.assign(n, T(0));
    c.iD.assign(n, T(0)), c.r.assign(n, T(0));
    per_row(c);
    levels_.push_back(std::move(c));
  }
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    Level& c = levels_[l];
    c.Lx = c.own_Lx.data(), c.Ly = c.own_Ly.data(), c.x = c.own_x.data(), c.b = c.own_b.data();
  }
  Level& last = levels_.back();
  last.cg_p.assign(last.lay.size(), T(0));
  last.cg_q.assign(last.lay.size(), T(0));
  update();
}

// Periodic ghost columns/rows: a[i] = a[i mod n] (cell and face arrays alike, since face n ≡ face 0).
template <class T>
void MultiLevelPoissonT<T>::fill_ghosts(Level& lv, T* a) const {
  const Layout& L = lv.lay;
  if (px_) {
    for (int j = 0; j < L.sy; ++j) {
      T* row = a + std::size_t(j) * L.sx;
      for (int i = 0; i < L.g; ++i) row[i] = row[i + L.nx];
      for (int i = L.g + L.nx; i < L.sx; ++i) row[i] = row[i - L.nx];
    }
  }
  if (py_) {
    for (int j = 0; j < L.g; ++j)
      std::copy(a + std::size_t(j + L.ny) * L.sx, a + std::size_t(j + L.ny + 1) * L.sx,
                a + std::size_t(j) * L.sx);
    for (int j = L.g + L.ny; j < L.sy; ++j)
      std::copy(a + std::size_t(j - L.ny) * L.sx, a + std::size_t(j - L.ny + 1) * L.sx,
                a + std::size_t(j) * L.sx);
  }
}

template <class T>
void MultiLevelPoissonT<T>::update() {
  const Layout& L = levels_[0].lay;
  update(0, L.nx, 0, L.ny);
}

// Only what the changed faces feed: a coarse face (I, J) averages fine faces (2I, 2J..2J+1) or (2I..2I+1,
// 2J), so the box halves (floor) from level to level; a cell's diagonal reads its four faces, so the cells of
// a box of faces are the box grown by one towards the lower side. Values outside are unchanged inputs' and
// stay, so the result is the full update's to the bit.
template <class T>
void MultiLevelPoissonT<T>::update(int fi0, int fi1, int fj0, int fj1) {
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    Level& c = levels_[l];
    const Layout& L = c.lay;
    if (l > 0) fi0 /= 2, fi1 /= 2, fj0 /= 2, fj1 /= 2;
    fi0 = std::max(fi0, 0), fj0 = std::max(fj0, 0), fi1 = std::min(fi1, L.nx), fj1 = std::min(fj1, L.ny);
    if (fi1 < fi0 || fj1 < fj0) return;
    const long box_cells = long(fi1 - fi0 + 1) * (fj1 - fj0 + 1);
    if (l > 0) {
      const Level& f = levels_[l - 1];
      const Layout& F = f.lay;
      for_rows(threads_, fj0, fj1 + 1, box_cells, [&](int ja, int jb, int) {
        for (int j = ja; j < jb; ++j) {
          if (j < L.ny)
            for (int i = fi0; i <= fi1; ++i)
              c.Lx[L.cell(i, j)] = T(0.5) * (f.Lx[F.cell(2 * i, 2 * j)] + f.Lx[F.cell(2 * i, 2 * j + 1)]);
          for (int i = fi0; i < std::min(fi1 + 1, L.nx); ++i)
            c.Ly[L.cell(i, j)] = T(0.5) * (f.Ly[F.cell(2 * i, 2 * j)] + f.Ly[F.cell(2 * i + 1, 2 * j)]);
        }
      });
    }
    fill_ghosts(c, c.Lx);
    fill_ghosts(c, c.Ly);
    // Periodic ghosts tie the first cells to the last: a box at one side changes the other's diagonal too.
    const int ci0 = px_ ? 0 : std::max(fi0 - 1, 0), ci1 = px_ ? L.nx : std::min(fi1 + 1, L.nx);
    const int cj0 = py_ ? 0 : std::max(fj0 - 1, 0), cj1 = py_ ? L.ny : std::min(fj1 + 1, L.ny);
    for_rows(threads_, cj0, cj1, long(ci1 - ci0) * (cj1 - cj0), [&](int ja, int jb, int) {
      for (int j = ja; j < jb; ++j) {
        int n = 0;
        for (int i = ci0; i < ci1; ++i) {
          const int k = L.cell(i, j);
          const T D = -((c.Lx[k] + c.Lx[k + 1]) + (c.Ly[k] + c.Ly[k + L.sx]));
          const bool on = D < -T(1e-5);
          c.iD[k] = on ? T(1) / D : T(0);
        }
        for (int i = 0; i < L.nx; ++i) n += c.iD[L.cell(i, j)] != T(0);
        c.row_active[j] = n;
      }
    });
    c.active = 0;
    for (int j = 0; j < L.ny; ++j) c.active += c.row_active[j];
  }
}

// Red–black Gauss–Seidel: x_k = iD_k (b_k − Σ L x_nb) on one colour, then the other. A row is
// computed whole into a buffer (vectorised) and only its cells of the colour are stored.
//
// The chequerboard is reflected about the centre line: cell (i, j) is red when i + min(j, ny − 1 − j) is
// even. A plain chequerboard on an even number of rows maps red onto black under the mirror
// j ↔ ny − 1 − j, so red-first sweeps would smooth the two halves of a mirror-symmetric problem
// differently and leave an asymmetric error of the size of the residual in every projection (≈ 1e-4 U
// at the flow's tolerance: a seed for lateral forces and shedding). With the reflected colouring the two
// centre rows a = ny/2 − 1 and b = ny/2 carry the same pattern, so each colour has vertical pairs
// (a, b) of neighbours, which are relaxed together, symmetrically in a and b:
//   finest level: the pair's 2 x 2 system D_a x_a + c x_b = r_a, c x_a + D_b x_b = r_b (c the face
//     between, r the rest of each equation with the current neighbours) solved exactly,
//     x_a = iD_a (r_a − c iD_b r_b) / (1 − c² iD_a iD_b), and a ↔ b;
//   coarse levels: both from the old values (a Jacobi pair).
// Measured on 576 x 288 (double, no body), factors of the first V-cycles: plain chequerboard 0.114,
// 0.042, 0.093, 0.093 (≈ 0.11 later); this 0.114, 0.043, 0.095, 0.098 (≈ 0.16 later); a Jacobi pair on
// every level 0.116, 0.049, 0.113, 0.154; the exact pair on every level 0.114, 0.047, 0.133, 0.200. Sums
// are grouped in mirror pairs, (x-faces) + (y-faces), so a mirrored field gives the mirrored result to
// the last bit. The other rows of one colour are independent, so their order does not matter.
template <class T>
void MultiLevelPoissonT<T>::smooth(Level& lv, int sweeps) {
  smooth(lv, sweeps, CellBox{0, lv.lay.nx, 0, lv.lay.ny});
}

// The same sweeps over the cells of a box only (rows [j0, j1), columns [i0, i1)); the box must hold both rows
// of the centre pair or neither (set_focus makes it so).
template <class T>
void MultiLevelPoissonT<T>::smooth(Level& lv, int sweeps, const CellBox& box) {
  const Layout& L = lv.lay;
  const int sx = L.sx, ny = L.ny, bi0 = box.i0, bi1 = box.i1;
  T* __restrict x = lv.x;
  const T* __restrict b = lv.b;
  const T* __restrict Lx = lv.Lx;
  const T* __restrict Ly = lv.Ly;
  const T* __restrict iD = lv.iD.data();
  // First row of the reflected upper half (an odd ny needs none: its chequerboard is mirror-symmetric).
  const bool split = ny % 2 == 0;
  const int jc = split ? ny / 2 : ny;
  const bool exact_pair = &lv == &levels_.front();
  auto compute = [&](int j, T* __restrict out) {
    const int k0 = L.cell(0, j);
    for (int i = bi0; i < bi1; ++i) {
      const int k = k0 + i;
      const T off = (Lx[k] * x[k - 1] + Lx[k + 1] * x[k + 1]) + (Ly[k] * x[k - sx] + Ly[k + sx] * x[k + sx]);
      out[i] = iD[k] * (b[k] - off);
    }
  };
  auto compute_pair = [&](T* __restrict out0, T* __restrict out1) {
    const int ka0 = L.cell(0, jc - 1), kb0 = ka0 + sx;
    for (int i = bi0; i < bi1; ++i) {
      const int ka = ka0 + i, kb = kb0 + i;
      const T c = Ly[kb];
      const T ra = b[ka] - ((Lx[ka] * x[ka - 1] + Lx[ka + 1] * x[ka + 1]) + Ly[ka] * x[ka - sx]);
      const T rb = b[kb] - ((Lx[kb] * x[kb - 1] + Lx[kb + 1] * x[kb + 1]) + Ly[kb + sx] * x[kb + sx]);
      const T ia = iD[ka], ib = iD[kb];
      if (exact_pair) {
        // q = c² / (D_a D_b) ≤ 1, → 1 only for a pair cut off from every other cell: then Jacobi.
        const T q = (c * c) * (ia * ib);
        const bool ok = q < T(0.999);
        const T inv = ok ? T(1) / (T(1) - q) : T(1);
        out0[i] = ok ? ia * (ra - (c * ib) * rb) * inv : ia * (ra - c * x[kb]);
        out1[i] = ok ? ib * (rb - (c * ia) * ra) * inv : ib * (rb - c * x[ka]);
      } else {
        out0[i] = ia * (ra - c * x[kb]);
        out1[i] = ib * (rb - c * x[ka]);
      }
    }
  };
  auto store = [&](int j, int colour, const T* __restrict in) {
    const int k0 = L.cell(0, j);
    const int first = (j + (j >= jc) + colour) & 1;
    for (int i = bi0; i < bi1; ++i) x[k0 + i] = ((i & 1) == first) ? in[i] : x[k0 + i];
    if (px_) {  // periodic ghost columns of this row
      const int nx = L.nx;
      T* r = x + (j + L.g) * sx;
      for (int g = 0; g < L.g; ++g) r[g] = r[g + nx];
      for (int g = L.g + nx; g < sx; ++g) r[g] = r[g - nx];
    }
  };
  // relax(ja, jb, colour, t): the cells of one colour in rows [ja, jb), the centre pair (jc − 1, jc)
  // together; t picks the thread's row buffers.
  auto relax = [&](int ja, int jb, int colour, int t) {
    T* __restrict tmp0 = lv.row.data() + 2 * std::size_t(t) * sx;
    T* __restrict tmp1 = tmp0 + sx;
    for (int j = ja; j < jb; ++j) {
      if (split && j + 1 == jc) {
        compute_pair(tmp0, tmp1);
        store(j, colour, tmp0);
        store(j + 1, colour, tmp1);
        ++j;
      } else {
        compute(j, tmp0);
        store(j, colour, tmp0);
      }
    }
  };
  // The rows of one colour are independent: a cell of the colour reads only cells of the other colour
  // (and the pair its partner, relaxed by the same thread), so any split of the rows gives the same
  // values. A thread takes whole units (a row, or the centre pair), at least two. A row's store rewrites
  // its other-colour cells with their own values (a vector blend) and the rows beside it read them, so a
  // thread's last unit waits until every thread's other units are done (phase 2): no row is then read while
  // another thread writes it.
  // Units of the box's rows: row u of the box is box.j0 + u, past the centre pair one more.
  const bool has_pair = split && box.j0 <= jc - 1 && box.j1 >= jc + 1;
  const int units = (box.j1 - box.j0) - (has_pair ? 1 : 0);
  auto unit_row = [&](int u) { return box.j0 + u + (has_pair && box.j0 + u >= jc ? 1 : 0); };
  const int team = team_size(threads_, units, long(bi1 - bi0) * (box.j1 - box.j0), 2);
  if (team <= 1) {
    for (int s = 0; s < sweeps; ++s)
      for (int colour = 0; colour < 2; ++colour) {
        fill_ghosts(lv, x);  // periodic ghost rows hold the old values across the wrap (a Jacobi pair)
        run_body(relax, box.j0, box.j1, colour, 0);
      }
    return;
  }
  count_region();
  count_barriers(long(sweeps) * 2 * (px_ || py_ ? 3 : 2));  // two a colour pass, and the single's own
#pragma omp parallel num_threads(team)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const int ua = int(long(units) * t / nt), ub = int(long(units) * (t + 1) / nt);
    const int ra = unit_row(ua), rl = unit_row(ub - 1), rb = unit_row(ub);
    for (int s = 0; s < sweeps; ++s)
      for (int colour = 0; colour < 2; ++colour) {
        if (px_ || py_) {
#pragma omp single
          fill_ghosts(lv, x);
        }
        run_body(relax, ra, rl, colour, t);  // phase 1: all but the last unit
#pragma omp barrier
        run_body(relax, rl, rb, colour, t);  // phase 2: the last unit
#pragma omp barrier
      }
  }
}

// r = b − A x (0 in solid cells); optionally its rms over active cells and max |r| (per-row partials,
// rows added in order).
template <class T>
void MultiLevelPoissonT<T>::residual(Level& lv, double* rms, double* rmax, bool remove_mean, T mean) {
  const Layout& L = lv.lay;
  const int sx = L.sx;
  fill_ghosts(lv, lv.x);
  const T* __restrict x = lv.x;
  T* __restrict b = lv.b;
  const T* __restrict Lx = lv.Lx;
  const T* __restrict Ly = lv.Ly;
  const T* __restrict iD = lv.iD.data();
  T* __restrict r = lv.r.data();
  const int nx = L.nx, ny = L.ny;
  const bool want = rms || rmax;
  for_rows(threads_, 0, ny, long(nx) * ny, [&](int ja, int jb, int) {
    for (int j = ja; j < jb; ++j) {
      const int k0 = L.cell(0, j);
      if (remove_mean)
        for (int k = k0; k < k0 + nx; ++k) b[k] = (b[k] - mean) * T(iD[k] != T(0));  // a select stayed scalar
      for (int k = k0; k < k0 + nx; ++k) {
        const T sum = (Lx[k] + Lx[k + 1]) + (Ly[k] + Ly[k + sx]);
        const T Ax = (Lx[k] * x[k - 1] + Lx[k + 1] * x[k + 1]) +
                     (Ly[k] * x[k - sx] + Ly[k + sx] * x[k + sx]) - sum * x[k];
        const T res = b[k] - Ax;
        r[k] = res * T(iD[k] != T(0));
      }
      if (!want) continue;
      SumSqMax<T> acc;
      acc.add(r + k0, nx);
      lv.row_sum[j] = acc.sum();
      lv.row_max[j] = acc.max();
    }
  });
  if (!want) return;
  const double s2 = row_sum(lv.row_sum.data(), ny);
  double m = 0;
  for (int j = 0; j < ny; ++j) m = lv.row_max[j] > m ? lv.row_max[j] : m;
  if (rms) *rms = lv.active > 0 ? std::sqrt(s2 / lv.active) : 0.0;
  if (rmax) *rmax = m;
}

template <class T>
void MultiLevelPoissonT<T>::restrict_to(const Level& f, Level& c) {
  const Layout &F = f.lay, &C = c.lay;
  for_rows(threads_, 0, C.ny, long(F.nx) * F.ny, [&](int ja, int jb, int) {
    for (int j = ja; j < jb; ++j) {
      const T* __restrict r0 = f.r.data() + F.cell(0, 2 * j);
      const T* __restrict r1 = r0 + F.sx;
      T* __restrict bc = c.b + C.cell(0, j);
      T* __restrict xc = c.x + C.cell(0, j);
      for (int i = 0; i < C.nx; ++i) {
        bc[i] = (r0[2 * i] + r0[2 * i + 1]) + (r1[2 * i] + r1[2 * i + 1]);
        xc[i] = T(0);
      }
    }
  });
}

// assign: f.x = the prolonged correction instead of f.x += it (the Krylov preconditioner's z starts from 0,
// and 0 + e is e to the bit, so this only saves the pass that zeroes z).
template <class T>
void MultiLevelPoissonT<T>::prolong_add(const Level& c, Level& f, bool assign) {
  const Layout &F = f.lay, &C = c.lay;
  for_rows(threads_, 0, F.ny, long(F.nx) * F.ny, [&](int ja, int jb, int) {
    for (int j = ja; j < jb; ++j) {
      // Fine cells 2i and 2i+1 take coarse cell i (F.nx = 2 C.nx); restrict-qualified and written per coarse
      // cell so that GCC vectorises it (xf[i] += xc[i / 2] stayed scalar: 10 % of a moving-body step).
      const T* __restrict xc = c.x + C.cell(0, j / 2);
      T* __restrict xf = f.x + F.cell(0, j);
      for (int i = 0; i < C.nx; ++i) {  // GCC unswitches the loop on assign
        const T e = xc[i];
        xf[2 * i] = assign ? e : xf[2 * i] + e;
        xf[2 * i + 1] = assign ? e : xf[2 * i + 1] + e;
      }
    }
  });
}

// Conjugate gradients on the (small) coarsest level, from x = 0, mean-free source, until |r| < 1e-3 |r0|.
// The V-cycle's factor (~0.1) does not need more: on 288 x 144 and 576 x 288 with an immersed disc the
// residual history of 8 cycles is the same to 3 digits for |r| < 1e-7 |r0| (67-73 CG iterations per call,
// float round-off stops it short of that), 1e-4 (43), 1e-3 (36) and 1e-2 (27); 1e-3 keeps a factor 10 in
// hand. The coarse solve was 7 % of a 48-cell fish episode's CPU and ~2 % at 96 cells with the old bound.
template <class T>
void MultiLevelPoissonT<T>::coarse_solve(Level& lv) {
  const Layout& L = lv.lay;
  const int sx = L.sx;
  T* x = lv.x;
  T* r = lv.r.data();
  T* p = lv.cg_p.data();
  T* q = lv.cg_q.data();
  double mean = 0;
  for (int j = 0; j < L.ny; ++j)
    for (int i = 0; i < L.nx; ++i) {
      const int k = L.cell(i, j);
      x[k] = T(0);
      if (lv.iD[k] != T(0)) mean += lv.b[k];
    }
  mean = lv.active > 0 ? mean / lv.active : 0;
  double rr = 0;
  for (int j = 0; j < L.ny; ++j)
    for (int i = 0; i < L.nx; ++i) {
      const int k = L.cell(i, j);
      r[k] = lv.iD[k] != T(0) ? T(lv.b[k] - mean) : T(0);
      p[k] = r[k];
      rr += double(r[k]) * r[k];
    }
  const double rr0 = rr;
  if (rr0 == 0) return;
  const int maxit = std::max(20, 2 * lv.active);
  for (int it = 0; it < maxit && rr > 1e-6 * rr0; ++it) {  // rr = |r|^2
    fill_ghosts(lv, p);
    double pq = 0;
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        const int k = L.cell(i, j);
        const T* Lx = lv.Lx;
        const T* Ly = lv.Ly;
        const T sum = (Lx[k] + Lx[k + 1]) + (Ly[k] + Ly[k + sx]);
        const T Ap = (Lx[k] * p[k - 1] + Lx[k + 1] * p[k + 1]) +
                     (Ly[k] * p[k - sx] + Ly[k + sx] * p[k + sx]) - sum * p[k];
        q[k] = lv.iD[k] != T(0) ? Ap : T(0);
        pq += double(p[k]) * q[k];
      }
    if (pq == 0) break;
    const double alpha = rr / pq;
    double rr_new = 0;
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        const int k = L.cell(i, j);
        x[k] += T(alpha * p[k]);
        r[k] -= T(alpha * q[k]);
        rr_new += double(r[k]) * r[k];
      }
    const double beta = rr_new / rr;
    rr = rr_new;
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        const int k = L.cell(i, j);
        p[k] = T(r[k] + beta * p[k]);
      }
  }
}

template <class T>
void MultiLevelPoissonT<T>::vcycle(int l, bool assign_fine) {
  Level& f = levels_[l];
  Level& c = levels_[l + 1];
  restrict_to(f, c);
  if (l + 2 == int(levels_.size())) {
    coarse_solve(c);
  } else {
    smooth(c, pre_smooth);
    residual(c);
    vcycle(l + 1);
  }
  prolong_add(c, f, l == 0 && assign_fine);
  smooth(f, post_smooth);
}

template <class T>
PoissonResult MultiLevelPoissonT<T>::solve(double tol, int max_cycles, double scale, int min_cycles,
                                           double max_ratio) {
  Level& l0 = levels_[0];
  const Layout& L = l0.lay;
  // Remove the mean source over active cells: the all-Neumann problem needs Σ b = 0 (per-row sums, rows
  // added in order).
  const long cells = long(L.nx) * L.ny;
  for_rows(threads_, 0, L.ny, cells, [&](int ja, int jb, int) {
    for (int j = ja; j < jb; ++j) {
      MaskedSum<T> total;
      total.add(l0.b + L.cell(0, j), l0.iD.data() + L.cell(0, j), L.nx);
      l0.row_sum[j] = total.sum();
    }
  });
  const double mean = l0.active > 0 ? row_sum(l0.row_sum.data(), L.ny) / l0.active : 0;
  Result res;
  double rms, rmax;
  residual(l0, &rms, &rmax, true, T(mean));  // b −= mean on active cells, row by row while it is in cache
  res.r0_rms = rms * scale;
  history_[0] = res.r0_rms;
  auto done = [&] { return meets(rms, rmax, scale, tol, max_ratio); };
  if (krylov && levels_.size() > 1)
    return solve_krylov(tol, max_cycles, scale, min_cycles, max_ratio, rms, rmax, res);
  while ((res.cycles < min_cycles || !done()) && res.cycles < max_cycles && levels_.size() > 1) {
    if (pre_smooth_fine > 0) {
      smooth(l0, pre_smooth_fine);
      residual(l0);
    }
    vcycle(0);
    if (band_sweeps > 0 && focus_.i1 > focus_.i0 && focus_.j1 > focus_.j0) smooth(l0, band_sweeps, focus_);
    residual(l0, &rms, &rmax);
    ++res.cycles;
    if (res.cycles < int(history_.size())) history_[res.cycles] = rms * scale;
    if (!std::isfinite(rms)) break;
  }
  res.r_rms = rms * scale;
  res.r_max = rmax * scale;
  res.converged = done();
  return res;
}

// q = A d on active cells (0 elsewhere), the residual's arithmetic; returns d·q, and d·r in *dr.
template <class T>
double MultiLevelPoissonT<T>::apply(Level& lv, T* d, T* q, double* dr) {
  const Layout& L = lv.lay;
  const int sx = L.sx, nx = L.nx, ny = L.ny;
  fill_ghosts(lv, d);
  const T* __restrict Lx = lv.Lx;
  const T* __restrict Ly = lv.Ly;
  const T* __restrict iD = lv.iD.data();
  const T* __restrict r = lv.r.data();
  for_rows(threads_, 0, ny, long(nx) * ny, [&](int ja, int jb, int) {
    for (int j = ja; j < jb; ++j) {
      const int k0 = L.cell(0, j);
      for (int k = k0; k < k0 + nx; ++k) {  // the residual's arithmetic, so the two agree to the bit
        const T sum = (Lx[k] + Lx[k + 1]) + (Ly[k] + Ly[k + sx]);
        const T Ad = (Lx[k] * d[k - 1] + Lx[k + 1] * d[k + 1]) +
                     (Ly[k] * d[k - sx] + Ly[k + sx] * d[k + sx]) - sum * d[k];
        q[k] = Ad * T(iD[k] != T(0));
      }
      DotSum<T> dq, dr_;
      dq.add(d + k0, q + k0, nx);
      dr_.add(d + k0, r + k0, nx);
      lv.row_sum[j] = dq.sum();
      lv.row_sum2[j] = dr_.sum();
    }
  });
  *dr = row_sum(lv.row_sum2.data(), ny);
  return row_sum(lv.row_sum.data(), ny);
}

// Flexible conjugate gradients (one direction kept: d = z − (z·q_prev / d_prev·q_prev) d_prev), z = M r one
// V-cycle on A z = r from z = 0 followed by the band sweeps. M is linear but not symmetric (V(0,2) cycles),
// which the flexible form tolerates. r is updated recursively; a solve ends only when the residual
// recomputed from x meets the bounds.
template <class T>
PoissonResult MultiLevelPoissonT<T>::solve_krylov(double tol, int max_cycles, double scale, int min_cycles,
                                                  double max_ratio, double rms, double rmax, Result res) {
  Level& l0 = levels_[0];
  const Layout& L = l0.lay;
  const long cells = long(L.nx) * L.ny;
  T* __restrict z = l0.kz.data();
  T* __restrict d = l0.kd.data();
  T* __restrict q = l0.kq.data();
  const T* __restrict iD = l0.iD.data();
  auto done = [&] { return meets(rms, rmax, scale, tol, max_ratio); };
  double dq_prev = 0;
  int since_restart = 0;
  while ((res.cycles < min_cycles || !done()) && res.cycles < max_cycles) {
    T* const x_keep = l0.x;
    T* const b_keep = l0.b;
    l0.x = z, l0.b = l0.r.data();  // the V-cycle reads r as level 0's residual and right-hand side
    vcycle(0, true);               // z = the prolonged correction: no pass to zero it first
    if (band_sweeps > 0 && focus_.i1 > focus_.i0 && focus_.j1 > focus_.j0) smooth(l0, band_sweeps, focus_);
    l0.x = x_keep, l0.b = b_keep;
    // z·q_prev for the direction, and z's mean over active cells: A ignores a constant, so a constant in d
    // would only move x's level, step after step, until float cannot resolve its gradient.
    for_rows(threads_, 0, L.ny, cells, [&](int ja, int jb, int) {
      for (int j = ja; j < jb; ++j) {
        DotSum<T> zq;
        MaskedSum<T> zs;
        zq.add(z + L.cell(0, j), q + L.cell(0, j), L.nx);
        zs.add(z + L.cell(0, j), iD + L.cell(0, j), L.nx);
        l0.row_sum[j] = zq.sum();
        l0.row_sum2[j] = zs.sum();
      }
    });
    const double zq = row_sum(l0.row_sum.data(), L.ny);
    const T zmean = T(l0.active > 0 ? row_sum(l0.row_sum2.data(), L.ny) / l0.active : 0.0);
    const T tb = T(since_restart > 0 && dq_prev != 0 ? -zq / dq_prev : 0.0);
    for_rows(threads_, 0, L.ny, cells, [&](int ja, int jb, int) {
      for (int j = ja; j < jb; ++j)
        for (int k = L.cell(0, j); k < L.cell(0, j) + L.nx; ++k)
          d[k] = ((z[k] - zmean) + tb * d[k]) * T(iD[k] != T(0));
    });
    double dr = 0;
    const double dq = apply(l0, d, q, &dr);
    if (!(dq < 0)) break;  // A is negative definite on active cells: no descent left (round-off)
    const T alpha = T(dr / dq);
    T* __restrict x = l0.x;
    T* __restrict r = l0.r.data();
    for_rows(threads_, 0, L.ny, cells, [&](int ja, int jb, int) {
      for (int j = ja; j < jb; ++j) {
        const int k0 = L.cell(0, j);
        for (int k = k0; k < k0 + L.nx; ++k) {
          x[k] += alpha * d[k];
          r[k] -= alpha * q[k];
        }
        SumSqMax<T> acc;
        acc.add(r + k0, L.nx);
        l0.row_sum[j] = acc.sum();
        l0.row_max[j] = acc.max();
      }
    });
    const double s2 = row_sum(l0.row_sum.data(), L.ny);
    rmax = 0;
    for (int j = 0; j < L.ny; ++j) rmax = l0.row_max[j] > rmax ? l0.row_max[j] : rmax;
    rms = l0.active > 0 ? std::sqrt(s2 / l0.active) : 0.0;
    dq_prev = dq;
    ++since_restart;
    ++res.cycles;
    if (res.cycles < int(history_.size())) history_[res.cycles] = rms * scale;
    if (!std::isfinite(rms)) break;
    if (done()) {  // confirm on the true residual; restart from it if the recursion drifted
      residual(l0, &rms, &rmax);
      since_restart = 0;
    }
  }
  res.r_rms = rms * scale;
  res.r_max = rmax * scale;
  res.converged = done();
  return res;
}

template <class T>
void MultiLevelPoissonT<T>::set_focus(int i0, int i1, int j0, int j1) {
  const Layout& L = levels_[0].lay;
  CellBox b{std::max(i0, 0), std::min(i1, L.nx), std::max(j0, 0), std::min(j1, L.ny)};
  if (b.i1 <= b.i0 || b.j1 <= b.j0) {
    focus_ = {};
    return;
  }
  // A box within two rows of mirror-symmetric is made symmetric, so that a symmetric body's flow stays so.
  if (std::abs(b.j0 - (L.ny - b.j1)) <= 2) b.j0 = std::min(b.j0, L.ny - b.j1), b.j1 = L.ny - b.j0;
  // Both rows of the smoother's centre pair or neither.
  const int jc = L.ny / 2;
  if (L.ny % 2 == 0) {
    if (b.j0 == jc) b.j0 = jc - 1;
    if (b.j1 == jc) b.j1 = jc + 1;
  }
  focus_ = b;
}

template class MultiLevelPoissonT<float>;
template class MultiLevelPoissonT<double>;

}  // namespace fishrl::cfd
