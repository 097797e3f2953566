// Validation cases of the BDIM solver, shared by fishrl-validate and the physics tests.
// Each returns its figures as a struct and as one JSON object (Result::json).
#pragma once
#include <string>
#include <vector>

#include "cfd/flow.h"
#include "json.h"

namespace fishrl::validate {

/// 2D Taylor–Green vortex in a periodic unit box, u = sin kx cos ky e^{−2νk²t}, k = 2π.
struct TaylorGreenOptions {
  std::vector<int> resolutions{32, 64, 128};  ///< cells per box side
  double re = 1000;                           ///< U L / ν with L = 1 (the box), U = 1
  double t_end = 1.0;
  double cfl = 0.5;
  double poisson_tol = 1e-6;  ///< tight: the default 1e-4 would dominate the error at 128²
  int threads = 1;            ///< flow-solver threads (FlowParams::threads: the same figures for any count)
};
struct TaylorGreenResult {
  std::vector<double> errors;  ///< rms velocity error against the analytic field, per resolution
  std::vector<double> orders;  ///< log2(e_N / e_2N)
  double min_order = 0;
  Json json;
};
TaylorGreenResult run_taylor_green(const TaylorGreenOptions& o);

/// Manufactured Poisson problem ∇·(μ0∇x) = b on an n×n Neumann box, x* = cos πx cos πy, with
/// μ0 = 1, and again with a circle (diameter n/4) immersed through μ0 = kern0(d/ε).
struct PoissonOptions {
  int n = 256;
  double reduction = 1e-6;
  int max_cycles = 10;
  int threads = 1;  ///< flow-solver threads (FlowParams::threads: the same figures for any count)
};
struct PoissonResult {
  int cycles_plain = 0, cycles_body = 0;
  std::vector<double> factors_plain, factors_body;  ///< residual ratio per cycle
  double reduction_plain = 0, reduction_body = 0;   ///< final r/r0
  Json json;
};
PoissonResult run_poisson(const PoissonOptions& o);

/// Flow past a circular cylinder (diameter D = 1, U = 1): mean C_D, C_L amplitude, Strouhal.
struct CylinderOptions {
  int resolution = 16;  ///< cells per D
  double re = 100;
  double domain_x = 32, domain_y = 16;  ///< in D
  double x_centre = 8;                  ///< from the inlet, in D
  double t_end = 150, t_stats = 80;     ///< statistics over [t_stats, t_end] in D/U
  double cfl = 0.8;
  double eps = 1.0;
  double blend_tau = cfd::FlowParams{}.blend_tau;  ///< FlowParams::blend_tau (h/U)
  cfd::BlendIntegrator blend_integrator =
      cfd::FlowParams{}.blend_integrator;                             ///< FlowParams::blend_integrator
  int band_sweeps = cfd::FlowParams{}.poisson_band_sweeps;            ///< FlowParams::poisson_band_sweeps
  double poisson_tol = cfd::FlowParams{}.poisson_tol;                 ///< FlowParams::poisson_tol
  bool krylov = cfd::FlowParams{}.poisson_krylov;                     ///< FlowParams::poisson_krylov
  cfd::ViscousStress viscous_stress = cfd::ViscousStress::WallShear;  ///< FlowParams::viscous_stress
  double cv_box = 2.0;  ///< control volume: [-b, 2b] x [-b, b] D about the centre (control_volume.h)
  std::string series;   ///< if set, write "t cd cl cycles" lines to this file
  std::string output;   ///< if set, write OUTPUT.vti and OUTPUT.png (vorticity) at the end
  int threads = 1;      ///< flow-solver threads (FlowParams::threads: the same figures for any count)
};
struct CylinderResult {
  double cd_mean = 0, cl_amp = 0, cl_rms = 0, st = 0, cd_pressure = 0;
  double cd_cv = NAN;  ///< mean C_D from the control volume's momentum balance
  /// viscous part of C_D from the wall shear reconstructed by several fits (control_volume.h), by fit name
  Json cd_viscous_ws;
  long cells = 0, steps = 0;
  double t_sim = 0, wall_s = 0;
  std::string status;
  Json json;
};
CylinderResult run_cylinder(const CylinderOptions& o);

/// Circle (D = 1) accelerating from rest at a = 1 in fluid at rest in a closed box:
/// C_a = −F_x / (ρ π R² a) from the pressure force, averaged over t in [t0, t1].
struct AddedMassOptions {
  int resolution = 64;  ///< cells per D (C_a converges at first order: 1.14, 1.07, 1.04 at 16, 32, 64)
  double box = 16;      ///< box side in D
  double re = 1e4;      ///< a D / ν scale: ν = 1/re
  double t0 = 0.02, t1 = 0.1;
  double dt = 0.002;
  int threads = 1;  ///< flow-solver threads (FlowParams::threads: the same figures for any count)
};
struct AddedMassResult {
  double ca = 0, ca_total = 0, ca_confined_theory = 0;
  long steps = 0;
  double wall_s = 0;
  Json json;
};
AddedMassResult run_added_mass(const AddedMassOptions& o);

/// NACA0016 pitching about its leading edge: θ = θ0 sin 2πft, Sr = f D/U (D = 0.16 c thickness),
/// A_D = 2 c sin θ0 / D (peak-to-peak trailing-edge excursion over D). C_T = mean(−F_x)/(½U²c),
/// C_P = mean(P)/(½U³c), η = C_T/C_P, averaged over the last `avg_cycles` of `cycles`.
struct FoilOptions {
  int resolution = 32;  ///< cells per chord
  double re = 6000;     ///< U c / ν
  double sr = 0.3, ad = 2.0;
  double cycles = 6, avg_cycles = 3;
  double cfl = 0.8, eps = 1.0;
  double blend_tau = cfd::FlowParams{}.blend_tau;  ///< FlowParams::blend_tau (h/U)
  cfd::BlendIntegrator blend_integrator =
      cfd::FlowParams{}.blend_integrator;                             ///< FlowParams::blend_integrator
  int band_sweeps = cfd::FlowParams{}.poisson_band_sweeps;            ///< FlowParams::poisson_band_sweeps
  cfd::ViscousStress viscous_stress = cfd::ViscousStress::WallShear;  ///< FlowParams::viscous_stress
  cfd::LoadTime load_time = cfd::FlowParams{}.load_time;              ///< FlowParams::load_time
  double poisson_tol = cfd::FlowParams{}.poisson_tol;                 ///< FlowParams::poisson_tol
  bool krylov = cfd::FlowParams{}.poisson_krylov;                     ///< FlowParams::poisson_krylov
  std::string output;  ///< if set, write OUTPUT.vti and OUTPUT.png (vorticity) at the end
  int threads = 1;     ///< flow-solver threads (FlowParams::threads: the same figures for any count)
};
struct FoilResult {
  double ct = 0, cp = 0, eta = 0, cl_rms = 0;
  long cells = 0, steps = 0;
  double t_sim = 0, wall_s = 0;
  std::string status;
  Json json;
};
FoilResult run_pitching_foil(const FoilOptions& o);

/// Circle (D = 1) heaving y = A sin ωt in fluid at rest in a closed box, with a fixed Δt = T /
/// steps_per_period: the added-mass coefficient and phase lag (in steps) of the pressure force's first
/// harmonic against −ÿ, fitted over the last `fit_cycles`, and the mean power into the fluid over ½ρπR²A²ω³
/// (heaving_cylinder.cpp).
struct HeaveOptions {
  int resolution = 32;  ///< cells per D
  double box = 16;      ///< box side in D
  double re = 1e4;      ///< D / ν with the unit velocity scale: ν = 1/re
  double amplitude = 0.1, frequency = 0.5;
  int steps_per_period = 50;
  double cycles = 3, fit_cycles = 2;
  cfd::ViscousStress viscous_stress = cfd::ViscousStress::WallShear;
  cfd::LoadTime load_time = cfd::FlowParams{}.load_time;  ///< FlowParams::load_time
  int threads = 1;
};
struct HeaveResult {
  double ca = 0, lag_pressure_dt = 0, lag_total_dt = 0, power = 0, power_pressure = 0;
  long steps = 0;
  double wall_s = 0;
  std::string status;
  Json json;
};
HeaveResult run_heaving_cylinder(const HeaveOptions& o);

/// A_D where C_T = 0 at a given Sr (secant/bisection on A_D ∈ [lo, hi]).
struct ZeroThrust {
  double sr = 0, ad = 0, st_a = 0;
  int evaluations = 0;
  bool bracketed = false;
};
ZeroThrust find_zero_thrust(FoilOptions o, double lo, double hi, int max_eval);

}  // namespace fishrl::validate
