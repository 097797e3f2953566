// PNG picture of vorticity or pressure with the body outline and a colour bar (libpng).
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cfd/colormap.h"
#include "cfd/output.h"

namespace fishrl::cfd {

bool write_png(const Flow& flow, const std::string& path, const PngOptions& o) {
  const Layout& L = flow.layout();
  const int nx = L.nx, ny = L.ny, s = std::max(1, o.pixels_per_cell);
  std::vector<double> val(std::size_t(nx) * ny), mu(std::size_t(nx) * ny);
  double mean = 0, wsum = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = std::size_t(j) * nx + i;
      mu[c] = flow.mu0_cell(i, j);
      val[c] = o.field == PngField::Vorticity ? flow.vorticity_cell(i, j) : flow.pressure_cell(i, j);
      if (mu[c] > 0.5) mean += val[c], wsum += 1;
    }
  if (o.field == PngField::Pressure && wsum > 0)
    for (double& v : val) v -= mean / wsum;
  double range = o.range;
  if (range <= 0) {
    std::vector<double> a;
    a.reserve(val.size());
    for (std::size_t c = 0; c < val.size(); ++c)
      if (mu[c] > 0.5 && std::isfinite(val[c])) a.push_back(std::abs(val[c]));
    if (!a.empty()) {
      const std::size_t k = std::min(a.size() - 1, std::size_t(0.99 * double(a.size())));
      std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(k), a.end());
      range = a[k];
    }
    if (!(range > 0)) range = 1;
  }
  const int H = ny * s;
  const int fs = H >= 200 ? 2 : 1;                                 // label font scale
  const int bar_w = o.colorbar ? 8 + 14 + 3 + 8 * 4 * fs + 4 : 0;  // bar + labels of up to 8 characters
  const int W = nx * s + bar_w;
  std::vector<std::uint8_t> img(std::size_t(W) * H * 3, 255);
  auto put = [&](int x, int y, Rgb c) {
    std::uint8_t* p = &img[3 * (std::size_t(y) * W + x)];
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = std::size_t(j) * nx + i;
      const bool solid = mu[c] < 0.5;
      bool edge = false;
      if (!solid) {
        if (i > 0 && mu[c - 1] < 0.5) edge = true;
        if (i + 1 < nx && mu[c + 1] < 0.5) edge = true;
        if (j > 0 && mu[c - nx] < 0.5) edge = true;
        if (j + 1 < ny && mu[c + nx] < 0.5) edge = true;
      }
      const Rgb col = edge ? Rgb{0, 0, 0} : solid ? Rgb{150, 150, 150} : diverging(val[c] / range);
      for (int dy = 0; dy < s; ++dy)
        for (int dx = 0; dx < s; ++dx) put(i * s + dx, (ny - 1 - j) * s + dy, col);
    }
  if (o.colorbar) {
    const int x0 = nx * s + 8, bw = 14, y0 = 10, y1 = H - 10;
    for (int y = y0; y < y1; ++y) {
      const Rgb col = diverging(1 - 2.0 * (y - y0) / std::max(1, y1 - y0 - 1));
      for (int x = x0; x < x0 + bw; ++x) put(x, y, col);
    }
    char lab[32];
    std::snprintf(lab, sizeof lab, "%.3g", range);
    draw_text(img.data(), W, H, x0 + bw + 3, y0, lab, {0, 0, 0}, fs);
    draw_text(img.data(), W, H, x0 + bw + 3, (y0 + y1) / 2 - 2 * fs, "0", {0, 0, 0}, fs);
    std::snprintf(lab, sizeof lab, "%.3g", -range);
    draw_text(img.data(), W, H, x0 + bw + 3, y1 - 5 * fs, lab, {0, 0, 0}, fs);
  }
  return write_rgb_png(path, img.data(), W, H);
}

bool write_rgb_png(const std::string& path, const unsigned char* rgb, int w, int h) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) png_write_row(png, const_cast<png_bytep>(&rgb[3 * std::size_t(y) * w]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(f) == 0;
}

}  // namespace fishrl::cfd
