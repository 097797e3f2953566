// Colour maps for PNG output.
#pragma once
#include <array>
#include <cstdint>

namespace fishrl::cfd {

using Rgb = std::array<std::uint8_t, 3>;

/// diverging(s): blue (s = −1) – white (0) – red (+1), s clamped to [−1, 1] (Moreland's cool–warm
/// end points, linear through white).
Rgb diverging(double s);

/// draw_text(img, w, h, x, y, text, colour): 3×5-pixel digits, '.', '-', '+', 'e', scaled by `scale`.
void draw_text(std::uint8_t* img, int w, int h, int x, int y, const char* text, Rgb colour, int scale);

}  // namespace fishrl::cfd
