#include "snapshot_files.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "cfd/output.h"

namespace fishrl::tools {

std::string time_tag(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "t%.2f", t);
  return b;
}

std::vector<std::string> write_flow_snapshot(const cfd::Flow& flow, const std::string& dir,
                                             double requested_t) {
  const std::string stem = (std::filesystem::path(dir) / ("snapshot_" + time_tag(requested_t))).string();
  const std::string vti = stem + ".vti", png = stem + ".png";
  if (!cfd::write_vti(flow, vti)) throw std::runtime_error(vti + ": cannot be written");
  cfd::PngOptions o;
  o.field = cfd::PngField::Vorticity;
  // The solver's picture is one pixel per cell; blow coarse grids up so the wake is visible.
  o.pixels_per_cell = std::max(1, (600 + flow.layout().nx - 1) / flow.layout().nx);
  if (!cfd::write_png(flow, png, o)) throw std::runtime_error(png + ": cannot be written");
  return {vti, png};
}

}  // namespace fishrl::tools
