// Vectorised, deterministic reductions over a row (GCC vector extensions, fixed lane order).
// Plain accumulation loops would run scalar: without -ffast-math GCC may not reorder the sum.
#pragma once
#include <cmath>
#include <cstring>

namespace fishrl::cfd {

/// 32-byte GCC vector types (4 doubles, 8 floats); compiled to AVX2 or to pairs of SSE ops.
template <class T>
struct Vec32;
template <>
struct Vec32<float> {
  typedef float type __attribute__((vector_size(32)));
};
template <>
struct Vec32<double> {
  typedef double type __attribute__((vector_size(32)));
};

/// Lane-wise sum of squares and max |a| of rows, then summed/maxed over the lanes.
template <class T>
struct SumSqMax {
  using V = typename Vec32<T>::type;
  static constexpr int W = int(32 / sizeof(T));
  V s{}, m{};
  T s_tail = 0, m_tail = 0;
  void add(const T* a, int n) {
    int i = 0;
    for (; i + W <= n; i += W) {
      V v;
      std::memcpy(&v, a + i, sizeof v);
      s += v * v;
      const V av = v < T(0) ? -v : v;
      m = av > m ? av : m;
    }
    for (; i < n; ++i) {
      s_tail += a[i] * a[i];
      m_tail = std::abs(a[i]) > m_tail ? std::abs(a[i]) : m_tail;
    }
  }
  double sum() const {
    double t = s_tail;
    for (int l = 0; l < W; ++l) t += s[l];
    return t;
  }
  double max() const {
    T t = m_tail;
    for (int l = 0; l < W; ++l) t = m[l] > t ? m[l] : t;
    return t;
  }
};

/// Sum of a[i] * b[i] over a row (lane-wise, then over the lanes).
template <class T>
struct DotSum {
  using V = typename Vec32<T>::type;
  static constexpr int W = int(32 / sizeof(T));
  V s{};
  T s_tail = 0;
  void add(const T* a, const T* b, int n) {
    int i = 0;
    for (; i + W <= n; i += W) {
      V va, vb;
      std::memcpy(&va, a + i, sizeof va);
      std::memcpy(&vb, b + i, sizeof vb);
      s += va * vb;
    }
    for (; i < n; ++i) s_tail += a[i] * b[i];
  }
  double sum() const {
    double t = s_tail;
    for (int l = 0; l < W; ++l) t += s[l];
    return t;
  }
};

/// Sum of a[i] where mask[i] != 0.
template <class T>
struct MaskedSum {
  using V = typename Vec32<T>::type;
  static constexpr int W = int(32 / sizeof(T));
  V s{};
  T s_tail = 0;
  void add(const T* a, const T* mask, int n) {
    int i = 0;
    for (; i + W <= n; i += W) {
      V v, mk;
      std::memcpy(&v, a + i, sizeof v);
      std::memcpy(&mk, mask + i, sizeof mk);
      s += mk != T(0) ? v : V{};
    }
    for (; i < n; ++i) s_tail += mask[i] != T(0) ? a[i] : T(0);
  }
  double sum() const {
    double t = s_tail;
    for (int l = 0; l < W; ++l) t += s[l];
    return t;
  }
};

/// Max of a[i] (a ≥ 0 expected); NaN inputs are reported by `bad` (a[i] > limit or NaN).
struct MaxCheck {
  using V = float __attribute__((vector_size(32)));
  using VI = int __attribute__((vector_size(32)));
  V m{};
  VI bad{};
  float m_tail = 0;
  bool bad_tail = false;
  /// add(a, n, limit): track max a[i] and whether any |b[i]| > limit or is NaN.
  void add(const float* a, const float* b, int n, float limit) {
    int i = 0;
    const V lim = V{} + limit;
    for (; i + 8 <= n; i += 8) {
      V v, w;
      std::memcpy(&v, a + i, sizeof v);
      std::memcpy(&w, b + i, sizeof w);
      m = v > m ? v : m;
      const V aw = w < 0.f ? -w : w;
      bad |= !(aw <= lim);
    }
    for (; i < n; ++i) {
      m_tail = a[i] > m_tail ? a[i] : m_tail;
      bad_tail |= !(std::abs(b[i]) <= limit);
    }
  }
  float max() const {
    float t = m_tail;
    for (int l = 0; l < 8; ++l) t = m[l] > t ? m[l] : t;
    return t;
  }
  bool any_bad() const {
    bool t = bad_tail;
    for (int l = 0; l < 8; ++l) t |= bad[l] != 0;
    return t;
  }
};

}  // namespace fishrl::cfd
