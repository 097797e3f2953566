#include "flow_frame.h"

namespace fishrl::flow {

FlowFrame capture_frame(const fish::FishEnv& env, const FishShape& shape, double t, double requested,
                        int stations_per_side) {
  const cfd::Flow& flow = env.flow();
  FlowFrame f;
  f.t = t;
  f.requested = requested;
  f.nx = flow.layout().nx;
  f.ny = flow.layout().ny;
  f.h = flow.h();
  f.origin = flow.params().origin;
  f.vorticity.resize(std::size_t(f.nx) * f.ny);
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) f.vorticity[std::size_t(j) * f.nx + i] = float(flow.vorticity_cell(i, j));
  f.q = env.state();
  const double p_inf = flow.pressure_at({0.05, shape.centre_y()});
  for (const auto& st : shape.stations(f.q, stations_per_side)) {
    const fish::P2 x{st.surface.x + 2 * f.h * st.normal.x, st.surface.y + 2 * f.h * st.normal.y};
    if (shape.inside(f.q, x)) continue;
    f.arrows.push_back({st, 2 * (flow.pressure_at({x.x, x.y}) - p_inf)});
  }
  return f;
}

}  // namespace fishrl::flow
