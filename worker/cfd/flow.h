// Flow: the 2D incompressible BDIM solver (Weymouth & Yue 2011; Maertens & Weymouth 2015).
//
// Units and frames. Coordinates are in units of the reference length L (the fish uses L* = 1),
// velocities in units of the inflow speed U, time in L/U, density ρ = 1, pressure kinematic (p/ρ,
// units U²), forces per unit span (units ρU²L), moments about the z-axis counter-clockwise
// positive (units ρU²L²), power in ρU³L. The domain is [origin.x, origin.x + nx h] ×
// [origin.y, origin.y + ny h] with h = 1 / cells_per_length. Inflow at x = origin.x along +x.
//
// Sign conventions: all forces and moments are the fluid's action ON the body (part). Thrust is
// −F_x. Power is what the part puts INTO the fluid: P = −∮ f·V_body ds (f the traction on the body),
// positive when the body works on the fluid.
//
// Internally the solver works in grid units (Δx = 1, time in cells/U, ν_g = ν/h) on a staggered
// MAC grid with 2 ghost layers; see docs/cfd.md for the scheme.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cfd/body.h"
#include "cfd/grid.h"
#include "cfd/multigrid.h"
#include "cfd/vec2.h"

namespace fishrl::cfd {

/// Domain boundary kinds. x: uniform inflow at the left and convective outflow with global mass
/// correction at the right, or periodic. y: free-slip walls (v = 0, ∂u/∂y = 0), or periodic.
enum class BoundaryX { InflowOutflow, Periodic };
enum class BoundaryY { FreeSlip, Periodic };
/// Face interpolation of the convected velocity: QUICK with a median limiter, or central.
enum class Convection { Quick, Central };
/// Viscous traction in Flow::loads (forces.cpp): the wall shear reconstructed from the velocity outside
/// the BDIM band, or the strain at the band's outer edge (before issue 12; reads low, kept to reproduce).
enum class ViscousStress { WallShear, BandEdge };
/// When in the last step Flow::loads puts the body: at the step's middle, where the step's pressure belongs
/// (the projection's pressure is the step's impulse over its dt, docs/cfd.md "Load timing"), or at its end
/// (before issue 12: the power and the pressure force's direction a half step late, first order in dt).
enum class LoadTime { MidStep, End };

/// blend_substeps(dt_g, τ) = how many relaxation maps a step of dt_g applies to the band with a blend rate τ
/// (both in grid units): ⌈dt/τ⌉, so that each relaxes by θ' = dt/(m τ) ≤ 1 (blend.cpp); 1 for τ = 0.
/// 0 (the full update) when that is more than kMaxBlendMaps: the maps carry the last projection's pressure,
/// which lags by a step; at 25 steps a period of the heaving cylinder (dt = 26 τ) that lag showed in the
/// added-mass force's phase (test Physics.HeavingCylinderPowerIsReadWhereThePressureActs), so cfl_dt() keeps
/// dt ≤ 4 τ.
int blend_substeps(double dt_g, double blend_tau);
/// How a blend-rate map integrates the band's relaxation ds/dt = −(1 − μ0) s/τ + forcing: explicit Euler, the
/// scheme of sessions 11-14 and the default (its slip left after a jump of the body's velocity is (1 − θ')ᵐ,
/// 0 at dt = τ and a jump in m there), or the exact decay e^(−θ'(1 − μ0)) with the forcing weighed by its
/// mean (exponential time differencing), whose result converges steadily, without that bump, as dt falls
/// (docs/cfd.md, "A jerky motion's time step and the blend's maps"). Both have the same fixed point, so a
/// steady flow is the same.
enum class BlendIntegrator { Euler, Exponential };
inline constexpr int kMaxBlendMaps = 4;

struct FlowParams {
  int nx = 576, ny = 288;        ///< interior cells; each a·2ⁿ with ≥ 4 multigrid levels
  double cells_per_length = 96;  ///< 1/h: cells per reference length
  double nu = 1.0 / 6000;        ///< kinematic viscosity in U·L (= 1/Re)
  double inflow_u = 1.0;         ///< inflow speed U (also the convective exit speed)
  double cfl = 0.8;              ///< dt = cfl / (max_cell Σ outflow velocity + 5 ν_g), grid units
  double eps = 1.0;              ///< BDIM kernel half-width ε in cells
  /// BDIM band relaxation time τ in grid units (h/U; 0.1 since session 12, docs/cfd.md "Blend rate"); 0: the
  /// band relaxes fully every step (Weymouth & Yue's update, whose wall moves with dt). τ > 0: a step of dt
  /// relaxes the band's slip by θ = dt/τ (in ⌈dt/τ⌉ maps of θ' ≤ 1 when dt > τ), so a steady slip, i.e. the
  /// effective wall, does not depend on dt (docs/cfd.md "Blend rate").
  double blend_tau = 0.1;
  BlendIntegrator blend_integrator = BlendIntegrator::Euler;  ///< how each map relaxes the band (above)
  Convection convection = Convection::Quick;
  BoundaryX bx = BoundaryX::InflowOutflow;
  BoundaryY by = BoundaryY::FreeSlip;
  double velocity_limit = 20.0;  ///< a run whose |u| exceeds this (in U) stops with VelocityLimit
  /// rms divergence residual per cell (U). 2e-5 since session 13: at 1e-4 the solve's leftover sits in the
  /// band and biased a moving body's thrust (the 96-cell bench gait's C_T −11 %, the strong gait's −1.5 %;
  /// docs/cfd.md, "The solve's tolerance and its bias").
  double poisson_tol = 2e-5;
  double poisson_max_ratio = 100;  ///< and max |residual| < this · poisson_tol (a guard against local errors)
  /// Flexible conjugate gradients preconditioned by one V-cycle and the band sweeps (since session 13), or
  /// plain V-cycles: at the same tolerance the Krylov solve leaves the error spread instead of in the band.
  bool poisson_krylov = true;
  int poisson_max_cycles = 32;  ///< V-cycles per projection at most
  int poisson_min_cycles = 1;   ///< V-cycles per projection at least (0 lets p lag a step: noisy forces)
  /// Red–black sweeps over the body's band box after each V-cycle (MultiLevelPoisson::set_focus): the
  /// slowest error of a moving body's solve sits in the band, 8 cut its V-cycles by 23-30 % (docs/cfd.md).
  int poisson_band_sweeps = 8;
  Vec2 origin{0, 0};             ///< position of the lower-left domain corner
  bool remeasure = true;         ///< re-measure the body every step (false: static body)
  bool integrate_loads = false;  ///< accumulate ∫F dt, ∫M dt, ∫P dt per part over every sub-step
  ViscousStress viscous_stress = ViscousStress::WallShear;  ///< how loads() measures the viscous traction
  LoadTime load_time = LoadTime::MidStep;                   ///< the body's time in loads()
  /// Threads of this flow's row loops, 1..256 (OpenMP; the results are bit-identical for every count).
  int threads = 1;
  long parallel_min_cells = 8192;  ///< loops over fewer cells (coarse multigrid levels) stay on one thread
  /// nu_from_re(Re, length, U) = U length / Re.
  static double nu_from_re(double re, double length = 1.0, double u = 1.0) { return u * length / re; }
};

/// Result of a time step or an advance: Ok, or why the run must stop (nothing aborts).
enum class FlowStatus { Ok, NonFinite, VelocityLimit };
/// to_string(s) = "ok", "non-finite" or "velocity-limit".
const char* to_string(FlowStatus s);

/// Loads of one part at one instant (fluid action on the part; see the header comment).
struct PartLoads {
  Vec2 pressure_force{0, 0};  ///< F_p = −∮ p n ds  (n outward from the part)
  Vec2 viscous_force{0, 0};   ///< F_v = ∮ 2ν S·n ds
  double moment = 0;          ///< M = ∮ (x − about) × (−p n + 2ν S·n) ds, z-component
  double power = 0;  ///< P = −∮ (−p n + 2ν S·n)·V_body ds: power the part puts into the fluid
  double pressure_power = 0;  ///< P_p = −∮ (−p n)·V_body ds: the pressure's share of it (Lily-Pad's power)
  /// force() = F_p + F_v.
  Vec2 force() const { return pressure_force + viscous_force; }
};

/// Time split of the time steps so far (nanoseconds), for the benchmark: CPU time of the calling thread with
/// one thread (not inflated by other processes sharing the core), wall time with several (the calling
/// thread's CPU time would miss the others' work).
struct StepTimers {
  double measure_ns = 0;     ///< body measurement (μ0, μ1, V) and multigrid coefficient update
  double momentum_ns = 0;    ///< convection–diffusion and the BDIM blend
  double projection_ns = 0;  ///< divergence, multigrid solve, pressure correction
  double rest_ns = 0;        ///< boundary conditions, copies, CFL and health check
  long steps = 0;
  long vcycles = 0;  ///< V-cycles over all projections
};

class Flow {
 public:
  /// Flow(params, body): allocate every field (nothing is allocated later), set u = (U, 0),
  /// p = 0, t = 0 and measure the body (may be null: no body).
  explicit Flow(const FlowParams& params, std::shared_ptr<const Body> body = nullptr);

  /// set_velocity(f): u(x) = f(x) at every face (initial conditions), then boundary conditions.
  void set_velocity(const std::function<Vec2(Vec2)>& f);
  /// set_pressure(f): p(x) = f(x) at every cell centre (warm start of the first solve; tests).
  void set_pressure(const std::function<double(Vec2)>& f);
  /// set_body(body): replace the body and measure it at the current time.
  void set_body(std::shared_ptr<const Body> body);
  /// remeasure(): measure the body again at the current time (after user code moved its parts).
  void remeasure();

  /// step(dt): one Heun predictor–corrector BDIM step of length dt (physical time units):
  ///   u' = P₁[B(uⁿ + dt R(uⁿ))],  uⁿ⁺¹ = P½[½(u' + B(uⁿ + dt R(u')))],  R = −∇·(uu) + ν∇²u,
  ///   B(u*) = V + μ0 (u* − V) + μ1 ∂n(u* − V), P_w the μ0-weighted projection with step w·dt.
  /// Returns NonFinite / VelocityLimit instead of aborting; the state is then undefined.
  FlowStatus step(double dt);
  /// advance_to(t_end, max_dt): equal sub-steps, each within the CFL limit and at most max_dt long, until
  /// time() == t_end (exactly).
  FlowStatus advance_to(double t_end, double max_dt = std::numeric_limits<double>::infinity());
  /// advance(dt_max): advance_to(time() + dt_max); dt_max is the caller's control interval.
  FlowStatus advance(double dt_max) { return advance_to(t_ + dt_max); }
  /// cfl_dt() = the CFL time step for the current velocity (physical time units).
  double cfl_dt() const { return dt_cfl_g_ * h_; }

  /// time() = simulated time; steps() = time steps taken; params() = the construction parameters;
  /// h() = cell size 1/cells_per_length; timers() = accumulated time split of the steps (StepTimers).
  double time() const { return t_; }
  long steps() const { return timers_.steps; }
  const FlowParams& params() const { return prm_; }
  double h() const { return h_; }
  const StepTimers& timers() const { return timers_; }
  /// last_poisson() = result of the last multigrid solve (corrector projection).
  const MultiLevelPoisson::Result& last_poisson() const { return last_pois_; }
  /// body() = the immersed body (may be null).
  const Body* body() const { return body_.get(); }

  /// loads(part, about) = pressure and viscous force, moment about `about` and power of one part,
  /// from kernel-weighted sums over cells near the part: F_p = −Σ p n kern(d) Δx and
  /// F_v = Σ τ_w t kern(d) Δx with the wall shear τ_w fitted to the velocity outside the BDIM band
  /// (ViscousStress::BandEdge: Σ 2ν S·n kern(d − ε) Δx; d in cells; see forces.cpp). Each cell counts for the
  /// nearest part only, so the parts' loads add up to the union's and hidden (overlapping) surface is
  /// skipped. Uses the flow's row scratch (and its threads): call it from one thread at a time.
  /// The pressure part (and each traction's power) uses the body at loads_time(); the wall shear reads the
  /// velocity field at time(). `about` should be a point at loads_time().
  PartLoads loads(int part, Vec2 about) const;
  /// loads_time() = the body's time in loads(): time() − ½ last dt (LoadTime::MidStep), or time().
  double loads_time() const { return prm_.load_time == LoadTime::MidStep ? t_ - 0.5 * dt_last_ : t_; }
  /// total_loads(about) = the sum of loads(k, about) over all parts.
  PartLoads total_loads(Vec2 about) const;

  /// load_integrals()[k] = time integrals of part k's loads since the last reset, each sub-step's
  /// loads() times its dt (needs params.integrate_loads; flow.cpp says why not the trapezoid):
  /// pressure_force/viscous_force hold ∫F dt (impulse), moment ∫M dt about the domain origin, power ∫P dt
  /// (work done on the fluid).
  const std::vector<PartLoads>& load_integrals() const { return integrals_; }
  /// reset_load_integrals(): zero the integrals (e.g. at the start of a control step).
  void reset_load_integrals();

  /// pressure_at(x) = bilinear interpolation of the cell-centred pressure (kinematic, no offset).
  double pressure_at(Vec2 x) const;
  /// velocity_at(x) = bilinear interpolation of the staggered velocity components.
  Vec2 velocity_at(Vec2 x) const;
  /// vorticity_cell(i, j) = ω = ∂v/∂x − ∂u/∂y at the centre of interior cell (i, j) (units U/L).
  double vorticity_cell(int i, int j) const;
  /// Cell-centre values of interior cell (i, j), 0-based.
  double pressure_cell(int i, int j) const { return p_[lay_.cell(i, j)]; }
  Vec2 velocity_cell(int i, int j) const;
  double mu0_cell(int i, int j) const;
  /// cell_centre(i, j) = position of interior cell (i, j).
  Vec2 cell_centre(int i, int j) const {
    return {prm_.origin.x + (i + 0.5) * h_, prm_.origin.y + (j + 0.5) * h_};
  }
  /// Raw storage (for tests and writers): layout, u (x-faces), v (y-faces), p (cells).
  const Layout& layout() const { return lay_; }
  const Field& u() const { return u_[0]; }
  const Field& v() const { return u_[1]; }
  const Field& p() const { return p_; }
  /// The state that determines the flow's future (velocity, pressure warm start, time, CFL step), for
  /// caching a developed flow: restore(snapshot()) on a Flow built with the same parameters and body
  /// continues bit for bit as the original would. restore throws std::invalid_argument on a size mismatch.
  struct Snapshot {
    int nx = 0, ny = 0;
    double t = 0, dt_cfl_g = 0;
    std::vector<float> u, v, p;
  };
  Snapshot snapshot() const;
  void restore(const Snapshot& s);
  /// bytes() = memory held by fields and multigrid levels.
  std::size_t bytes() const;
  /// max_divergence() = max over interior cells of |∇·u| in grid units (U per cell), a check.
  double max_divergence() const;

 private:
  FlowParams prm_;
  std::shared_ptr<const Body> body_;
  Layout lay_;
  double h_, nu_g_;
  double t_ = 0, dt_cfl_g_ = 0.25;
  double dt_last_ = 0;  // the last step's dt (0 before the first and after a restore or set_body)
  std::array<Field, 2> u_, u0_, f_, V_, mu0_;
  std::array<std::array<Field, 2>, 2> mu1_;
  std::array<Field, 2> slip_, slip_arg_;  // the blend rate's band slip s and map argument (blend.cpp; τ > 0)
  // The exponential integrator's e^(−a) and (1 − e^(−a))/a a face, a = θ'(1 − μ0): set by a step's predictor,
  // reused by its other maps and its corrector (the same μ0 and θ').
  std::array<Field, 2> relax_decay_, relax_weight_;
  Field p_, sigma_;  // p_ is the multigrid solution: each projection warm-starts from the last
  std::unique_ptr<MultiLevelPoisson> pois_;
  MultiLevelPoisson::Result last_pois_;
  StepTimers timers_;
  std::vector<PartLoads> integrals_;  // sized in the constructor / set_body
  void accumulate_loads(double dt);
  ThreadPolicy threads_;     // from prm_.threads, prm_.parallel_min_cells (parallel.h)
  std::vector<float> flux_;  // 3 row buffers per thread: convection–diffusion fluxes, the CFL pass
  struct CflPart {           // one thread's share of the CFL and health pass
    float max = 0;
    bool bad = false;
  };
  std::vector<CflPart> cfl_parts_;                        // one per thread
  mutable std::vector<std::array<double, 7>> load_rows_;  // loads(): each row's partial sums
  // Index box of faces touched by the last measure (reset to fluid before the next).
  int band_i0_ = 0, band_i1_ = -1, band_j0_ = 0, band_j1_ = -1;
  bool px_, py_;

  // measure.cpp
  void measure(double t);
  // convection_diffusion.cpp: f_a = u0_a + dt R_a(q) − V_a over the interior faces of component a
  void conv_diff(const std::array<Field, 2>& q, double dt_g);
  // blend.cpp: the BDIM blend u = V + μ0 f + μ1·∂n f (or the corrector average); with a blend rate the
  // band's box takes V + slip_, which blend_rate relaxes from uⁿ − V
  void bdim_blend(bool corrector, double dt_g);
  void blend_rate(double dt_g, bool corrector);
  // boundary.cpp
  void apply_bc(std::array<Field, 2>& q) const;
  void exit_bc(double dt_g);
  // projection.cpp
  int project(double dt_g);
  // flow.cpp
  FlowStatus check_and_cfl();
  int face_range(int a, int dir, int& lo, int& hi) const;
  Vec2 face_pos(int a, int i, int j) const;
};

}  // namespace fishrl::cfd
