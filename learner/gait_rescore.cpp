#include "gait_rescore.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "config_load.h"
#include "env_compare.h"

namespace fishrl {

Preference preference_of(const EnvConfig& env) { return {env.fish().alpha(), env.fish().beta()}; }

RewardTermSums reward_term_sums(const CapturedEpisode& e) {
  RewardTermSums s;
  for (auto& c : e.chunks)
    for (auto& f : c.frames()) {
      const auto& t = f.reward_terms();
      if (auto it = t.find("thrust"); it != t.end()) s.thrust += it->second;
      if (auto it = t.find("work"); it != t.end()) s.work += it->second;
    }
  return s;
}

double rescored_return(double ret, const RewardTermSums& sums, Preference from, Preference to) {
  // Each term is weight x (a function of the step's physics alone); a weight recorded as 0 left nothing to
  // scale. The return itself is the worker's double sum, so only the correction carries the terms' float
  // rounding (~1e-7 of it).
  auto scaled = [](double sum, double w_from, double w_to, const char* name) {
    if (w_to == w_from) return 0.0;
    if (w_from == 0)
      throw std::invalid_argument(fmt::format(
          "the search ran with {0} 0, so its episodes recorded no {0}-weighted term to weigh by {1}", name,
          w_to));
    return sum * (w_to / w_from - 1);
  };
  return ret + scaled(sums.thrust, from.alpha, to.alpha, "alpha") +
         scaled(sums.work, from.beta, to.beta, "beta");
}

void rescore_frames(CapturedEpisode& e, Preference from, Preference to) {
  const RewardTermSums sums = reward_term_sums(e);
  // rescored_return has refused a weight recorded as 0 before any term is divided by it.
  e.summary.set_episode_return(rescored_return(e.summary.episode_return(), sums, from, to));
  auto reweigh = [](auto& terms, const char* key, double w_from, double w_to) {
    if (auto it = terms.find(key); it != terms.end() && w_from != w_to)
      it->second = float(it->second * (w_to / w_from));
  };
  for (auto& c : e.chunks)
    for (auto& f : *c.mutable_frames()) {
      auto& t = *f.mutable_reward_terms();
      RewardTermSums one;
      if (auto it = t.find("thrust"); it != t.end()) one.thrust = it->second;
      if (auto it = t.find("work"); it != t.end()) one.work = it->second;
      f.set_reward(float(rescored_return(f.reward(), one, from, to)));
      reweigh(t, "thrust", from.alpha, to.alpha);
      reweigh(t, "work", from.beta, to.beta);
    }
}

bool same_env_but_preference(const EnvConfig& a, const EnvConfig& b) {
  EnvConfig a_as_b = a;
  a_as_b.mutable_fish()->set_alpha(b.fish().alpha());
  a_as_b.mutable_fish()->set_beta(b.fish().beta());
  return env_difference(a_as_b, b).empty();
}

SearchForPreference read_search_for(const std::string& dir, const EnvConfig& env) {
  SearchForPreference out;
  const std::string csv_path = dir + "/gaits.csv";
  if (!std::filesystem::exists(csv_path))
    throw GaitsCsvError("cannot read " + csv_path + ": is it the run directory of a GAITS job?");
  out.csv = read_gaits_csv(csv_path);
  out.now = preference_of(env);
  RunConfig search;
  try {
    search = load_config_file(dir + "/config.pbtxt");
  } catch (const std::exception& e) {
    out.search = out.now;
    out.note =
        fmt::format("the preference of {} is unknown ({}): its returns are used as written", dir, e.what());
    return out;
  }
  out.search = preference_of(search.env());
  if (out.search == out.now) return out;
  if (!same_env_but_preference(search.env(), env)) {
    out.note = fmt::format(
        "the gaits of {} were ranked by returns with alpha {} beta {} in another env than this run's "
        "(alpha {} beta {}), so they cannot be re-scored: the best gaits are that search's preference; "
        "rank_by CT or ETA does not depend on it",
        dir, out.search.alpha, out.search.beta, out.now.alpha, out.now.beta);
    return out;
  }
  const std::string capture = dir + "/capture.fishrec";
  auto cannot = [&](const std::string& why) {
    return GaitsCsvError(fmt::format(
        "{}: the returns of {} (alpha {} beta {}) cannot be re-scored for alpha {} beta {}: {}. Copy the "
        "search's capture.fishrec beside its gaits.csv, run the search in this env (drop job.bc_gait_run), "
        "or rank by CT or ETA",
        csv_path, dir, out.search.alpha, out.search.beta, out.now.alpha, out.now.beta, why));
  };
  if (!std::filesystem::exists(capture)) throw cannot(capture + " does not exist");
  std::set<uint64_t> want;
  for (auto& r : out.csv.rows)
    if (r.episode_id) want.insert(r.episode_id);
  std::map<uint64_t, double> ret_of;
  CaptureStats st;
  try {
    st = read_captured_episodes(
        capture,
        [&](CapturedEpisode&& e) {
          if (!env_difference(e.spec.env(), search.env()).empty()) return;
          ret_of[e.spec.episode_id()] =
              rescored_return(e.summary.episode_return(), reward_term_sums(e), out.search, out.now);
        },
        &want);
  } catch (const std::exception& e) {  // a term weighed 0, or a capture that is not one
    throw cannot(e.what());
  }
  size_t missing = 0;
  const GaitResult* first_missing = nullptr;
  for (auto& r : out.csv.rows) {
    // A gait that stopped early is in no ranking, but its return is re-scored too where it was captured.
    const auto it = ret_of.find(r.episode_id);
    if (it != ret_of.end()) {
      r.ret = it->second;
    } else if (r.early_stop.empty()) {
      if (!missing++) first_missing = &r;
    }
  }
  if (missing)
    throw cannot(fmt::format(
        "{} of its {} gaits that ran to the time limit are not in {} (first: gait {}, "
        "episode {}){}",
        missing, out.csv.rows.size(), capture, first_missing->gait.index, first_missing->episode_id,
        st.corruptions.empty() ? "" : fmt::format("; {} corrupt regions", st.corruptions.size())));
  out.rescored = true;
  out.note = fmt::format("the {} gaits of {} (alpha {} beta {}) re-scored for alpha {} beta {} from {}",
                         ret_of.size(), dir, out.search.alpha, out.search.beta, out.now.alpha, out.now.beta,
                         capture);
  return out;
}

}  // namespace fishrl
