// The paper's figure "iteration" (b1-d1): the time-averaged streamwise velocity u(y) on vertical lines 1L, 2L
// and 3L behind the tail. L is the paper's link length (L* = 3L = 1, so the lines are L*/3 apart): "the three
// links ... are of the same length" and "distances of 1L, 2L, and 3L from the tail". The lines are fixed in
// space (Eulerian probes, as a measurement would place them) behind the straight fish's tail tip,
// x_te = joint0_x + 2L: the fish's x is fixed, and the bent body's mean tail-tip x (reported alongside) is
// upstream of x_te only by the body's mean retraction.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "cfd/flow.h"
#include "fish_shape.h"

namespace fishrl::flow {

class WakeProfiles {
 public:
  // Lines at x_te + k L, k = 1, 2, 3, sampled at every cell-centre height of the grid; lines outside the
  // domain are dropped (lines().size() tells how many remain).
  WakeProfiles(const FishShape& shape, const cfd::Flow& flow);
  // Adds one sample of u on every line (call once per control step in the window).
  void add(const cfd::Flow& flow);

  struct Line {
    int k = 0;                // distance k L behind the tail tip
    double x = 0;             // position of the line
    std::vector<double> sum;  // sum of u over the samples, per height
  };
  const std::vector<Line>& lines() const { return lines_; }
  const std::vector<double>& heights() const { return y_; }
  long samples() const { return n_; }
  double mean_u(std::size_t line, std::size_t j) const { return n_ ? lines_[line].sum[j] / double(n_) : 0.0; }

  // Figures of one line: the extremes of the mean profile and the volume-flux deficit
  // int (1 - u) dy over |y - centre| <= L*/2 (over the whole height it is 0 by continuity).
  struct Stats {
    double x = 0, u_min = 0, y_min = 0, u_max = 0, y_max = 0, u_centre = 0, flux_deficit = 0;
    double u_far = 0;  // mean u over the outer quarter of the height on both sides (the free stream)
  };
  Stats stats(std::size_t line) const;

  // CSV: y, y - centre, then u_1L, u_2L, u_3L (time means). Returns false if it cannot be written.
  bool write_csv(const std::string& path) const;

 private:
  std::vector<Line> lines_;
  std::vector<double> y_;
  double centre_ = 0, link_ = 0;
  long n_ = 0;
};

}  // namespace fishrl::flow
