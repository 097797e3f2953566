#include "wake_profiles.h"

#include <cmath>
#include <cstdio>

namespace fishrl::flow {

WakeProfiles::WakeProfiles(const FishShape& shape, const cfd::Flow& flow)
    : centre_(shape.centre_y()), link_(shape.geometry().link) {
  const cfd::Vec2 o = flow.params().origin;
  const double h = flow.h(), x_end = o.x + flow.layout().nx * h;
  const double x_te = shape.geometry().joint0_home.x + 2 * link_;
  for (int j = 0; j < flow.layout().ny; ++j) y_.push_back(o.y + (j + 0.5) * h);
  for (int k = 1; k <= 3; ++k) {
    const double x = x_te + k * link_;
    if (x < x_end - h) lines_.push_back({k, x, std::vector<double>(y_.size(), 0.0)});
  }
}

void WakeProfiles::add(const cfd::Flow& flow) {
  for (auto& l : lines_)
    for (std::size_t j = 0; j < y_.size(); ++j) l.sum[j] += flow.velocity_at({l.x, y_[j]}).x;
  ++n_;
}

WakeProfiles::Stats WakeProfiles::stats(std::size_t line) const {
  Stats s;
  s.x = lines_[line].x;
  s.u_min = 1e300, s.u_max = -1e300;
  const double dy = y_.size() > 1 ? y_[1] - y_[0] : 0, height = y_.size() * dy;
  double best_c = 1e300, far = 0;
  int nfar = 0;
  for (std::size_t j = 0; j < y_.size(); ++j) {
    const double u = mean_u(line, j), r = y_[j] - centre_;
    if (u < s.u_min) s.u_min = u, s.y_min = r;
    if (u > s.u_max) s.u_max = u, s.y_max = r;
    if (std::abs(r) < best_c) best_c = std::abs(r), s.u_centre = u;
    if (std::abs(r) <= 0.5) s.flux_deficit += (1 - u) * dy;
    if (std::abs(r) >= 0.25 * height) far += u, ++nfar;
  }
  s.u_far = nfar ? far / nfar : 0;
  return s;
}

bool WakeProfiles::write_csv(const std::string& path) const {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "y,y_rel");
  for (const auto& l : lines_) std::fprintf(f, ",u_%dL", l.k);
  std::fprintf(f, "\n");
  for (std::size_t j = 0; j < y_.size(); ++j) {
    std::fprintf(f, "%.9g,%.9g", y_[j], y_[j] - centre_);
    for (std::size_t l = 0; l < lines_.size(); ++l) std::fprintf(f, ",%.9g", mean_u(l, j));
    std::fprintf(f, "\n");
  }
  return std::fclose(f) == 0;
}

}  // namespace fishrl::flow
