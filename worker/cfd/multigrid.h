// Geometric multigrid for the pressure Poisson equation with BDIM coefficients.
//
//   A x = b,   (A x)_I = Σ_faces L_f (x_nb − x_I)      (cell-centred, grid units)
//
// L is the face coefficient (μ0 on the finest level, so A x = ∇·(μ0 ∇x)); zero on non-periodic
// domain faces (Neumann). Stored as in WaterLily: lower-face coefficients Lx, Ly and the inverse
// diagonal iD = 1/D, D = −Σ L (iD = 0 in fully solid cells, whose residual is ignored).
// Levels halve both directions while they stay even and ≥ 4; coarse coefficients are the
// sum of the two fine faces over 2 (rediscretisation), residuals restrict by the sum of the four
// children, corrections prolong piecewise-constant. V(1,2) cycles with red–black Gauss–Seidel;
// conjugate gradients solve the coarsest level. With `krylov`, the V-cycle (and the band sweeps) is instead
// the preconditioner of flexible conjugate gradients on level 0, which leave the error spread rather than in
// a body's band (docs/cfd.md, "The solve's tolerance and its bias"). Convergence: rms(r)·s < tol and max|r|·s
// < max_ratio·tol over active cells, s a caller scale (grid-independent: no sum over cells). Row loops of
// levels with at least ThreadPolicy::min_cells cells run on the policy's threads; sums over cells are per-row
// sums added in row order, so the solution is bit-identical for every thread count (parallel.h).
#pragma once
#include <array>
#include <vector>

#include "cfd/grid.h"

namespace fishrl::cfd {

/// Outcome of one multigrid solve.
struct PoissonResult {
  int cycles = 0;     ///< V-cycles taken
  double r0_rms = 0;  ///< rms residual before the first cycle (times scale)
  double r_rms = 0;   ///< rms residual at the end (times scale)
  double r_max = 0;   ///< max |residual| at the end (times scale)
  bool converged = false;
};

/// The solver, templated on the storage type: float for the flow, double to validate the
/// algorithm below float32's round-off floor (rms(r)/rms(b) ~ 1e-3 for smooth fields on 256²).
template <class T>
class MultiLevelPoissonT {
 public:
  using Array = std::vector<T, AlignedAllocator<T>>;
  using Result = PoissonResult;
  /// Build the hierarchy on the finest layout. Lx, Ly, x, b are the caller's level-0 arrays
  /// (the flow's μ0 faces, pressure and source); they must outlive this object. threads: see ThreadPolicy.
  MultiLevelPoissonT(const Layout& fine, bool periodic_x, bool periodic_y, T* Lx, T* Ly, T* x, T* b,
                     ThreadPolicy threads = {});

  /// update(): recompute every level's diagonal and the coarse coefficients from level-0 L.
  void update();
  /// update(i0, i1, j0, j1): the same after only the level-0 faces in [i0, i1] x [j0, j1] changed (interior
  /// indices, inclusive: x-face i is the lower face of cell i); bit-identical to update(), cost of the box.
  void update(int i0, int i1, int j0, int j1);

  /// solve(tol, max_cycles, scale, min_cycles, max_ratio): at least min_cycles, then V-cycles on A x = b from
  /// the current x (warm start) until rms(r)·scale < tol and max|r|·scale < max_ratio·tol. The mean of b over
  /// active cells is removed first (all-Neumann problem). Writes rms(r)·scale after each cycle to history()
  /// (up to 64 cycles).
  Result solve(double tol, int max_cycles, double scale = 1.0, int min_cycles = 0, double max_ratio = 10);

  /// history()[c] = rms residual after cycle c (c = 0: before the first), times scale.
  const std::array<double, 65>& history() const { return history_; }
  /// levels() = number of grid levels; layout(l) = the layout of level l (0 finest).
  int levels() const { return int(levels_.size()); }
  const Layout& layout(int l) const { return levels_[l].lay; }
  int post_smooth = 2;      ///< RBGS sweeps after the coarse correction
  int pre_smooth = 1;       ///< RBGS sweeps before restriction on coarse levels
  int pre_smooth_fine = 0;  ///< RBGS sweeps before restriction on level 0 (0: start from r)
  int band_sweeps = 0;      ///< RBGS sweeps over the focus box after each V-cycle (set_focus)
  bool krylov = false;  ///< flexible conjugate gradients preconditioned by one V-cycle (and the band sweeps)

  /// set_focus(i0, i1, j0, j1): the level-0 cells [i0, i1) x [j0, j1) (interior indices) that band_sweeps
  /// relax again after each V-cycle: an immersed body's band, where the coarse levels' averaged coefficients
  /// leave the slowest error (docs/cfd.md, "Band sweeps"). An empty box turns them off.
  void set_focus(int i0, int i1, int j0, int j1);

 private:
  struct Level {
    Layout lay;
    Array own_Lx, own_Ly, own_x, own_b;  // storage on coarse levels
    Array iD, r, cg_p, cg_q, row;        // row: the smoother's two row buffers per thread
    Array kz, kd, kq;  // level 0: the Krylov solve's preconditioned residual, direction, A d
    std::vector<double> row_sum, row_sum2, row_max;  // per-row partial sums (two at once) and maxima
    std::vector<int> row_active;                     // per-row active-cell counts
    T *Lx = nullptr, *Ly = nullptr, *x = nullptr, *b = nullptr;
    int active = 0;
  };
  struct CellBox {
    int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  };
  std::vector<Level> levels_;
  CellBox focus_;
  bool px_, py_;
  ThreadPolicy threads_;
  std::array<double, 65> history_{};

  void fill_ghosts(Level& lv, T* a) const;
  void smooth(Level& lv, int sweeps);
  void smooth(Level& lv, int sweeps, const CellBox& box);
  /// r = b − A x on lv (rms, rmax of r if asked). remove_mean: first set b = b − mean on active cells and 0
  /// elsewhere, in the same pass (solve's first residual: one pass over b fewer).
  void residual(Level& lv, double* rms = nullptr, double* rmax = nullptr, bool remove_mean = false,
                T mean = 0);
  void vcycle(int l, bool assign_fine = false);
  Result solve_krylov(double tol, int max_cycles, double scale, int min_cycles, double max_ratio, double rms,
                      double rmax, Result res);
  double apply(Level& lv, T* d, T* q, double* dr);
  void coarse_solve(Level& lv);
  void restrict_to(const Level& f, Level& c);
  void prolong_add(const Level& c, Level& f, bool assign = false);
};

using MultiLevelPoisson = MultiLevelPoissonT<float>;
extern template class MultiLevelPoissonT<float>;
extern template class MultiLevelPoissonT<double>;

}  // namespace fishrl::cfd
