// Flow: construction, the Heun step, sub-stepping, CFL and health checks.
#include "cfd/flow.h"

#include <time.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cfd/parallel.h"
#include "cfd/reduce.h"

namespace fishrl::cfd {
namespace {
// The step timers' clock (see StepTimers): this thread's CPU time with one thread, wall time with several.
struct Clock {
  clockid_t id;
  explicit Clock(int threads) : id(threads > 1 ? CLOCK_MONOTONIC : CLOCK_THREAD_CPUTIME_ID) {}
  double now() const {
    timespec ts;
    clock_gettime(id, &ts);
    return double(ts.tv_sec) * 1e9 + double(ts.tv_nsec);
  }
  double ns_since(double& t0) const {
    const double t1 = now();
    const double ns = t1 - t0;
    t0 = t1;
    return ns;
  }
};
}  // namespace

const char* to_string(FlowStatus s) {
  switch (s) {
    case FlowStatus::Ok:
      return "ok";
    case FlowStatus::NonFinite:
      return "non-finite";
    case FlowStatus::VelocityLimit:
      return "velocity-limit";
  }
  return "?";
}

Flow::Flow(const FlowParams& params, std::shared_ptr<const Body> body)
    : prm_(params), body_(std::move(body)), lay_(params.nx, params.ny, 2) {
  if (prm_.nx < 8 || prm_.ny < 8 || prm_.cells_per_length <= 0 || prm_.nu < 0 || prm_.cfl <= 0 ||
      prm_.eps <= 0 || !(prm_.blend_tau >= 0) || prm_.poisson_band_sweeps < 0)
    throw std::invalid_argument(
        "FlowParams: need nx, ny >= 8, cells_per_length > 0, nu >= 0, cfl > 0, eps > 0, blend_tau >= 0, "
        "poisson_band_sweeps >= 0");
  if (prm_.threads < 1 || prm_.threads > kMaxThreads || prm_.parallel_min_cells < 0)
    throw std::invalid_argument("FlowParams: threads must be 1.." + std::to_string(kMaxThreads) + " (got " +
                                std::to_string(prm_.threads) + ") and parallel_min_cells >= 0");
  threads_ = {prm_.threads, prm_.parallel_min_cells};
  h_ = 1.0 / prm_.cells_per_length;
  nu_g_ = prm_.nu / h_;
  px_ = prm_.bx == BoundaryX::Periodic;
  py_ = prm_.by == BoundaryY::Periodic;
  const std::size_t n = lay_.size();
  for (int a = 0; a < 2; ++a) {
    u_[a].assign(n, 0.f), u0_[a].assign(n, 0.f), f_[a].assign(n, 0.f), V_[a].assign(n, 0.f);
    mu0_[a].assign(n, 1.f);
    mu1_[a][0].assign(n, 0.f), mu1_[a][1].assign(n, 0.f);
    if (prm_.blend_tau > 0) slip_[a].assign(n, 0.f), slip_arg_[a].assign(n, 0.f);
    if (prm_.blend_tau > 0 && prm_.blend_integrator == BlendIntegrator::Exponential)
      relax_decay_[a].assign(n, 1.f), relax_weight_[a].assign(n, 1.f);
  }
  p_.assign(n, 0.f), sigma_.assign(n, 0.f);
  // Non-periodic domain faces carry no pressure coupling (Neumann for p).
  const int G = lay_.g;
  for (int j = 0; j < lay_.sy; ++j) {
    if (!px_) mu0_[0][j * lay_.sx + G] = 0.f, mu0_[0][j * lay_.sx + G + lay_.nx] = 0.f;
  }
  for (int i = 0; i < lay_.sx; ++i) {
    if (!py_) mu0_[1][G * lay_.sx + i] = 0.f, mu0_[1][(G + lay_.ny) * lay_.sx + i] = 0.f;
  }
  flux_.assign(std::size_t(3 * prm_.threads) * (lay_.sx + 2), 0.f);
  cfl_parts_.assign(std::size_t(prm_.threads), CflPart{});
  load_rows_.assign(std::size_t(lay_.ny), {});
  pois_ = std::make_unique<MultiLevelPoisson>(lay_, px_, py_, mu0_[0].data(), mu0_[1].data(), p_.data(),
                                              sigma_.data(), threads_);
  pois_->band_sweeps = prm_.poisson_band_sweeps;
  pois_->krylov = prm_.poisson_krylov;
  if (pois_->levels() < 3)
    throw std::invalid_argument(
        "FlowParams: nx and ny must be a·2^n with at least 3 multigrid levels (e.g. 576 x 288)");
  std::fill(u_[0].begin(), u_[0].end(), float(prm_.inflow_u));
  apply_bc(u_);
  measure(0.0);
  pois_->update();
  check_and_cfl();
  reset_load_integrals();
}

void Flow::reset_load_integrals() {
  const int n = body_ ? body_->num_parts() : 0;
  integrals_.assign(std::size_t(n), PartLoads{});
}

// One load per sub-step times its dt: ∫ ≈ Σ L_n dt_n. The projection's pressure is the sub-step's
// impulse over dt (it makes that step's velocity divergence-free around that step's body), so each
// sub-step's load comes from that pressure, with the body placed at the middle of the step by default
// (LoadTime::MidStep: a midpoint rule; LoadTime::End, the right endpoint, read the power half a step late).
// (The trapezoid rule also took the previous step's pressure on the body re-posed for the next control
// step. Under a motion that reverses every control step, that pressure is the reversal's impulse, and the
// displaced body rectified it into a mean thrust at no net work: C_T 1.35 at C_P 0.02, Froude efficiency
// 65, learned by TPPO on the 16-cell grid.)
void Flow::accumulate_loads(double dt) {
  for (std::size_t k = 0; k < integrals_.size(); ++k) {
    const PartLoads l = loads(int(k), {0, 0});
    PartLoads& I = integrals_[k];
    I.pressure_force += dt * l.pressure_force;
    I.viscous_force += dt * l.viscous_force;
    I.moment += dt * l.moment;
    I.power += dt * l.power;
    I.pressure_power += dt * l.pressure_power;
  }
}

void Flow::set_velocity(const std::function<Vec2(Vec2)>& fn) {
  for (int j = 0; j < lay_.sy; ++j)
    for (int i = 0; i < lay_.sx; ++i) {
      const int k = lay_.at(i, j);
      u_[0][k] = float(fn(face_pos(0, i, j)).x);
      u_[1][k] = float(fn(face_pos(1, i, j)).y);
    }
  apply_bc(u_);
  check_and_cfl();
}

void Flow::set_pressure(const std::function<double(Vec2)>& fn) {
  for (int j = 0; j < lay_.ny; ++j)
    for (int i = 0; i < lay_.nx; ++i) p_[lay_.cell(i, j)] = float(fn(cell_centre(i, j)));
}

void Flow::set_body(std::shared_ptr<const Body> body) {
  body_ = std::move(body);
  dt_last_ = 0;
  remeasure();
  reset_load_integrals();
}

// Stored-index range [lo, hi) of the faces of component a updated by the scheme, along `dir`.
int Flow::face_range(int a, int dir, int& lo, int& hi) const {
  const int G = lay_.g, n = dir == 0 ? lay_.nx : lay_.ny;
  const bool periodic = dir == 0 ? px_ : py_;
  lo = (a == dir && !periodic) ? G + 1 : G;
  hi = G + n;
  return hi - lo;
}

FlowStatus Flow::step(double dt) {
  const Clock clock(threads_.count);
  auto ns_since = [&](double& t) { return clock.ns_since(t); };
  double t0 = clock.now();
  const double dt_g = dt / h_;
  const double t1 = t_ + dt;
  if (body_ && prm_.remeasure) {
    // The coefficients change only on the faces of the last band (reset to fluid) and the new one.
    const int bi0 = band_i0_, bi1 = band_i1_, bj0 = band_j0_, bj1 = band_j1_;
    measure(t1);
    const bool had = bi1 >= bi0 && bj1 >= bj0, has = band_i1_ >= band_i0_ && band_j1_ >= band_j0_;
    if (had || has) {
      const int G = lay_.g;
      const int i0 = has ? (had ? std::min(bi0, band_i0_) : band_i0_) : bi0;
      const int i1 = has ? (had ? std::max(bi1, band_i1_) : band_i1_) : bi1;
      const int j0 = has ? (had ? std::min(bj0, band_j0_) : band_j0_) : bj0;
      const int j1 = has ? (had ? std::max(bj1, band_j1_) : band_j1_) : bj1;
      pois_->update(i0 - G, i1 - G, j0 - G, j1 - G);
    }
  }
  timers_.measure_ns += ns_since(t0);
  for_rows(threads_, 0, lay_.sy, 2 * long(lay_.size()), [&](int ja, int jb, int) {
    for (int a = 0; a < 2; ++a)
      std::copy(u_[a].begin() + ja * lay_.sx, u_[a].begin() + jb * lay_.sx, u0_[a].begin() + ja * lay_.sx);
  });
  timers_.rest_ns += ns_since(t0);
  // Predictor.
  conv_diff(u0_, dt_g);
  bdim_blend(false, dt_g);
  timers_.momentum_ns += ns_since(t0);
  apply_bc(u_);
  if (!px_) exit_bc(dt_g);
  timers_.rest_ns += ns_since(t0);
  timers_.vcycles += project(dt_g);
  timers_.projection_ns += ns_since(t0);
  // Corrector.
  conv_diff(u_, dt_g);
  bdim_blend(true, dt_g);
  timers_.momentum_ns += ns_since(t0);
  apply_bc(u_);
  timers_.rest_ns += ns_since(t0);
  timers_.vcycles += project(0.5 * dt_g);
  timers_.projection_ns += ns_since(t0);
  t_ = t1;
  dt_last_ = dt;
  ++timers_.steps;
  const FlowStatus s = check_and_cfl();
  if (prm_.integrate_loads && s == FlowStatus::Ok) accumulate_loads(dt);
  timers_.rest_ns += ns_since(t0);
  return s;
}

FlowStatus Flow::advance_to(double t_end, double max_dt) {
  const double tol = 1e-12 * std::max(1.0, std::abs(t_end));
  while (t_ < t_end - tol) {
    const double remaining = t_end - t_;
    const double n = std::ceil(remaining / std::min(cfl_dt(), max_dt) - 1e-9);
    const double dt = n <= 1 ? remaining : remaining / n;
    const FlowStatus s = step(dt);
    if (n <= 1) t_ = t_end;
    if (s != FlowStatus::Ok) return s;
  }
  return FlowStatus::Ok;
}

// dt_g = cfl / (max_cell Σ outflow + 5 ν_g); NonFinite / VelocityLimit if a velocity is bad. A max and an
// "any" over rows: the threads' shares combine exactly in any order.
FlowStatus Flow::check_and_cfl() {
  const int sx = lay_.sx, nx = lay_.nx;
  const float lim = float(prm_.velocity_limit);
  std::fill(cfl_parts_.begin(), cfl_parts_.end(), CflPart{});
  for_rows(threads_, 0, lay_.ny, long(nx) * lay_.ny, [&](int ja, int jb, int t) {
    MaxCheck acc;
    float* __restrict out = flux_.data() + std::size_t(3 * t) * (sx + 2);
    for (int j = ja; j < jb; ++j) {
      const int k0 = lay_.cell(0, j);
      const float* __restrict u = u_[0].data() + k0;
      const float* __restrict v = u_[1].data() + k0;
      for (int i = 0; i < nx; ++i)
        out[i] =
            std::max(0.f, u[i + 1]) + std::max(0.f, -u[i]) + std::max(0.f, v[i + sx]) + std::max(0.f, -v[i]);
      acc.add(out, u, nx, lim);
      acc.add(out, v, nx, lim);
    }
    cfl_parts_[t] = {acc.max(), acc.any_bad()};
  });
  float fmax = 0;
  bool bad = false;
  for (const CflPart& c : cfl_parts_) fmax = c.max > fmax ? c.max : fmax, bad |= c.bad;
  if (bad) {
    for (int j = 0; j < lay_.ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int k = lay_.cell(i, j);
        if (!std::isfinite(u_[0][k]) || !std::isfinite(u_[1][k])) return FlowStatus::NonFinite;
      }
    return FlowStatus::VelocityLimit;
  }
  if (!std::isfinite(fmax)) return FlowStatus::NonFinite;
  dt_cfl_g_ = prm_.cfl / (double(fmax) + 5 * nu_g_ + 1e-12);
  if (prm_.blend_tau > 0) dt_cfl_g_ = std::min(dt_cfl_g_, kMaxBlendMaps * prm_.blend_tau);
  return FlowStatus::Ok;
}

std::size_t Flow::bytes() const {
  std::size_t b = 0;
  for (int a = 0; a < 2; ++a) {
    b += (u_[a].capacity() + u0_[a].capacity() + f_[a].capacity() + V_[a].capacity() + mu0_[a].capacity() +
          mu1_[a][0].capacity() + mu1_[a][1].capacity() + slip_[a].capacity() + slip_arg_[a].capacity()) *
         sizeof(float);
  }
  b += (p_.capacity() + sigma_.capacity()) * sizeof(float);
  for (int l = 0; l < pois_->levels(); ++l) {
    const std::size_t n = pois_->layout(l).size();
    b += (l == 0 ? 2 : 6) * n * sizeof(float);  // iD, r (+ Lx, Ly, x, b on coarse levels)
  }
  return b;
}

double Flow::max_divergence() const {
  const int sx = lay_.sx;
  double m = 0;
  for (int j = 0; j < lay_.ny; ++j)
    for (int i = 0; i < lay_.nx; ++i) {
      const int k = lay_.cell(i, j);
      m = std::max(m, double(std::abs((u_[0][k + 1] - u_[0][k]) + (u_[1][k + sx] - u_[1][k]))));
    }
  return m;
}

}  // namespace fishrl::cfd
