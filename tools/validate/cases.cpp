// Validation cases (see cases.h). Reference values are in ../shared/reference/validation-data.md.
#include "cases.h"

#include "control_volume.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "cfd/body.h"
#include "cfd/flow.h"
#include "cfd/kernel.h"
#include "cfd/multigrid.h"
#include "cfd/output.h"

namespace fishrl::validate {
using namespace fishrl::cfd;
namespace {
constexpr double kPi = std::numbers::pi;
double wall_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

// ---------------------------------------------------------------------------------------------
TaylorGreenResult run_taylor_green(const TaylorGreenOptions& o) {
  TaylorGreenResult res;
  const double k = 2 * kPi, nu = 1.0 / o.re;
  std::vector<Json> runs;
  for (int n : o.resolutions) {
    FlowParams p;
    p.threads = o.threads;
    p.nx = p.ny = n;
    p.cells_per_length = n;
    p.nu = nu;
    p.cfl = o.cfl;
    p.poisson_tol = o.poisson_tol;
    p.bx = BoundaryX::Periodic;
    p.by = BoundaryY::Periodic;
    Flow flow(p);
    flow.set_velocity([&](Vec2 x) {
      return Vec2{std::sin(k * x.x) * std::cos(k * x.y), -std::cos(k * x.x) * std::sin(k * x.y)};
    });
    const auto t0 = std::chrono::steady_clock::now();
    const FlowStatus s = flow.advance_to(o.t_end);
    const double F = std::exp(-2 * nu * k * k * o.t_end);
    double e2 = 0;
    const Layout& L = flow.layout();
    const double h = flow.h();
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int c = L.cell(i, j);
        const double xu = i * h, yu = (j + 0.5) * h, xv = (i + 0.5) * h, yv = j * h;
        const double eu = flow.u()[c] - std::sin(k * xu) * std::cos(k * yu) * F;
        const double ev = flow.v()[c] + std::cos(k * xv) * std::sin(k * yv) * F;
        e2 += eu * eu + ev * ev;
      }
    const double err = std::sqrt(e2 / (2.0 * n * n));
    res.errors.push_back(s == FlowStatus::Ok ? err : INFINITY);
    runs.push_back(Json()
                       .add("n", n)
                       .add("error_rms", err)
                       .add("steps", flow.steps())
                       .add("status", to_string(s))
                       .add("wall_s", wall_since(t0)));
  }
  res.min_order = INFINITY;
  for (std::size_t i = 0; i + 1 < res.errors.size(); ++i) {
    res.orders.push_back(std::log2(res.errors[i] / res.errors[i + 1]));
    res.min_order = std::min(res.min_order, res.orders.back());
  }
  res.json.add("case", "taylor-green")
      .add("re", o.re)
      .add("t_end", o.t_end)
      .add("cfl", o.cfl)
      .add("runs", runs)
      .add("orders", res.orders)
      .add("min_order", res.min_order);
  return res;
}

// ---------------------------------------------------------------------------------------------
namespace {
// Solve A x = b with A from face coefficients (Lx, Ly); b manufactured from x* = cos πx cos πy.
template <class T>
void poisson_problem(int n, bool with_body, double reduction, int max_cycles, int threads, int& cycles,
                     std::vector<double>& factors, double& final_red) {
  using Array = typename MultiLevelPoissonT<T>::Array;
  const Layout L(n, n, 1);
  Array Lx(L.size(), 0), Ly(L.size(), 0), x(L.size(), 0), b(L.size(), 0);
  const double R = n / 8.0, cx = n / 2.0 + 0.3, cy = n / 2.0 + 0.1;
  auto mu = [&](double fx, double fy) {
    return with_body ? T(mu0(std::hypot(fx - cx, fy - cy) - R, 1.0)) : T(1);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= n; ++i) Lx[L.cell(i, j)] = (i == 0 || i == n) ? T(0) : mu(i, j + 0.5);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i < n; ++i) Ly[L.cell(i, j)] = (j == 0 || j == n) ? T(0) : mu(i + 0.5, j);
  Array xs(L.size(), 0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      xs[L.cell(i, j)] = T(std::cos(kPi * (i + 0.5) / n) * std::cos(kPi * (j + 0.5) / n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int k = L.cell(i, j);
      b[k] = Lx[k] * (xs[k - 1] - xs[k]) + Lx[k + 1] * (xs[k + 1] - xs[k]) + Ly[k] * (xs[k - L.sx] - xs[k]) +
             Ly[k + L.sx] * (xs[k + L.sx] - xs[k]);
    }
  MultiLevelPoissonT<T> mg(L, false, false, Lx.data(), Ly.data(), x.data(), b.data(), {threads});
  // Relative tolerance: tol = reduction · r0 (r0 with x = 0 is rms(b)).
  MultiLevelPoisson::Result r = mg.solve(0.0, 0, 1.0);
  const double r0 = r.r0_rms;
  r = mg.solve(reduction * r0, max_cycles, 1.0);
  cycles = r.cycles;
  factors.clear();
  for (int c = 1; c <= r.cycles && c < 65; ++c) factors.push_back(mg.history()[c] / mg.history()[c - 1]);
  final_red = r.r_rms / r0;
}
}  // namespace

PoissonResult run_poisson(const PoissonOptions& o) {
  PoissonResult res;
  poisson_problem<double>(o.n, false, o.reduction, o.max_cycles, o.threads, res.cycles_plain,
                          res.factors_plain, res.reduction_plain);
  poisson_problem<double>(o.n, true, o.reduction, o.max_cycles, o.threads, res.cycles_body, res.factors_body,
                          res.reduction_body);
  // The same algorithm in float32 (the flow's storage): reports where round-off stops it.
  int cf = 0;
  std::vector<double> ff;
  double rf = 0;
  poisson_problem<float>(o.n, true, o.reduction, o.max_cycles, o.threads, cf, ff, rf);
  res.json.add("case", "poisson")
      .add("n", o.n)
      .add("target_reduction", o.reduction)
      .add("precision", "double")
      .add("plain", Json()
                        .add("cycles", res.cycles_plain)
                        .add("reduction", res.reduction_plain)
                        .add("factors", res.factors_plain))
      .add("circle", Json()
                         .add("cycles", res.cycles_body)
                         .add("reduction", res.reduction_body)
                         .add("factors", res.factors_body))
      .add("circle_float32", Json().add("cycles", cf).add("reduction", rf).add("factors", ff));
  return res;
}

// ---------------------------------------------------------------------------------------------
namespace {
// Mean period from upward zero crossings of (s − mean) over the samples (linear interpolation).
double mean_period(const std::vector<double>& t, const std::vector<double>& s) {
  double mean = 0;
  for (double v : s) mean += v;
  mean /= std::max<std::size_t>(1, s.size());
  std::vector<double> up;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const double a = s[i - 1] - mean, b = s[i] - mean;
    if (a < 0 && b >= 0) up.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
  }
  if (up.size() < 2) return INFINITY;
  return (up.back() - up.front()) / double(up.size() - 1);
}
}  // namespace

CylinderResult run_cylinder(const CylinderOptions& o) {
  CylinderResult res;
  FlowParams p;
  p.threads = o.threads;
  p.cells_per_length = o.resolution;
  p.nx = int(std::lround(o.domain_x * o.resolution));
  p.ny = int(std::lround(o.domain_y * o.resolution));
  p.nu = 1.0 / o.re;
  p.cfl = o.cfl;
  p.eps = o.eps;
  p.blend_tau = o.blend_tau;
  p.blend_integrator = o.blend_integrator;
  p.poisson_band_sweeps = o.band_sweeps;
  p.poisson_tol = o.poisson_tol;
  p.poisson_krylov = o.krylov;
  p.viscous_stress = o.viscous_stress;
  p.remeasure = false;
  const Vec2 c{o.x_centre, 0.5 * o.domain_y};
  Flow flow(p, make_fixed_circle(c, 1.0));
  // Break the symmetry: a transverse puff just behind the cylinder.
  flow.set_velocity([&](Vec2 x) {
    const double r2 = (x.x - c.x - 1.0) * (x.x - c.x - 1.0) + (x.y - c.y) * (x.y - c.y);
    return Vec2{1.0, 0.3 * std::exp(-r2)};
  });
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> ts, cd, cl, cdp, cv_out, cv_mom;
  // Wall-shear reconstructions of the viscous drag (control_volume.h): sample distances in cells from the
  // surface, pinned to no slip or not; "free cubic 1.5 2.5 3.5 4.5" is forces.cpp's at eps = 1.
  struct WallShearFit {
    const char* name;
    std::vector<double> d;
    bool no_slip;
  };
  const std::vector<WallShearFit> fits = {{"line 2", {2.0}, true},
                                          {"quadratic 1.5 2.5", {1.5, 2.5}, true},
                                          {"quadratic 1 2", {1, 2}, true},
                                          {"quadratic 2 3", {2, 3}, true},
                                          {"quadratic 1.5 3", {1.5, 3}, true},
                                          {"quadratic 2.5 3.5", {2.5, 3.5}, true},
                                          {"cubic 1 2 3", {1, 2, 3}, true},
                                          {"cubic 1.5 2.5 3.5", {1.5, 2.5, 3.5}, true},
                                          {"cubic 2 3 4", {2, 3, 4}, true},
                                          {"free quadratic 1.5 2.5 3.5", {1.5, 2.5, 3.5}, false},
                                          {"free quadratic 2 3 4", {2, 3, 4}, false},
                                          {"free cubic 1.5 2.5 3.5 4.5", {1.5, 2.5, 3.5, 4.5}, false}};
  std::vector<std::vector<double>> cdv_ws(fits.size());
  // The control volume: o.cv_box D around the centre (x from -cv_box to +2 cv_box: the near wake), the check
  // on the surface integral (control_volume.h).
  const ControlVolume box =
      control_volume_around(flow, {c.x - o.cv_box, c.y - o.cv_box}, {c.x + 2 * o.cv_box, c.y + o.cv_box});
  FlowStatus s = FlowStatus::Ok;
  const double sample_dt = 0.05;
  FILE* series = o.series.empty() ? nullptr : std::fopen(o.series.c_str(), "w");
  for (double t = sample_dt; t <= o.t_end + 1e-9; t += sample_dt) {
    s = flow.advance_to(t);
    if (s != FlowStatus::Ok) break;
    if (series) {
      const PartLoads l = flow.loads(0, c);
      std::fprintf(series, "%.4f %.6f %.6f %d %.3g\n", t, 2 * l.force().x, 2 * l.force().y,
                   flow.last_poisson().cycles, flow.last_poisson().r_max);
    }
    if (t >= o.t_stats) {
      const PartLoads l = flow.loads(0, c);
      ts.push_back(t);
      cd.push_back(2 * l.force().x);
      cdp.push_back(2 * l.pressure_force.x);
      cl.push_back(2 * l.force().y);
      cv_out.push_back(cv_outflux(flow, box).x);
      cv_mom.push_back(cv_momentum(flow, box).x);
      for (std::size_t f = 0; f < fits.size(); ++f)
        cdv_ws[f].push_back(2 * wall_shear_viscous_force(flow, 0, fits[f].d, fits[f].no_slip).x);
    }
  }
  if (series) std::fclose(series);
  if (!o.output.empty()) {
    write_vti(flow, o.output + ".vti");
    PngOptions po;
    po.pixels_per_cell = std::max(1, 48 / o.resolution);
    write_png(flow, o.output + ".png", po);
  }
  res.status = to_string(s);
  // Statistics over a whole number of periods: from the first to the last upward crossing.
  const double T = mean_period(ts, cl);
  res.st = 1.0 / T;
  double lo = INFINITY, hi = -INFINITY, m = 0, mp = 0, ms = 0;
  for (std::size_t i = 0; i < cl.size(); ++i) lo = std::min(lo, cl[i]), hi = std::max(hi, cl[i]);
  const std::size_t nwin =
      std::isfinite(T)
          ? std::min(cd.size(), std::size_t(std::floor((ts.back() - ts.front()) / T) * T / sample_dt))
          : cd.size();
  const std::size_t first = cd.size() - nwin;
  for (std::size_t i = first; i < cd.size(); ++i) m += cd[i], mp += cdp[i], ms += cl[i] * cl[i];
  res.cd_mean = nwin ? m / nwin : NAN;
  if (nwin >= 2) {
    double out = 0;
    for (std::size_t i = first; i < cd.size(); ++i) out += cv_out[i];
    const double dmdt = (cv_mom.back() - cv_mom[first]) / (ts.back() - ts[first]);
    res.cd_cv = 2 * (-out / double(nwin) - dmdt);
    for (std::size_t f = 0; f < fits.size(); ++f) {
      double a = 0;
      for (std::size_t i = first; i < cd.size(); ++i) a += cdv_ws[f][i];
      res.cd_viscous_ws.add(fits[f].name, a / double(nwin));
    }
  }
  res.cd_pressure = nwin ? mp / nwin : NAN;
  res.cl_rms = nwin ? std::sqrt(ms / nwin) : NAN;
  res.cl_amp = 0.5 * (hi - lo);
  res.cells = long(p.nx) * p.ny;
  res.steps = flow.steps();
  res.t_sim = flow.time();
  res.wall_s = wall_since(t0);
  res.json.add("case", "cylinder")
      .add("re", o.re)
      .add("resolution", o.resolution)
      .add("domain_x", o.domain_x)
      .add("domain_y", o.domain_y)
      .add("cfl", o.cfl)
      .add("eps", o.eps)
      .add("blend_tau", o.blend_tau)
      .add("blend_integrator", o.blend_integrator == BlendIntegrator::Exponential ? "exponential" : "euler")
      .add("band_sweeps", o.band_sweeps)
      .add("poisson_tol", o.poisson_tol)
      .add("poisson_solver", o.krylov ? "krylov" : "vcycles")
      .add("cd_mean", res.cd_mean)
      .add("cd_pressure", res.cd_pressure)
      .add("viscous_stress", o.viscous_stress == ViscousStress::BandEdge ? "band-edge" : "wall-shear")
      .add("cd_control_volume", res.cd_cv)
      .add("cd_viscous_wall_shear", res.cd_viscous_ws)
      .add("cv_box", o.cv_box)
      .add("cl_amp", res.cl_amp)
      .add("cl_rms", res.cl_rms)
      .add("st", res.st)
      .add("cells", res.cells)
      .add("steps", res.steps)
      .add("t_sim", res.t_sim)
      .add("t_stats", o.t_stats)
      .add("wall_s", res.wall_s)
      .add("status", res.status)
      .add("ns_per_cell_step", res.wall_s * 1e9 / double(res.cells) / double(std::max(1L, res.steps)));
  return res;
}

// ---------------------------------------------------------------------------------------------
AddedMassResult run_added_mass(const AddedMassOptions& o) {
  AddedMassResult res;
  FlowParams p;
  p.threads = o.threads;
  p.cells_per_length = o.resolution;
  p.nx = p.ny = int(std::lround(o.box * o.resolution));
  p.nu = 1.0 / o.re;
  p.inflow_u = 0.0;  // closed box: zero inflow, frozen exit
  auto body = std::make_shared<RigidBody>();
  auto motion = std::make_shared<HarmonicMotion>();
  motion->pivot0 = {0.5 * o.box + 0.3 / o.resolution, 0.5 * o.box + 0.1 / o.resolution};
  motion->acceleration = {1.0, 0.0};
  body->add(std::make_shared<Circle>(0.5), motion);
  Flow flow(p, body);
  flow.set_velocity([](Vec2) { return Vec2{0, 0}; });
  const auto t0 = std::chrono::steady_clock::now();
  double sp = 0, st = 0;
  int n = 0;
  for (double t = o.dt; t <= o.t1 + 1e-12; t += o.dt) {
    if (flow.advance_to(t) != FlowStatus::Ok) break;
    if (t >= o.t0 - 1e-12) {
      const PartLoads l = flow.loads(0, motion->pose(t).origin);
      sp += l.pressure_force.x, st += l.force().x, ++n;
    }
  }
  const double md = kPi * 0.25;  // ρ π R², R = ½
  res.ca = n ? -sp / n / md : NAN;
  res.ca_total = n ? -st / n / md : NAN;
  const double b = 0.5 * o.box, a = 0.5;
  res.ca_confined_theory = (b * b + a * a) / (b * b - a * a);  // concentric annulus estimate
  res.steps = flow.steps();
  res.wall_s = wall_since(t0);
  res.json.add("case", "added-mass")
      .add("resolution", o.resolution)
      .add("box", o.box)
      .add("ca", res.ca)
      .add("ca_with_viscous", res.ca_total)
      .add("ca_confinement_estimate", res.ca_confined_theory)
      .add("t0", o.t0)
      .add("t1", o.t1)
      .add("steps", res.steps)
      .add("wall_s", res.wall_s);
  return res;
}

// ---------------------------------------------------------------------------------------------
FoilResult run_pitching_foil(const FoilOptions& o) {
  FoilResult res;
  const double D = 0.16;  // NACA0016 thickness over chord
  const double f = o.sr / D;
  const double theta0 = std::asin(std::clamp(o.ad * D / 2.0, 0.0, 1.0));
  FlowParams p;
  p.threads = o.threads;
  p.cells_per_length = o.resolution;
  p.nx = 8 * o.resolution;
  p.ny = 4 * o.resolution;
  p.nu = 1.0 / o.re;
  p.cfl = o.cfl;
  p.eps = o.eps;
  p.blend_tau = o.blend_tau;
  p.blend_integrator = o.blend_integrator;
  p.poisson_band_sweeps = o.band_sweeps;
  p.viscous_stress = o.viscous_stress;
  p.load_time = o.load_time;
  p.poisson_tol = o.poisson_tol;
  p.poisson_krylov = o.krylov;
  auto body = std::make_shared<RigidBody>();
  auto motion = std::make_shared<HarmonicMotion>();
  motion->pivot0 = {2.0, 2.0 + 0.25 / o.resolution};
  motion->frequency = f;
  motion->pitch_amp = theta0;
  body->add(std::make_shared<NacaFoil>(1.0, 0.16, 0.0), motion);
  Flow flow(p, body);
  const auto t0 = std::chrono::steady_clock::now();
  const double T = 1.0 / f, t_end = o.cycles * T, t_avg = (o.cycles - o.avg_cycles) * T;
  const int per_cycle = 40;
  double sx = 0, sp = 0, sl2 = 0;
  int n = 0;
  FlowStatus s = FlowStatus::Ok;
  for (int k = 1; k <= int(std::lround(o.cycles * per_cycle)); ++k) {
    const double t = k * T / per_cycle;
    s = flow.advance_to(t);
    if (s != FlowStatus::Ok) break;
    if (t > t_avg + 1e-9) {
      const PartLoads l = flow.loads(0, motion->pose(flow.loads_time()).origin);
      sx += -l.force().x, sp += l.power, sl2 += l.force().y * l.force().y, ++n;
    }
  }
  res.status = to_string(s);
  if (!o.output.empty()) {
    write_vti(flow, o.output + ".vti");
    PngOptions po;
    po.pixels_per_cell = std::max(1, 96 / o.resolution);
    write_png(flow, o.output + ".png", po);
  }
  res.ct = n ? 2 * sx / n : NAN;
  res.cp = n ? 2 * sp / n : NAN;
  res.eta = res.ct / res.cp;
  res.cl_rms = n ? 2 * std::sqrt(sl2 / n) : NAN;
  res.cells = long(p.nx) * p.ny;
  res.steps = flow.steps();
  res.t_sim = flow.time();
  res.wall_s = wall_since(t0);
  (void)t_end;
  res.json.add("case", "pitching-foil")
      .add("resolution", o.resolution)
      .add("viscous_stress", o.viscous_stress == ViscousStress::BandEdge ? "band-edge" : "wall-shear")
      .add("load_time", o.load_time == LoadTime::MidStep ? "mid-step" : "end")
      .add("cfl", o.cfl)
      .add("blend_tau", o.blend_tau)
      .add("blend_integrator", o.blend_integrator == BlendIntegrator::Exponential ? "exponential" : "euler")
      .add("band_sweeps", o.band_sweeps)
      .add("poisson_tol", o.poisson_tol)
      .add("poisson_solver", o.krylov ? "krylov" : "vcycles")
      .add("re", o.re)
      .add("sr", o.sr)
      .add("ad", o.ad)
      .add("theta0_deg", theta0 * 180 / kPi)
      .add("ct", res.ct)
      .add("cp", res.cp)
      .add("eta", res.eta)
      .add("cl_rms", res.cl_rms)
      .add("cells", res.cells)
      .add("steps", res.steps)
      .add("t_sim", res.t_sim)
      .add("wall_s", res.wall_s)
      .add("status", res.status);
  return res;
}

ZeroThrust find_zero_thrust(FoilOptions o, double lo, double hi, int max_eval) {
  ZeroThrust z;
  z.sr = o.sr;
  auto ct = [&](double ad) {
    o.ad = ad;
    ++z.evaluations;
    return run_pitching_foil(o).ct;
  };
  double flo = ct(lo), fhi = ct(hi);
  z.bracketed = flo < 0 && fhi > 0;
  if (!z.bracketed) {
    z.ad = NAN;
    return z;
  }
  // Regula falsi (Illinois) on C_T(A_D).
  int side = 0;
  double ad = lo;
  while (z.evaluations < max_eval) {
    ad = (lo * fhi - hi * flo) / (fhi - flo);
    const double fm = ct(ad);
    if (fm < 0) {
      lo = ad, flo = fm;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = ad, fhi = fm;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
    if (hi - lo < 0.02) break;
  }
  z.ad = ad;
  z.st_a = z.sr * z.ad;
  return z;
}

}  // namespace fishrl::validate
