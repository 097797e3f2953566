#include "vorticity_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "raster.h"

namespace fishrl::flow {
namespace {

constexpr Rgb kBody{150, 150, 150}, kOutline{0, 0, 0}, kHigh{230, 20, 20}, kLow{20, 60, 230};

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

ImageStyle resolve_style(ImageStyle s, const std::vector<FlowFrame>& frames, const FishShape& shape) {
  if (s.vorticity_range <= 0) {
    std::vector<double> a;
    for (const auto& f : frames)
      for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
          const double w = f.vorticity[std::size_t(j) * f.nx + i];
          const fish::P2 x{f.origin.x + (i + 0.5) * f.h, f.origin.y + (j + 0.5) * f.h};
          if (std::isfinite(w) && !shape.inside(f.q, x)) a.push_back(std::abs(w));
        }
    if (!a.empty()) {
      const std::size_t k = std::min(a.size() - 1, std::size_t(0.99 * double(a.size())));
      std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(k), a.end());
      s.vorticity_range = a[k];
    }
    if (!(s.vorticity_range > 0)) s.vorticity_range = 1;
  }
  double m = 0;
  for (const auto& f : frames)
    for (const auto& a : f.arrows)
      if (std::isfinite(a.cp)) m = std::max(m, std::abs(a.cp));
  if (s.arrow_scale <= 0) s.arrow_scale = m > 0 ? (1.0 / 6) / m : 0.1;
  // Legend arrow: the largest of 1, 2, 5 x 10^k not above the largest |C_p|, so it is as long as the long
  // arrows.
  s.reference_cp = 1;
  if (m > 0) {
    const double p = std::pow(10.0, std::floor(std::log10(m)));
    s.reference_cp = m >= 5 * p ? 5 * p : m >= 2 * p ? 2 * p : p;
  }
  if (s.pixels_per_cell <= 0) {
    const int nx = frames.empty() ? 1 : std::max(1, frames.front().nx);
    s.pixels_per_cell = std::max(1, (900 + nx - 1) / nx);
  }
  return s;
}

bool write_vorticity_png(const FlowFrame& f, const FishShape& shape, const ImageStyle& st,
                         const std::string& path) {
  const int s = std::max(1, st.pixels_per_cell), W0 = f.nx * s, H = f.ny * s;
  const int fs = H >= 300 ? 2 : 1, bar = 8 + 14 + 3 + 8 * 4 * fs + 4;
  Raster img(W0 + bar, H);
  const double px_per_len = s / f.h;
  auto to_px = [&](fish::P2 p) {
    return fish::P2{(p.x - f.origin.x) * px_per_len, H - (p.y - f.origin.y) * px_per_len};
  };
  // Vorticity: bilinear between cell centres, so coarse grids do not look like mosaics.
  auto w_at = [&](double ci, double cj) {
    ci = std::clamp(ci, 0.0, f.nx - 1.0), cj = std::clamp(cj, 0.0, f.ny - 1.0);
    const int i = std::min(int(ci), std::max(0, f.nx - 2)), j = std::min(int(cj), std::max(0, f.ny - 2));
    const double a = ci - i, b = cj - j;
    auto v = [&](int ii, int jj) {
      return double(f.vorticity[std::size_t(std::min(jj, f.ny - 1)) * f.nx + std::min(ii, f.nx - 1)]);
    };
    return (1 - a) * (1 - b) * v(i, j) + a * (1 - b) * v(i + 1, j) + (1 - a) * b * v(i, j + 1) +
           a * b * v(i + 1, j + 1);
  };
  std::vector<char> body(std::size_t(W0) * H, 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W0; ++x) {
      const double ci = (x + 0.5) / s - 0.5, cj = (H - y - 0.5) / s - 0.5;
      const fish::P2 pos{f.origin.x + (ci + 0.5) * f.h, f.origin.y + (cj + 0.5) * f.h};
      const bool in = shape.inside(f.q, pos);
      body[std::size_t(y) * W0 + x] = in;
      img.set(x, y, in ? kBody : cfd::diverging(w_at(ci, cj) / st.vorticity_range));
    }
  // Outline: body pixels with a fluid neighbour.
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W0; ++x) {
      if (!body[std::size_t(y) * W0 + x]) continue;
      const bool edge = (x > 0 && !body[std::size_t(y) * W0 + x - 1]) ||
                        (x + 1 < W0 && !body[std::size_t(y) * W0 + x + 1]) ||
                        (y > 0 && !body[std::size_t(y - 1) * W0 + x]) ||
                        (y + 1 < H && !body[std::size_t(y + 1) * W0 + x]);
      if (edge) img.set(x, y, kOutline);
    }
  // Pressure arrows: from the surface outward for C_p < 0, from outside onto the surface for C_p > 0. A dark
  // rim under each keeps it visible over vorticity of the same colour.
  const double aw = std::max(1.0, s / 4.0), head = std::max(4.0, 3 * aw);
  for (const auto& a : f.arrows) {
    if (!std::isfinite(a.cp)) continue;
    const double len = std::abs(a.cp) * st.arrow_scale;
    const fish::P2 on = to_px(a.at.surface);
    const fish::P2 off = to_px({a.at.surface.x + len * a.at.normal.x, a.at.surface.y + len * a.at.normal.y});
    const fish::P2 from = a.cp > 0 ? off : on, to = a.cp > 0 ? on : off;
    img.arrow(from.x, from.y, to.x, to.y, {40, 40, 40}, aw + 2, head + 1);
    img.arrow(from.x, from.y, to.x, to.y, a.cp > 0 ? kHigh : kLow, aw, head);
  }
  // Legend: an arrow of C_p = reference_cp at the bottom left, labelled with its value.
  const double ref = st.reference_cp;
  const double x0 = 10, y0 = H - 12 * fs, x1 = x0 + ref * st.arrow_scale * px_per_len;
  img.arrow(x0, y0, x1, y0, {40, 40, 40}, aw + 2, head + 1);
  img.arrow(x0, y0, x1, y0, kHigh, aw, head);
  img.text(int(x1) + 6, int(y0) - 2 * fs, number(ref), {0, 0, 0}, fs);
  img.text(6, 6, number(f.t), {0, 0, 0}, fs + 1);
  // Colour bar.
  const int bx = W0 + 8, bw = 14, by0 = 10, by1 = H - 10;
  for (int y = by0; y < by1; ++y) {
    const Rgb c = cfd::diverging(1 - 2.0 * (y - by0) / std::max(1, by1 - by0 - 1));
    for (int x = bx; x < bx + bw; ++x) img.set(x, y, c);
  }
  img.text(bx + bw + 3, by0, number(st.vorticity_range), {0, 0, 0}, fs);
  img.text(bx + bw + 3, (by0 + by1) / 2 - 2 * fs, "0", {0, 0, 0}, fs);
  img.text(bx + bw + 3, by1 - 5 * fs, number(-st.vorticity_range), {0, 0, 0}, fs);
  return img.write_png(path);
}

}  // namespace fishrl::flow
