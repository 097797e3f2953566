// Diverging colour map and a tiny bitmap font for colour-bar labels.
#include "cfd/colormap.h"

#include <algorithm>
#include <cmath>

namespace fishrl::cfd {

Rgb diverging(double s) {
  s = std::clamp(std::isfinite(s) ? s : 0.0, -1.0, 1.0);
  const double cold[3] = {59, 76, 192}, warm[3] = {180, 4, 38}, white[3] = {247, 247, 247};
  const double* end = s < 0 ? cold : warm;
  const double a = std::abs(s);
  Rgb c;
  for (int i = 0; i < 3; ++i) c[i] = std::uint8_t(std::lround(white[i] + a * (end[i] - white[i])));
  return c;
}

namespace {
// 3×5 glyphs, rows top to bottom, 3 bits per row (MSB left).
int glyph(char ch, int row) {
  static const int digits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                    {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                    {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  if (ch >= '0' && ch <= '9') return digits[ch - '0'][row];
  switch (ch) {
    case '.':
      return row == 4 ? 2 : 0;
    case '-':
      return row == 2 ? 7 : 0;
    case '+':
      return (row == 1 || row == 3) ? 2 : row == 2 ? 7 : 0;
    case 'e': {
      static const int e[5] = {0, 7, 7, 4, 7};
      return e[row];
    }
    default:
      return 0;
  }
}
}  // namespace

void draw_text(std::uint8_t* img, int w, int h, int x, int y, const char* text, Rgb colour, int scale) {
  for (int c = 0; text[c]; ++c)
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col) {
        if (!((glyph(text[c], row) >> (2 - col)) & 1)) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int px = x + (c * 4 + col) * scale + dx, py = y + row * scale + dy;
            if (px < 0 || py < 0 || px >= w || py >= h) continue;
            std::uint8_t* p = img + 3 * (std::size_t(py) * w + px);
            p[0] = colour[0], p[1] = colour[1], p[2] = colour[2];
          }
      }
}

}  // namespace fishrl::cfd
