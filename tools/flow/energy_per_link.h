// The paper's figure "ana" (b1, b2): the energy the flow gives each link over one period, split into the
// translation parts (x, y) and the rotation part. The environment reports the power each link puts INTO the
// fluid (FishEnv::last_power: P = -F.v_o - M_o omega per part, each control step's mean over its sub-steps);
// the figure plots the opposite sign, dW/dt = -P, positive when the flow does work on the link (the paper:
// "when dW is greater than 0, the flow field inputs energy to the link").
#pragma once
#include <array>
#include <string>

#include "analysis_window.h"
#include "episode_pass.h"

namespace fishrl::flow {

struct LinkEnergy {
  // -sum over the window's steps of P * control_dt, per link (P the step means: the exact sub-step integral).
  std::array<double, 3> x{}, y{}, rot{}, total{};
  // The same total from the solver's integral over every CFD sub-step (equal to round-off).
  std::array<double, 3> total_substeps{};
  double duration = 0;  // (last_step - first_step + 1) * control_dt
};

LinkEnergy window_energy(const EpisodeTrace& tr, const AnalysisWindow& w);

// energy_per_link.csv: per step of the window, step, t, phase (t mod T / T), then for links 1..3 the rates
// dWdt_x_k, dWdt_y_k, dWdt_rot_k, dWdt_total_k = -P (units rho U^3 L*). energy_per_link_period.csv: link
// (1, 2, 3, all), part (x, y, rot, total, total_substeps), energy = -integral of P over the window
// (rho U^2 L*^2) and coefficient = 2 x its mean rate (the C_P convention, sign flipped). Full precision, so
// x + y + rot = total holds to round-off in the files too. Return false if a file cannot be written.
bool write_energy_series_csv(const EpisodeTrace& tr, const AnalysisWindow& w, const std::string& path);
bool write_energy_period_csv(const LinkEnergy& e, const std::string& path);

}  // namespace fishrl::flow
