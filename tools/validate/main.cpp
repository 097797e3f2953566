// fishrl-validate CASE [--resolution N] [--re RE] [--threads N] [...]: runs one validation case of the BDIM
// solver and prints one JSON object with its figures. Cases: taylor-green, poisson, cylinder,
// added-mass, pitching-foil (add --convergence or --zero-thrust for the appendix-A tables), heaving-cylinder.
// --threads runs the solver on N threads: the same figures bit for bit, only wall_s changes.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>

#include "cases.h"
#include "cfd/grid.h"
#include "cfd/openmp_spin.h"

using namespace fishrl::validate;

namespace {
std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fishrl-validate: BDIM solver validation cases, one JSON object on stdout"};
  std::string which;
  int resolution = 0;
  double re = 0, t_end = 0, t_stats = -1, domain_x = 0, domain_y = 0, cfl = 0, eps = 0, sr = 0.3, ad = 2.0,
         cycles = 0;
  std::string series;
  std::string resolutions = "16,32,64,96,128", srs = "0.2,0.25,0.3,0.35,0.4,0.5";
  bool convergence = false, zero_thrust = false;
  int threads = 1;
  app.add_option("case", which,
                 "taylor-green | poisson | cylinder | added-mass | pitching-foil | heaving-cylinder")
      ->required();
  app.add_option("--resolution", resolution, "cells per the case's length (box, D, chord)");
  app.add_option("--re", re, "Reynolds number");
  app.add_option("--t-end", t_end, "simulated time (case units)");
  app.add_option("--t-stats", t_stats, "cylinder: start of the statistics window");
  app.add_option("--domain-x", domain_x, "cylinder: domain length in D");
  app.add_option("--domain-y", domain_y, "cylinder: domain height in D");
  app.add_option("--cfl", cfl, "CFL number");
  app.add_option("--eps", eps, "BDIM kernel half-width in cells");
  double blend_tau = -1;
  app.add_option(
         "--blend-tau", blend_tau,
         "cylinder, pitching-foil: BDIM band relaxation time in h/U (FlowParams::blend_tau; 0: a full "
         "relaxation every step)")
      ->check(CLI::Range(0.0, 100.0));
  std::string blend_integrator = "default";
  app.add_option("--blend-integrator", blend_integrator,
                 "cylinder, pitching-foil: how the band's relaxation is integrated, euler (the default) or "
                 "exponential (FlowParams::blend_integrator; the same steady flow)")
      ->check(CLI::IsMember({"default", "euler", "exponential"}));
  int band_sweeps = -1;
  app.add_option("--band-sweeps", band_sweeps,
                 "cylinder, pitching-foil: smoother sweeps over the body's band after each V-cycle "
                 "(FlowParams::poisson_band_sweeps; 0: none, as before session 12)")
      ->check(CLI::Range(0, 64));
  app.add_option("--sr", sr, "pitching-foil: Sr = f D / U");
  app.add_option("--ad", ad, "pitching-foil: A_D = peak-to-peak TE excursion / D");
  app.add_option("--cycles", cycles, "pitching-foil: pitching cycles simulated");
  app.add_option("--resolutions", resolutions,
                 "convergence table / taylor-green resolutions, comma-separated");
  app.add_option("--srs", srs, "zero-thrust table: Sr values, comma-separated");
  app.add_option("--series", series, "cylinder: write the force time series to this file");
  double cv_box = 0;
  app.add_option(
         "--cv-box", cv_box,
         "cylinder: control volume [-B, 2B] x [-B, B] D about the centre for the momentum-balance C_D")
      ->check(CLI::Range(0.6, 100.0));
  std::string viscous_stress = "wall-shear";
  app.add_option(
         "--viscous-stress", viscous_stress,
         "cylinder, pitching-foil: the loads' viscous traction, wall-shear (default) or band-edge (before "
         "issue 12, FlowParams::viscous_stress)")
      ->check(CLI::IsMember({"wall-shear", "band-edge"}));
  double poisson_tol = 0;
  app.add_option("--poisson-tol", poisson_tol,
                 "cylinder, pitching-foil: rms divergence residual per cell the projection stops at "
                 "(FlowParams::poisson_tol)")
      ->check(CLI::Range(1e-12, 1.0));
  std::string poisson_solver = "default";
  app.add_option(
         "--poisson-solver", poisson_solver,
         "cylinder, pitching-foil: krylov (the default: conjugate gradients preconditioned by a V-cycle) "
         "or vcycles (plain V-cycles, as before session 13; FlowParams::poisson_krylov)")
      ->check(CLI::IsMember({"default", "krylov", "vcycles"}));
  std::string load_time = "default";
  app.add_option("--load-time", load_time,
                 "pitching-foil, heaving-cylinder: the body's time in the loads, mid-step or end "
                 "(FlowParams::load_time)")
      ->check(CLI::IsMember({"default", "mid-step", "end"}));
  std::string output;
  app.add_option("--output", output, "cylinder, pitching-foil: write OUTPUT.vti and OUTPUT.png at the end");
  app.add_option("--threads", threads,
                 "flow-solver threads, 1..256 (default 1); the figures are bit-identical for every count")
      ->check(CLI::Range(1, fishrl::cfd::kMaxThreads));
  int steps_per_period = 0;
  double amplitude = 0, frequency = 0;
  app.add_option("--steps-per-period", steps_per_period, "heaving-cylinder: fixed time steps per period")
      ->check(CLI::Range(4, 100000));
  app.add_option("--amplitude", amplitude, "heaving-cylinder: heave amplitude A in D");
  app.add_option("--frequency", frequency, "heaving-cylinder: heave frequency in U/D");
  app.add_flag("--convergence", convergence, "pitching-foil: C_T and eta over --resolutions");
  app.add_flag("--zero-thrust", zero_thrust, "pitching-foil: A_D of zero thrust over --srs");
  CLI11_PARSE(app, argc, argv);
  fishrl::cfd::short_openmp_spin(argv, threads);

  // The overrides every grid case takes (threads, and --resolution / --re when given).
  auto set_common = [&](auto& o) {
    o.threads = threads;
    if (resolution > 0) o.resolution = resolution;
    if (re > 0) o.re = re;
  };
  auto set_blend_integrator = [&](fishrl::cfd::BlendIntegrator& b) {
    if (blend_integrator != "default")
      b = blend_integrator == "exponential" ? fishrl::cfd::BlendIntegrator::Exponential
                                            : fishrl::cfd::BlendIntegrator::Euler;
  };
  auto set_load_time = [&](fishrl::cfd::LoadTime& lt) {
    if (load_time != "default")
      lt = load_time == "end" ? fishrl::cfd::LoadTime::End : fishrl::cfd::LoadTime::MidStep;
  };
  // A bad option value (a grid the multigrid cannot coarsen, say) is a message and exit 2, not an abort.
  try {
    Json out;
    if (which == "taylor-green") {
      TaylorGreenOptions o;
      o.threads = threads;
      if (app.count("--resolutions")) {
        o.resolutions.clear();
        for (double r : parse_list(resolutions)) o.resolutions.push_back(int(r));
      } else if (resolution > 0) {
        o.resolutions = {resolution, 2 * resolution, 4 * resolution};
      }
      if (re > 0) o.re = re;
      if (t_end > 0) o.t_end = t_end;
      if (cfl > 0) o.cfl = cfl;
      out = run_taylor_green(o).json;
    } else if (which == "poisson") {
      PoissonOptions o;
      o.threads = threads;
      if (resolution > 0) o.n = resolution;
      out = run_poisson(o).json;
    } else if (which == "cylinder") {
      CylinderOptions o;
      set_common(o);
      if (t_end > 0) o.t_end = t_end;
      if (t_stats >= 0) o.t_stats = t_stats;
      if (domain_x > 0) o.domain_x = domain_x;
      if (domain_y > 0) o.domain_y = domain_y;
      if (cfl > 0) o.cfl = cfl;
      if (eps > 0) o.eps = eps;
      if (blend_tau >= 0) o.blend_tau = blend_tau;
      set_blend_integrator(o.blend_integrator);
      if (band_sweeps >= 0) o.band_sweeps = band_sweeps;
      if (poisson_tol > 0) o.poisson_tol = poisson_tol;
      if (poisson_solver != "default") o.krylov = poisson_solver == "krylov";
      if (viscous_stress == "band-edge") o.viscous_stress = fishrl::cfd::ViscousStress::BandEdge;
      if (cv_box > 0) o.cv_box = cv_box;
      o.series = series;
      o.output = output;
      out = run_cylinder(o).json;
    } else if (which == "added-mass") {
      AddedMassOptions o;
      set_common(o);
      out = run_added_mass(o).json;
    } else if (which == "heaving-cylinder") {
      HeaveOptions o;
      set_common(o);
      if (steps_per_period > 0) o.steps_per_period = steps_per_period;
      if (amplitude > 0) o.amplitude = amplitude;
      if (frequency > 0) o.frequency = frequency;
      if (cycles > 0) o.cycles = cycles;
      if (viscous_stress == "band-edge") o.viscous_stress = fishrl::cfd::ViscousStress::BandEdge;
      set_load_time(o.load_time);
      out = run_heaving_cylinder(o).json;
    } else if (which == "pitching-foil") {
      FoilOptions o;
      set_common(o);
      if (cfl > 0) o.cfl = cfl;
      if (eps > 0) o.eps = eps;
      if (blend_tau >= 0) o.blend_tau = blend_tau;
      set_blend_integrator(o.blend_integrator);
      if (band_sweeps >= 0) o.band_sweeps = band_sweeps;
      if (viscous_stress == "band-edge") o.viscous_stress = fishrl::cfd::ViscousStress::BandEdge;
      if (cycles > 0) o.cycles = cycles;
      set_load_time(o.load_time);
      if (poisson_tol > 0) o.poisson_tol = poisson_tol;
      if (poisson_solver != "default") o.krylov = poisson_solver == "krylov";
      o.sr = sr, o.ad = ad;
      o.output = output;
      if (convergence) {
        std::vector<Json> rows;
        for (double r : parse_list(resolutions)) {
          FoilOptions q = o;
          q.resolution = int(r);
          rows.push_back(run_pitching_foil(q).json);
          std::fprintf(stderr, "%s\n", rows.back().str().c_str());
        }
        out.add("case", "pitching-foil-convergence")
            .add("sr", o.sr)
            .add("ad", o.ad)
            .add("re", o.re)
            .add("rows", rows);
      } else if (zero_thrust) {
        std::vector<Json> rows;
        for (double s : parse_list(srs)) {
          FoilOptions q = o;
          q.sr = s;
          const ZeroThrust z = find_zero_thrust(q, 0.25, 4.0, 8);
          rows.push_back(Json()
                             .add("sr", z.sr)
                             .add("ad_zero_thrust", z.ad)
                             .add("st_a", z.st_a)
                             .add("bracketed", z.bracketed)
                             .add("evaluations", z.evaluations));
          std::fprintf(stderr, "%s\n", rows.back().str().c_str());
        }
        out.add("case", "pitching-foil-zero-thrust")
            .add("resolution", o.resolution)
            .add("re", o.re)
            .add("rows", rows);
      } else {
        out = run_pitching_foil(o).json;
      }
    } else {
      std::fprintf(stderr, "unknown case '%s'\n", which.c_str());
      return 2;
    }
    out.add("threads", threads);
    std::printf("%s\n", out.str().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fishrl-validate %s: %s\n", which.c_str(), e.what());
    return 2;
  }
}
