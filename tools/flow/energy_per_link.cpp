#include "energy_per_link.h"

#include <cmath>
#include <cstdio>

namespace fishrl::flow {

LinkEnergy window_energy(const EpisodeTrace& tr, const AnalysisWindow& w) {
  LinkEnergy e;
  const double dt = tr.control_dt;
  for (uint32_t n = w.first_step; n <= w.last_step && n < tr.steps.size(); ++n) {
    const StepRecord& s = tr.steps[n];
    for (int k = 0; k < 3; ++k) {
      e.x[k] -= s.power.x[k] * dt;
      e.y[k] -= s.power.y[k] * dt;
      e.rot[k] -= s.power.rot[k] * dt;
      e.total[k] -= s.power.total[k] * dt;
      e.total_substeps[k] -= s.work[k];
    }
    e.duration += dt;
  }
  return e;
}

bool write_energy_series_csv(const EpisodeTrace& tr, const AnalysisWindow& w, const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "step,t,phase");
  for (int k = 1; k <= 3; ++k) std::fprintf(f, ",dWdt_x_%d,dWdt_y_%d,dWdt_rot_%d,dWdt_total_%d", k, k, k, k);
  std::fprintf(f, "\n");
  for (uint32_t n = w.first_step; n <= w.last_step && n < tr.steps.size(); ++n) {
    const StepRecord& s = tr.steps[n];
    std::fprintf(f, "%u,%.9g,%.9g", s.step, s.t, std::fmod(s.t, w.period) / w.period);
    // 0.0 - P, not -P: a link at rest then reads 0, not -0.
    for (int k = 0; k < 3; ++k)
      std::fprintf(f, ",%.17g,%.17g,%.17g,%.17g", 0.0 - s.power.x[k], 0.0 - s.power.y[k],
                   0.0 - s.power.rot[k], 0.0 - s.power.total[k]);
    std::fprintf(f, "\n");
  }
  return std::fclose(f) == 0;
}

bool write_energy_period_csv(const LinkEnergy& e, const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "link,part,energy,coefficient\n");
  const double c = e.duration > 0 ? 2 / e.duration : 0;
  auto row = [&](const char* link, const char* part, double v) {
    std::fprintf(f, "%s,%s,%.17g,%.17g\n", link, part, v, c * v);
  };
  const char* names[3] = {"1", "2", "3"};
  std::array<double, 5> all{};
  for (int k = 0; k < 3; ++k) {
    const double v[5] = {e.x[k], e.y[k], e.rot[k], e.total[k], e.total_substeps[k]};
    const char* parts[5] = {"x", "y", "rot", "total", "total_substeps"};
    for (int p = 0; p < 5; ++p) row(names[k], parts[p], v[p]), all[p] += v[p];
  }
  const char* parts[5] = {"x", "y", "rot", "total", "total_substeps"};
  for (int p = 0; p < 5; ++p) row("all", parts[p], all[p]);
  return std::fclose(f) == 0;
}

}  // namespace fishrl::flow
