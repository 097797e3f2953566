// The paper's figure "ana" (a, c): vorticity on a diverging colour map with a symmetric range, the body
// (grey, black outline) and the surface pressure as arrows normal to the surface, length proportional to
// C_p = 2 (p - p_inf), pointing into the body where the pressure is above the free stream (red) and out of it
// where it is below (blue): the arrow shows which way the pressure pushes the surface.
#pragma once
#include <string>
#include <vector>

#include "fish_shape.h"
#include "flow_frame.h"

namespace fishrl::flow {

struct ImageStyle {
  double vorticity_range = 0;  // colour scale +-range (U / L*); 0: from the frames
  double arrow_scale = 0;      // arrow length in L* per unit C_p; 0: from the frames
  int pixels_per_cell = 0;     // 0: at least ~900 pixels across the domain
  double reference_cp = 1;  // length of the legend arrow (set by resolve_style: a round value <= max |C_p|)
};

// Fills the automatic parts of the style from all frames, so the pictures of one run compare: the range is
// the 99th percentile of |omega| in the fluid over all frames; the largest |C_p| draws as an arrow of L*/6
// (half a link).
ImageStyle resolve_style(ImageStyle s, const std::vector<FlowFrame>& frames, const FishShape& shape);

// Draws one frame with a colour bar (+-range, 0) on the right, the frame's time at the top left and a
// reference arrow (length of C_p = the label) at the bottom left. Returns false if the file cannot be
// written.
bool write_vorticity_png(const FlowFrame& f, const FishShape& shape, const ImageStyle& style,
                         const std::string& path);

}  // namespace fishrl::flow
