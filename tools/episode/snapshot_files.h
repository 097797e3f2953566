// Flow snapshots of a running episode: VTK image data (ParaView) and a vorticity PNG, named by the time asked
// for, e.g. snapshot_t1.50.vti / snapshot_t1.50.png.
#pragma once
#include <string>
#include <vector>

#include "cfd/flow.h"

namespace fishrl::tools {

// "t1.50": the time with two decimals (the control step is 0.01 by default, so this names steps uniquely).
std::string time_tag(double t);

// Writes DIR/snapshot_tX.vti and DIR/snapshot_tX.png (vorticity, at least ~600 pixels wide); returns the two
// paths. Throws std::runtime_error naming the file that could not be written.
std::vector<std::string> write_flow_snapshot(const cfd::Flow& flow, const std::string& dir,
                                             double requested_t);

}  // namespace fishrl::tools
