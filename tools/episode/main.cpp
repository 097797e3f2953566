// fishrl-episode: one fish episode run locally from a config and a trig gait; prints one JSON object.
//   fishrl-episode --config FILE [--resolution N] --gait A1,A2,A3,A4,OMEGA,P1,P2,P3,P4 [--csv FILE]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "acting_policy.h"
#include "config_load.h"
#include "env.h"
#include "log.h"

int main(int argc, char** argv) {
  CLI::App app{"fishrl-episode: run one fish episode locally and print its figures as JSON"};
  std::string config, gait_text, csv;
  uint32_t resolution = 0;
  app.add_option("--config", config, "RunConfig with env { fish { ... } }")->required();
  app.add_option("--resolution", resolution, "cells per fish length (overrides env.fish.resolution)");
  app.add_option("--gait", gait_text,
                 "A1,A2,A3,A4,OMEGA,P1,P2,P3,P4 (radians per step, L per step, rad/time)")
      ->required();
  app.add_option("--csv", csv,
                 "per-step CSV: q, actions, reward terms, per-link forces and power parts, pressures");
  CLI11_PARSE(app, argc, argv);
  fishrl::init_logging("episode", "warn");
  try {
    fishrl::RunConfig cfg = fishrl::load_config_file(config);
    if (!cfg.env().has_fish()) throw std::invalid_argument(config + ": env.fish is not set");
    if (resolution) cfg.mutable_env()->mutable_fish()->set_resolution(resolution);
    std::vector<double> g;
    std::stringstream ss(gait_text);
    for (std::string item; std::getline(ss, item, ',');) g.push_back(std::stod(item));
    if (g.size() != 9) throw std::invalid_argument("--gait needs 9 numbers: A1,A2,A3,A4,OMEGA,P1,P2,P3,P4");
    fishrl::TrigGait gait;
    for (int i = 0; i < 4; ++i) gait.add_amplitude(g[i]), gait.add_phase(g[5 + i]);
    gait.set_omega(g[4]);
    const auto t0 = std::chrono::steady_clock::now();
    auto env = fishrl::make_env(cfg.env());
    auto policy = fishrl::make_trig_gait(gait, env->act_dim(), env->action_low(), env->action_high());
    auto obs = env->reset(cfg.seed());
    std::ofstream out;
    if (!csv.empty()) out.open(csv);
    double ret = 0;
    uint32_t steps = 0;
    std::string early;
    bool header = false;
    for (bool done = false; !done; ++steps) {
      auto a = policy->act(obs, steps, steps * env->control_dt());
      auto r = env->step(a.action);
      ret += r.reward;
      if (out) {
        if (!header) {
          out << "step,t";
          for (size_t i = 0; i < obs.size(); ++i) out << ",obs_" << i;
          for (size_t i = 0; i < a.action.size(); ++i) out << ",action_" << i;
          out << ",reward";
          for (auto& [k, v] : r.reward_terms) out << ",r_" << k;
          for (auto& [k, v] : r.info) out << "," << k;
          out << "\n";
          header = true;
        }
        out << steps << ',' << (steps + 1) * env->control_dt();
        for (float v : r.obs) out << ',' << v;
        for (float v : a.action) out << ',' << v;
        out << ',' << r.reward;
        for (auto& [k, v] : r.reward_terms) out << ',' << v;
        for (auto& [k, v] : r.info) out << ',' << v;
        out << "\n";
      }
      obs = r.obs;
      done = r.terminated || r.truncated;
      if (r.terminated) early = r.early_stop;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto m = env->episode_metrics();
    // One omega for every degree of freedom: the motion's period is 2 pi / omega, St = L* / (T U).
    const double st = g[4] / (2 * std::numbers::pi);
    std::printf(
        "{\"ct\":%.6g,\"cl\":%.6g,\"cp\":%.6g,\"eta\":%.6g,\"st\":%.6g,\"return\":%.6g,\"steps\":%u,"
        "\"early_stop\":%s,\"wall_s\":%.3f}\n",
        m["ct"], m["cl"], m["cp"], m["eta"], st, ret, steps,
        early.empty() ? "null" : ("\"" + early + "\"").c_str(), wall);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
