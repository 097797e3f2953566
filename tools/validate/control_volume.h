// The force on a body from a momentum balance over a box of cells around it (a control volume), the check on
// the kernel-weighted surface integral of forces.cpp: that one depends on how the BDIM band resolves the
// wall, the balance only on the flow at the box's faces, several cells from the body. Their difference
// separates an error of the force measurement from an error of the flow (docs/cfd.md, near-body accuracy).
//   F_body = -d/dt ∫_box u dV - ∮_box (u (u·n) + p n - 2ν S·n) dS      (fluid density 1, units of flow.h)
#pragma once
#include <vector>

#include "cfd/flow.h"

namespace fishrl::validate {

/// Interior cells [i0, i1) x [j0, j1), 0-based; the box's faces are those cells' outer faces.
struct ControlVolume {
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
};

/// control_volume_around(flow, lo, hi) = the cells covering [lo, hi] (positions, units L); throws
/// std::invalid_argument unless the box lies at least 2 cells inside the domain.
ControlVolume control_volume_around(const cfd::Flow& flow, cfd::Vec2 lo, cfd::Vec2 hi);
/// cv_momentum(flow, box) = ∫_box u dV (cell-centred velocity times cell area; units U L²).
cfd::Vec2 cv_momentum(const cfd::Flow& flow, const ControlVolume& box);
/// cv_outflux(flow, box) = ∮ (u (u·n) + p n - 2ν S·n) dS over the box's faces, n outward (units U² L).
cfd::Vec2 cv_outflux(const cfd::Flow& flow, const ControlVolume& box);

/// wall_shear_viscous_force(flow, part, d, no_slip) = the viscous force on one part from the wall shear
/// reconstructed outside the BDIM band, an experiment beside forces.cpp (which runs the chosen fit): at each
/// cell within a cell of the surface (weighted by the two-sided surface delta, as the pressure force), the
/// tangential velocity relative to the body at the distances d (cells) out along the normal from the nearest
/// surface point, interpolated by a polynomial u_t(d) (with no_slip through u_t(0) = 0, of degree d.size();
/// without, of degree d.size() - 1 through the samples alone), gives τ_w = ν u_t'(0) / h.
cfd::Vec2 wall_shear_viscous_force(const cfd::Flow& flow, int part, const std::vector<double>& d,
                                   bool no_slip);

}  // namespace fishrl::validate
