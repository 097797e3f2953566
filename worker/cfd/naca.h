// The NACA 00xx half-thickness and its slope: one formula for the solver's foils, the fish's sensors and the
// flow tools' outline.
#pragma once
#include <algorithm>
#include <cmath>

namespace fishrl::cfd {

/// y_t(s) = 5 t c (0.2969√s − 0.1260 s − 0.3516 s² + 0.2843 s³ − 0.1036 s⁴): the half-thickness at chord
/// fraction s (clamped to [0, 1]) of a foil of chord c and thickness t (a fraction of the chord), closed
/// trailing edge. Inline so that each caller keeps its own build's arithmetic (the solver contracts to FMA,
/// the fish and the tools do not): moving it behind a call would change the bits of one side or the other.
inline double naca_half_thickness(double s, double t, double chord = 1.0) {
  s = std::clamp(s, 0.0, 1.0);
  return 5 * t * chord *
         (0.2969 * std::sqrt(s) - 0.1260 * s - 0.3516 * s * s + 0.2843 * s * s * s - 0.1036 * s * s * s * s);
}

/// dy_t/dx = d/ds of y_t / c, the same for every chord; s clamped to [1e-9, 1] (the √s term is infinite at
/// the leading edge).
inline double naca_half_thickness_slope(double s, double t) {
  s = std::clamp(s, 1e-9, 1.0);
  return 5 * t *
         (0.5 * 0.2969 / std::sqrt(s) - 0.1260 - 2 * 0.3516 * s + 3 * 0.2843 * s * s -
          4 * 0.1036 * s * s * s);
}

}  // namespace fishrl::cfd
