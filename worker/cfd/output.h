// Output of a Flow: VTK ImageData (.vti, opens in ParaView) and PNG pictures.
#pragma once
#include <string>

#include "cfd/flow.h"

namespace fishrl::cfd {

/// write_vti(flow, path): VTK XML ImageData, raw appended little-endian float32 cell data:
/// velocity (u, v, 0) and pressure at cell centres, vorticity ω = ∂v/∂x − ∂u/∂y (cell-centre
/// average of the corner values) and μ0 (the fluid fraction, 0 in the body). Origin and spacing
/// are in reference lengths. Returns false if the file cannot be written.
bool write_vti(const Flow& flow, const std::string& path);

enum class PngField { Vorticity, Pressure };

struct PngOptions {
  PngField field = PngField::Vorticity;
  double range = 0;  ///< colour scale ±range (0: automatic, the 99th percentile of |value|)
  int pixels_per_cell = 1;
  bool colorbar = true;  ///< a colour bar with its ±range labels at the right
};

/// write_png(flow, path, options): 8-bit RGB picture of vorticity or pressure (pressure relative
/// to its mean over the fluid) on a diverging blue–white–red scale, solid cells grey, the body
/// outline (μ0 = ½) black, y up. Returns false if the file cannot be written.
bool write_png(const Flow& flow, const std::string& path, const PngOptions& options = {});
/// write_rgb_png(path, rgb, w, h): an 8-bit RGB image, rows top to bottom (3 w h bytes); false on I/O error.
bool write_rgb_png(const std::string& path, const unsigned char* rgb, int w, int h);

}  // namespace fishrl::cfd
