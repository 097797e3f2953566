// The paper's figure "pareto" (b2, b3): the body midline over the last period, overlaid in a frame moving
// with the fish's x (the fish's x is fixed here, so the frame is x - joint0_x, y - centre line), and the link
// angles theta_1..3 and the lateral position y over the whole episode.
#pragma once
#include <string>

#include "analysis_window.h"
#include "episode_pass.h"
#include "fish_shape.h"

namespace fishrl::flow {

// midline.csv: one row per node (0 head tip, 1 joint 0, 2 joint 1, 3 tail tip; the midline is straight
// between them) and step of the window: step, t, phase, node, x_rel, y_rel (L*). Returns false if it cannot
// be written.
bool write_midline_csv(const EpisodeTrace& tr, const AnalysisWindow& w, const FishShape& shape,
                       const std::string& path);

// motion.csv: every step: step, t, theta_1, theta_2, theta_3 (rad), y (L, of joint 0), tail_x, tail_y (L*),
// in_window (1 inside the analysis window).
bool write_motion_csv(const EpisodeTrace& tr, const AnalysisWindow& w, const FishShape& shape,
                      const std::string& path);

// Mean tail-tip x over the window (for the wake lines' report).
double mean_tail_x(const EpisodeTrace& tr, const AnalysisWindow& w, const FishShape& shape);

}  // namespace fishrl::flow
