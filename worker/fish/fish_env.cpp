#include "fish_env.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fish_config_check.h"
#include "fish_geometry.h"
#include "period.h"
#include "spin_up_cache.h"
#include "wall_clearance.h"

namespace fishrl::fish {

FishEnv::FishEnv(const FishConfig& cfg, uint32_t max_steps, const EnvRuntime& runtime)
    : cfg_(cfg),
      max_steps_(max_steps),
      runtime_(runtime),
      g_(fish_geometry(cfg)),
      domain_{cfg.domain_length(), cfg.domain_width()},
      reward_(cfg, g_, domain_) {
  check_fish_config(cfg);
  if (runtime.flow_threads < 1 || runtime.flow_threads > cfd::kMaxThreads ||
      runtime.flow_parallel_min_cells < 0)
    throw std::invalid_argument("fish: flow threads must be 1.." + std::to_string(cfd::kMaxThreads) +
                                " (got " + std::to_string(runtime.flow_threads) +
                                ") and parallel_min_cells >= 0");
  // 13 sensors evenly spaced along the straight body's perimeter by arc length (upper side from the head tip
  // to the tail, then the lower side back), each attached to the link it sits on.
  const int n = 2000;
  std::vector<double> xs, ys, arc;
  const double t = cfg.thickness();
  auto yt = [t](double s) { return half_thickness(s, t); };
  for (int k = 0; k <= 2 * n; ++k) {
    const double u = k <= n ? double(k) / n : double(2 * n - k) / n;
    const double s = u * u;  // dense near the nose
    xs.push_back(s);
    ys.push_back(k <= n ? yt(s) : -yt(s));
  }
  arc.push_back(0);
  for (size_t k = 1; k < xs.size(); ++k)
    arc.push_back(arc.back() + std::hypot(xs[k] - xs[k - 1], ys[k] - ys[k - 1]));
  for (int i = 0; i < kSensors; ++i) {
    const double target = arc.back() * (i + 0.5) / kSensors;
    const size_t k = std::lower_bound(arc.begin(), arc.end(), target) - arc.begin();
    const double s = std::clamp(xs[std::min(k, xs.size() - 1)], 1e-6, 1.0 - 1e-6);
    const int link = std::min(2, int(s * 3));
    sensors_.push_back({link, s - section_start(link), k <= size_t(n) ? 1.0 : -1.0});
  }
}

cfd::Vec2 FishEnv::sensor_point(int i) const {
  const Sensor& sn = sensors_[i];
  const P2 p = point(g_, q_, sn.link, sn.a);
  const double th = q_.theta_rad[sn.link];
  const double half = half_thickness(section_start(sn.link) + sn.a, cfg_.thickness());
  // A fixed distance in L*, so that a sensor reads the same point of the flow on every grid.
  const double off = sn.side * (half + cfg_.sensor_offset());
  return {p.x - off * std::sin(th), p.y + off * std::cos(th)};
}

std::vector<cfd::Vec2> FishEnv::sensor_points() const {
  std::vector<cfd::Vec2> p;
  for (int i = 0; i < kSensors; ++i) p.push_back(sensor_point(i));
  return p;
}

std::vector<float> FishEnv::observe() {
  std::vector<float> o;
  for (double th : q_.theta_rad) o.push_back(float(th));
  for (double w : rates_.omega_rad) o.push_back(float(w));
  o.push_back(float(q_.y_links));
  if (cfg_.pressure_sensors()) {
    // Pressure has no fixed level in the projection: refer it to the free stream just inside the inlet.
    const double p_inf = flow_->pressure_at({0.05, cfg_.domain_width() / 2});
    for (int i = 0; i < kSensors; ++i)
      o.push_back(float(2.0 * (flow_->pressure_at(sensor_point(i)) - p_inf)));
  }
  return o;
}

std::vector<float> FishEnv::reset(uint64_t) {
  q_ = State{};
  rates_ = Rates{};
  last_delta_ = {0, 0, 0};
  steps_ = 0;
  record_.clear();
  motion_.clear();
  fish_ = std::make_unique<FishBody>(g_, cfg_.thickness());
  cfd::FlowParams fp;
  fp.nx = fish_grid_cells(cfg_.domain_length(), cfg_.resolution(), "domain_length");
  fp.ny = fish_grid_cells(cfg_.domain_width(), cfg_.resolution(), "domain_width");
  fp.cells_per_length = cfg_.resolution();
  fp.nu = cfd::FlowParams::nu_from_re(cfg_.reynolds());
  fp.cfl = cfg_.cfl();
  fp.eps = cfg_.eps();
  fp.blend_tau = cfg_.blend_tau();
  fp.blend_integrator = cfg_.blend_integrator() == FishConfig::EXPONENTIAL ? cfd::BlendIntegrator::Exponential
                                                                           : cfd::BlendIntegrator::Euler;
  fp.poisson_band_sweeps = int(cfg_.poisson_band_sweeps());
  fp.poisson_tol = cfg_.poisson_tol();
  fp.poisson_krylov = cfg_.poisson_krylov();
  fp.velocity_limit = cfg_.velocity_limit();
  fp.integrate_loads = true;
  fp.viscous_stress = cfg_.viscous_stress() == FishConfig::BAND_EDGE ? cfd::ViscousStress::BandEdge
                                                                     : cfd::ViscousStress::WallShear;
  fp.load_time = cfg_.load_time() == FishConfig::END ? cfd::LoadTime::End : cfd::LoadTime::MidStep;
  fp.threads = runtime_.flow_threads;
  fp.parallel_min_cells = runtime_.flow_parallel_min_cells;
  flow_ = std::make_unique<cfd::Flow>(fp, fish_->body());
  spin_up_source_ = "none";
  if (cfg_.spin_up_time() > 0) {
    const auto r = developed_flow(cfg_, [&] {
      spdlog::info("fish: spinning up the flow around the straight fish to t = {} ({} x {} cells)",
                   cfg_.spin_up_time(), fp.nx, fp.ny);
      const auto st = flow_->advance_to(cfg_.spin_up_time());
      if (st != cfd::FlowStatus::Ok)
        throw std::runtime_error(std::string("fish spin-up failed: ") + cfd::to_string(st) +
                                 "; lower env.fish.cfl or raise env.fish.resolution");
      return flow_->snapshot();
    });
    flow_->restore(r.snapshot);
    using S = SpinUpResult::Source;
    spin_up_source_ = r.source == S::Memory ? "memory" : r.source == S::Disk ? "disk" : "computed";
  }
  return observe();
}

StepResult FishEnv::step(std::span<const float> action) {
  std::array<double, 4> d;
  for (int i = 0; i < 4; ++i) d[i] = std::clamp(double(action[i]), double(-kMaxDelta), double(kMaxDelta));
  const double dt = cfg_.control_dt();
  for (int i = 0; i < 3; ++i) rates_.omega_rad[i] = d[i] / dt;
  rates_.ydot_links = d[3] / dt;
  const double t0 = flow_->time();
  fish_->set(t0, q_, rates_);
  flow_->remeasure();
  flow_->reset_load_integrals();
  const cfd::FlowStatus st = flow_->advance_to(t0 + dt, dt / cfg_.min_substeps());
  // Power each link puts into the fluid over the step, split by the rigid motion of its frame: P = -F.v_o -
  // M_o omega (F, M_o the fluid's load on the link about its moving origin o). v_o and omega are held over
  // the step, so the x and y parts are the solver's impulse times -v_o exactly, and the rotation part is the
  // rest of the solver's work integral; all three are sub-step integrals (step means), not end-of-step
  // samples.
  std::array<double, 3> px{}, py{}, prot{}, ptot{};
  const auto& li = flow_->load_integrals();
  for (int k = 0; k < 3; ++k) {
    const P2 v = point_velocity(g_, q_, rates_, k, 0.0);
    const cfd::Vec2 impulse = li[k].force();
    px[k] = -impulse.x * v.x / dt;
    py[k] = -impulse.y * v.y / dt;
    ptot[k] = li[k].power / dt;
    prot[k] = ptot[k] - px[k] - py[k];
  }
  split_ = {px, py, prot, ptot};
  for (int i = 0; i < 3; ++i) q_.theta_rad[i] += d[i];
  q_.y_links += d[3];
  ++steps_;

  StepResult r;
  const bool flow_ok = st == cfd::FlowStatus::Ok;
  double impulse_x = 0, impulse_y = 0, work = 0, impulse_x_p = 0, work_p = 0;
  for (int k = 0; k < 3; ++k) {
    const cfd::Vec2 f = li[k].force();
    impulse_x += -f.x;  // thrust: the upstream component of the force on the body
    impulse_y += f.y;
    work += li[k].power;
    impulse_x_p += -li[k].pressure_force.x;
    work_p += li[k].pressure_power;
    r.info["fx_" + std::to_string(k)] = float(f.x / dt);
    r.info["fy_" + std::to_string(k)] = float(f.y / dt);
    r.info["power_" + std::to_string(k)] = float(li[k].power / dt);
    r.info["power_x_" + std::to_string(k)] = float(px[k]);
    r.info["power_y_" + std::to_string(k)] = float(py[k]);
    r.info["power_rot_" + std::to_string(k)] = float(prot[k]);
  }
  if (!flow_ok) {
    // A diverged flow's loads are not numbers: the step ends the episode with its penalty only, and no
    // non-finite value reaches a frame (the learner would reject the episode, and a rerun diverges again).
    impulse_x = impulse_y = work = impulse_x_p = work_p = 0;
    for (auto& [k, v] : r.info) v = 0.f;
    split_ = {};
  }
  record_.push_back({impulse_x, impulse_y, work, impulse_x_p, work_p});
  StepOutcome outcome{st, impulse_x, work, impulse_x_p, work_p, q_, {}};
  for (int i = 0; i < 3; ++i) {
    outcome.ddtheta_rad[i] = d[i] - last_delta_[i];
    last_delta_[i] = d[i];
  }
  const StepReward sr = reward_.step(outcome);
  const std::string& why = sr.early_stop;
  const RewardTerms& t = sr.terms;
  r.reward = t.total();
  r.reward_terms = {{"thrust", float(t.thrust)}, {"work", float(t.work)},       {"posture", float(t.posture)},
                    {"accel", float(t.accel)},   {"lateral", float(t.lateral)}, {"early", float(t.early)}};
  r.info["thrust"] = float(impulse_x / dt);
  r.info["lateral"] = float(impulse_y / dt);
  r.info["power"] = float(work / dt);
  r.info["thrust_pressure"] = float(impulse_x_p / dt);
  r.info["power_pressure"] = float(work_p / dt);
  motion_.push_back({q_.theta_rad[0], q_.theta_rad[1], q_.theta_rad[2], q_.y_links});
  r.terminated = !why.empty();
  r.early_stop = why;
  r.truncated = !r.terminated && steps_ >= max_steps_;
  r.obs = st == cfd::FlowStatus::Ok ? observe() : std::vector<float>(obs_dim(), 0.f);
  return r;
}

std::map<std::string, double> FishEnv::episode_metrics() const {
  if (record_.empty()) return {};
  const double dt = cfg_.control_dt();
  // Coefficients of steps [a, b): c = 1, L = L*, so C = F / (1/2 rho U^2 L) = 2 x the mean.
  // The headline ct/cp/eta use the reward's loads (env.fish.reward_loads); _total and _pressure say both.
  const bool pressure_only = cfg_.reward_loads() == FishConfig::PRESSURE;
  auto coeffs = [&](std::size_t a, std::size_t b, const std::string& suffix,
                    std::map<std::string, double>& m) {
    double fx = 0, fy = 0, w = 0, fxp = 0, wp = 0;
    for (std::size_t k = a; k < b; ++k) {
      const StepRecord& s = record_[k];
      fx += s.impulse_x, fy += s.impulse_y, w += s.work, fxp += s.impulse_x_p, wp += s.work_p;
    }
    const double t = double(b - a) * dt;
    auto eta = [](double ct, double cp) { return cp > 0 ? ct / cp : 0.0; };
    const double ct = 2 * fx / t, cl = 2 * fy / t, cp = 2 * w / t, ctp = 2 * fxp / t, cpp = 2 * wp / t;
    m["ct_total" + suffix] = ct, m["cp_total" + suffix] = cp, m["eta_total" + suffix] = eta(ct, cp);
    m["ct_pressure" + suffix] = ctp, m["cp_pressure" + suffix] = cpp,
                      m["eta_pressure" + suffix] = eta(ctp, cpp);
    m["ct" + suffix] = pressure_only ? ctp : ct;
    m["cp" + suffix] = pressure_only ? cpp : cp;
    m["eta" + suffix] = pressure_only ? eta(ctp, cpp) : eta(ct, cp);
    m["cl" + suffix] = cl;
  };
  std::map<std::string, double> m;
  const std::size_t n = record_.size();
  const double f = dominant_frequency(motion_, dt);
  const Window w = whole_period_window(n, dt, f, int(cfg_.transient_periods()));
  coeffs(w.first_step, n, "", m);
  coeffs(0, n, "_episode", m);
  m["st"] = f;  // St = L* / (T U) with L* = U = 1
  m["window_periods"] = w.periods;
  m["window_t0"] = double(w.first_step) * dt;
  if (w.periods >= 2) {
    const auto per = std::size_t(std::lround(1.0 / (f * dt)));
    double a = 0, b = 0;
    auto fx = [&](std::size_t k) { return pressure_only ? record_[k].impulse_x_p : record_[k].impulse_x; };
    for (std::size_t k = n - per; k < n; ++k) a += fx(k);
    for (std::size_t k = n - 2 * per; k < n - per; ++k) b += fx(k);
    m["ct_last_period"] = 2 * a / (double(per) * dt);
    m["ct_previous_period"] = 2 * b / (double(per) * dt);
  }
  return m;
}

}  // namespace fishrl::fish
