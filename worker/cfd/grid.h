// Grid layout and storage of the staggered (MAC) fields.
//
// Cells are indexed (i, j), i fastest, with `g` ghost layers on every side; interior cells are
// i in [g, g+nx), j in [g, g+ny). One layout serves every field of a level so that the same
// linear index k = j*sx + i addresses the cell centre p[k], its lower x-face u[k] (at x = i−g) and its
// lower y-face v[k] (at y = j−g), in grid units (Δx = 1). Arrays have sx = nx+2g+1 columns and
// sy = ny+2g+1 rows so that the upper boundary face and its ghosts exist for face fields.
#pragma once
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace fishrl::cfd {

/// 64-byte aligned allocator, so loops over fields start on a cache line (helps vectorisation).
template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(std::size_t n) {
    void* p = std::aligned_alloc(64, ((n * sizeof(T) + 63) / 64) * 64);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const {
    return true;
  }
};

/// A scalar field: contiguous float32 storage over a Layout (no grid metrics stored).
using Field = std::vector<float, AlignedAllocator<float>>;

/// The most threads one solver takes (FlowParams::threads, the tools' --threads).
inline constexpr int kMaxThreads = 256;

/// The threads of one solver's row loops (parallel.h; results do not depend on them, docs/cfd.md).
struct ThreadPolicy {
  int count = 1;          ///< threads per solver; 1 runs every loop on the calling thread, outside OpenMP
  long min_cells = 8192;  ///< a loop over fewer cells stays on the calling thread (a fork and join cost ~µs)
};

/// What the solvers of this process have spent on synchronisation so far: OpenMP regions entered (each a
/// fork and a join) and barriers inside them. A one-thread solver enters none. fishrl-bench threads
/// multiplies them by this machine's measured cost of each, to tell the hardware's share of a speed-up from
/// the code's.
struct ParallelCounts {
  long regions = 0;
  long barriers = 0;
};
ParallelCounts parallel_counts();

/// Index arithmetic of one grid level.
struct Layout {
  int nx = 0, ny = 0;  ///< interior cells
  int g = 0;           ///< ghost layers
  int sx = 0, sy = 0;  ///< stored columns and rows (nx+2g+1, ny+2g+1)

  Layout() = default;
  Layout(int nx_, int ny_, int g_) : nx(nx_), ny(ny_), g(g_), sx(nx_ + 2 * g_ + 1), sy(ny_ + 2 * g_ + 1) {}
  /// size() = sx·sy, the number of stored values of a field.
  std::size_t size() const { return std::size_t(sx) * std::size_t(sy); }
  /// at(i, j) = linear index of stored cell (i, j), ghosts included (interior starts at g).
  int at(int i, int j) const { return j * sx + i; }
  /// cell(i, j) = linear index of interior cell (i, j), 0-based (i in [0,nx)).
  int cell(int i, int j) const { return (j + g) * sx + (i + g); }
};

}  // namespace fishrl::cfd
