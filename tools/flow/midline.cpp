#include "midline.h"

#include <cmath>
#include <cstdio>

namespace fishrl::flow {

bool write_midline_csv(const EpisodeTrace& tr, const AnalysisWindow& w, const FishShape& shape,
                       const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "step,t,phase,node,x_rel,y_rel\n");
  const double x0 = shape.geometry().joint0_home.x, y0 = shape.centre_y();
  for (uint32_t n = w.first_step; n <= w.last_step && n < tr.steps.size(); ++n) {
    const StepRecord& s = tr.steps[n];
    const auto m = shape.midline(s.q);
    for (std::size_t k = 0; k < m.size(); ++k)
      std::fprintf(f, "%u,%.9g,%.9g,%zu,%.9g,%.9g\n", s.step, s.t, std::fmod(s.t, w.period) / w.period, k,
                   m[k].x - x0, m[k].y - y0);
  }
  return std::fclose(f) == 0;
}

bool write_motion_csv(const EpisodeTrace& tr, const AnalysisWindow& w, const FishShape& shape,
                      const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "step,t,theta_1,theta_2,theta_3,y,tail_x,tail_y,in_window\n");
  for (const StepRecord& s : tr.steps) {
    const fish::P2 tail = fish::tail_tip(shape.geometry(), s.q);
    std::fprintf(f, "%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", s.step, s.t, s.q.theta_rad[0],
                 s.q.theta_rad[1], s.q.theta_rad[2], s.q.y_links, tail.x, tail.y,
                 s.step >= w.first_step && s.step <= w.last_step);
  }
  return std::fclose(f) == 0;
}

double mean_tail_x(const EpisodeTrace& tr, const AnalysisWindow& w, const FishShape& shape) {
  double sum = 0;
  int n = 0;
  for (uint32_t k = w.first_step; k <= w.last_step && k < tr.steps.size(); ++k, ++n)
    sum += fish::tail_tip(shape.geometry(), tr.steps[k].q).x;
  return n ? sum / n : 0;
}

}  // namespace fishrl::flow
