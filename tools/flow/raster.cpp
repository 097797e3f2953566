#include "raster.h"

#include "cfd/output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace fishrl::flow {

Raster::Raster(int width, int height, Rgb bg) : w_(width), h_(height), px_(std::size_t(width) * height * 3) {
  for (std::size_t i = 0; i < px_.size(); i += 3) px_[i] = bg[0], px_[i + 1] = bg[1], px_[i + 2] = bg[2];
}

void Raster::set(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
  std::uint8_t* p = &px_[3 * (std::size_t(y) * w_ + x)];
  p[0] = c[0], p[1] = c[1], p[2] = c[2];
}

Rgb Raster::get(int x, int y) const {
  const std::uint8_t* p = &px_[3 * (std::size_t(y) * w_ + x)];
  return {p[0], p[1], p[2]};
}

void Raster::line(double x0, double y0, double x1, double y1, Rgb c, double width) {
  // Stamp a disc of the line's width every quarter pixel: simple, and round at the ends and joins.
  const double len = std::hypot(x1 - x0, y1 - y0), r = std::max(0.5, width / 2);
  const int n = std::max(1, int(std::ceil(len * 4)));
  for (int k = 0; k <= n; ++k) {
    const double x = x0 + (x1 - x0) * k / n, y = y0 + (y1 - y0) * k / n;
    for (int py = int(std::floor(y - r)); py <= int(std::ceil(y + r)); ++py)
      for (int px = int(std::floor(x - r)); px <= int(std::ceil(x + r)); ++px)
        if (std::hypot(px + 0.5 - x, py + 0.5 - y) <= r) set(px, py, c);
  }
}

void Raster::arrow(double x0, double y0, double x1, double y1, Rgb c, double width, double head) {
  line(x0, y0, x1, y1, c, width);
  const double len = std::hypot(x1 - x0, y1 - y0);
  if (len < 1e-9) return;
  const double ux = (x1 - x0) / len, uy = (y1 - y0) / len, hl = std::min(head, 0.5 * len);
  for (double s : {1.0, -1.0}) {
    // Barbs at +-25 degrees from the shaft.
    const double ca = std::cos(25 * std::numbers::pi / 180), sa = s * std::sin(25 * std::numbers::pi / 180);
    const double bx = -(ux * ca - uy * sa), by = -(ux * sa + uy * ca);
    line(x1, y1, x1 + hl * bx, y1 + hl * by, c, width);
  }
}

void Raster::text(int x, int y, const std::string& s, Rgb c, int scale) {
  cfd::draw_text(px_.data(), w_, h_, x, y, s.c_str(), c, scale);
}

bool Raster::write_png(const std::string& path) const { return cfd::write_rgb_png(path, px_.data(), w_, h_); }

}  // namespace fishrl::flow
