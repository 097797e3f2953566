// An 8-bit RGB picture to draw on (points, thick lines, arrows, text) and write as PNG with libpng.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cfd/colormap.h"

namespace fishrl::flow {

using cfd::Rgb;

class Raster {
 public:
  Raster(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return w_; }
  int height() const { return h_; }
  void set(int x, int y, Rgb c);  // ignores points outside the picture
  Rgb get(int x, int y) const;
  // A line of the given width in pixels between two points (pixel coordinates, y down).
  void line(double x0, double y0, double x1, double y1, Rgb c, double width = 1);
  // A line with an arrow head at (x1, y1); head length `head` pixels.
  void arrow(double x0, double y0, double x1, double y1, Rgb c, double width, double head);
  // Text in the solver's 3x5 digit font (digits, '.', '-', '+', 'e'), top-left at (x, y).
  void text(int x, int y, const std::string& s, Rgb c, int scale);
  // Writes the picture; false if the file cannot be written.
  bool write_png(const std::string& path) const;

 private:
  int w_, h_;
  std::vector<std::uint8_t> px_;
};

}  // namespace fishrl::flow
