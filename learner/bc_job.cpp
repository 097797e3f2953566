#include "bc_job.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <future>
#include <map>
#include <optional>
#include <set>

#include "capture_episodes.h"
#include "config_load.h"
#include "env_compare.h"
#include "episode_specs.h"
#include "gait_rescore.h"
#include "gaits_csv.h"
#include "learner_options.h"
#include "policy_runtime.h"
#include "ppo_learner.h"
#include "progress_csv.h"
#include "trajectory_convert.h"

namespace fishrl {
namespace {

namespace fs = std::filesystem;

class BcJob final : public Job {
 public:
  BcJob(const RunConfig& cfg, const std::string& run_dir) : cfg_(cfg), run_dir_(run_dir) {
    policy::set_torch_threads(std::max(1, int(std::thread::hardware_concurrency()) - 1), 1);
    L_ = std::make_unique<ppo::PpoLearner>(learner_options(cfg));
    if (!cfg.job().bc_captures_size() && cfg.job().bc_gait_run().empty()) {
      for (uint64_t n = 0; n < cfg.job().episodes(); ++n)
        ref_.to_run.push_back(
            {n, episode_spec(cfg, job_policy(cfg.job()),
                             episode_seed(SeedStream::kBcReference, cfg.seed(), n), "bc-reference")});
      ref_.slots.resize(cfg.job().episodes());
    } else {
      // Reading captured episodes is off the event loop (a study's capture holds every PPO episode too: tens
      // of MB), which must keep heartbeating; poll takes the episodes when they are read.
      loading_ = std::async(std::launch::async, [cfg] {
        Reference ref;
        for (const auto& path : cfg.job().bc_captures()) {
          auto st = read_captured_episodes(
              path, [&](CapturedEpisode&& e) { ref.slots.push_back(to_trajectory(e.spec, e.chunks)); });
          spdlog::info("BC reference: {} episodes ({} frames) from {}{}", st.episodes, st.frames, path,
                       st.corruptions.empty()
                           ? ""
                           : fmt::format(" ({} corrupt regions skipped)", st.corruptions.size()));
        }
        if (!cfg.job().bc_gait_run().empty()) load_best_gaits(cfg, cfg.job().bc_gait_run(), ref);
        return ref;
      });
    }
  }

  std::string name() const override { return "bc"; }

  void poll(LeaseTable& table, double) override {
    if (loading_.valid()) {
      if (loading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
      ref_ = loading_.get();  // a read error is thrown here, as from the constructor before
    }
    if (fit_.valid()) {
      if (fit_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
      finish(fit_.get());
      return;
    }
    if (done_) return;
    for (; queued_ < ref_.to_run.size(); ++queued_)
      slot_of_[table.add_episode(ref_.to_run[queued_].second)] = ref_.to_run[queued_].first;
    if (received_ + abandoned_ < ref_.to_run.size()) return;
    // Slot order, not arrival order: the fit shuffles its frames with the run's seed, so the same episodes
    // make the same weights whichever worker finished first and whether they were captured or run here.
    for (auto& t : ref_.slots)
      if (t) reference_.push_back(std::move(*t));
    ref_.slots.clear();
    if (reference_.empty() && abandoned_) return;  // failure() says why; nothing to fit on
    if (reference_.empty())
      throw std::runtime_error("BC has no reference episodes: set job.bc_captures or job.episodes");
    if (abandoned_)
      spdlog::warn("BC: {} of the {} reference episodes leased were abandoned; fitting on the {} there are",
                   abandoned_, ref_.to_run.size(), reference_.size());
    spdlog::info("BC: fitting on {} reference episodes", reference_.size());
    fit_ = std::async(std::launch::async, [this] { return L_->bc_fit(reference_); });
  }

  void on_episode(CompletedEpisode&& ep) override {
    const auto it = slot_of_.find(ep.spec.episode_id());
    if (it == slot_of_.end()) return;
    ++received_;
    ref_.slots[it->second] = to_trajectory(ep.spec, ep.chunks);
  }

  // Not replaced: policy and env are the config's, so a replacement would most likely fail the same way. BC
  // fits on the reference episodes it has; with none, it fails.
  void on_abandoned(const wire::EpisodeSpec&, const std::string& reason) override {
    ++abandoned_;
    last_abandoned_ = reason;
  }

  bool done() const override { return done_; }
  std::string failure() const override {
    if (!reference_.empty() || received_ || !abandoned_ || abandoned_ < ref_.to_run.size()) return {};
    return fmt::format("every one of the {} BC reference episodes leased was abandoned (last: {})",
                       ref_.to_run.size(), last_abandoned_);
  }
  std::string status(double) const override {
    if (loading_.valid()) return "BC reading its reference episodes";
    return fit_.valid() ? "BC fitting"
                        : fmt::format("BC reference episodes {}/{}{}", received_, ref_.to_run.size(),
                                      abandoned_note(abandoned_));
  }

 private:
  // BC's data in the order it is fitted: captured episodes in their slots, and the episodes leased to workers
  // with the slot each fills.
  struct Reference {
    std::vector<std::optional<ppo::Trajectory>> slots;
    std::vector<std::pair<size_t, wire::EpisodeSpec>> to_run;
  };

  // The episodes of a gait search's best gaits (job.bc_gait_run; docs/gait-search.md): captured where the
  // search's capture holds them in this run's env, run again in this run's env where it does not. The
  // observations depend on nearly every env field (grid, sensors, Re, time step), so a captured episode of
  // another env is not this policy's data, and the capture may be off, cut or not copied with gaits.csv.
  // Only the reward preference (alpha, beta) may differ: it changes no motion, so the search's returns are
  // re-scored for this run's (gait_rescore.h) and its episodes are this run's with their rewards re-weighed.
  static void load_best_gaits(const RunConfig& cfg, const std::string& dir, Reference& ref) {
    const auto& gs = cfg.job().gait_search();
    const GaitRank by = gait_rank(gs.rank_by());
    std::vector<GaitResult> best;
    if (by == GaitRank::kReturn) {
      const SearchForPreference s = read_search_for(dir, cfg.env());
      if (s.rescored)
        spdlog::info("BC: {}", s.note);
      else if (!s.note.empty())
        spdlog::warn("BC: {}", s.note);
      best = best_gait_results(s.csv, by, gs.keep_best());
    } else {
      best = best_gait_results(dir + "/gaits.csv", by, gs.keep_best());
    }
    if (best.empty())
      throw std::runtime_error(dir + "/gaits.csv has no gait that ran to its time limit" +
                               std::string(by == GaitRank::kEta ? " with C_T > 0" : "") +
                               ": finish or widen that search, or set job.gait_search.rank_by");
    const std::optional<RunConfig> search = search_config(dir);
    // One slot a gait, best first, after any bc_captures episodes.
    const size_t first = ref.slots.size();
    ref.slots.resize(first + best.size());
    std::map<uint64_t, size_t> slot_of_id;  // episode id in the capture -> slot
    std::set<uint64_t> want;
    for (size_t k = 0; k < best.size(); ++k) {
      slot_of_id[best[k].episode_id] = first + k;
      want.insert(best[k].episode_id);
    }
    uint64_t captured = 0, frames = 0, other_env = 0;
    std::string diff;
    const std::string capture = dir + "/capture.fishrec";
    const bool have_capture = fs::exists(capture);
    if (have_capture)
      read_captured_episodes(
          capture,
          [&](CapturedEpisode&& e) {
            if (const std::string d = env_difference(e.spec.env(), cfg.env()); !d.empty()) {
              if (!same_env_but_preference(e.spec.env(), cfg.env())) {
                if (!other_env++) diff = d;
                return;
              }
              rescore_frames(e, preference_of(e.spec.env()), preference_of(cfg.env()));
              *e.spec.mutable_env() = cfg.env();
            }
            auto& slot = ref.slots[slot_of_id.at(e.spec.episode_id())];
            if (slot) return;
            ++captured;
            frames += e.frames();
            slot = to_trajectory(e.spec, e.chunks);
          },
          &want);
    // The search's own seed stream: in the same env the episode is the search's, bit for bit.
    const uint64_t seed = search ? search->seed() : cfg.seed();
    for (size_t k = 0; k < best.size(); ++k)
      if (!ref.slots[first + k])
        ref.to_run.push_back(
            {first + k,
             episode_spec(cfg, gait_policy(best[k].gait.to_proto()),
                          episode_seed(SeedStream::kGait, seed, best[k].gait.index), "bc-reference")});
    spdlog::info("BC reference: the best {} gaits by {} of {}: {} episodes ({} frames) from its capture",
                 best.size(), GaitSearch::Rank_Name(gs.rank_by()), dir, captured, frames);
    if (!ref.to_run.empty()) {
      const uint64_t missing = ref.to_run.size() - other_env;
      spdlog::info("BC: running {} of them again in this run's env ({} not in {}{}{})", ref.to_run.size(),
                   missing, capture, have_capture ? "" : ", which does not exist",
                   other_env ? fmt::format("; {} captured in another env, first difference: {}", other_env,
                                           diff.substr(0, diff.find('\n')))
                             : "");
    }
  }

  static std::optional<RunConfig> search_config(const std::string& dir) {
    try {
      return load_config_file(dir + "/config.pbtxt");
    } catch (const std::exception& e) {
      spdlog::warn(
          "BC: cannot read {}/config.pbtxt ({}): the search's seed and reward preference are unknown; "
          "gaits run again use this run's seed",
          dir, e.what());
      return std::nullopt;
    }
  }

  void finish(const ppo::BcStats& st) {
    ppo::ProgressCsv csv(run_dir_ + "/bc_progress.csv");
    for (size_t e = 0; e < st.train_loss.size(); ++e) {
      std::vector<std::pair<std::string, double>> row = {{"bc/epoch", double(e)},
                                                         {"bc/train_loss", st.train_loss[e]}};
      if (e < st.heldout_loss.size()) row.push_back({"bc/heldout_loss", st.heldout_loss[e]});
      csv.row(row);
    }
    fs::create_directories(run_dir_ + "/bc");
    const std::string path = L_->save_checkpoint(run_dir_ + "/bc", std::nullopt, {}, 1);
    spdlog::info("BC done: train MSE {:.5f} -> {:.5f}, held-out {:.5f} ({} / {} frames); weights in {}",
                 st.train_loss.front(), st.train_loss.back(),
                 st.heldout_loss.empty() ? 0.0 : st.heldout_loss.back(), st.train_frames, st.heldout_frames,
                 path);
    done_ = true;
  }

  RunConfig cfg_;
  std::string run_dir_;
  std::unique_ptr<ppo::PpoLearner> L_;
  Reference ref_;
  std::map<uint64_t, size_t> slot_of_;      // leased episode id -> slot
  std::vector<ppo::Trajectory> reference_;  // what the fit gets
  std::future<Reference> loading_;
  std::future<ppo::BcStats> fit_;
  uint64_t queued_ = 0, received_ = 0, abandoned_ = 0;
  std::string last_abandoned_;
  bool done_ = false;
};

}  // namespace

std::unique_ptr<Job> make_bc_job(const RunConfig& cfg, const std::string& run_dir) {
  return std::make_unique<BcJob>(cfg, run_dir);
}

}  // namespace fishrl
