#include "bc_job.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <future>
#include <set>

#include "capture_episodes.h"
#include "config_load.h"
#include "episode_specs.h"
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
    to_lease_ = cfg.job().bc_captures_size() || !cfg.job().bc_gait_run().empty() ? 0 : cfg.job().episodes();
    // Reading captured episodes is off the event loop (a study's capture holds every PPO episode too: tens
    // of MB), which must keep heartbeating; poll takes the episodes when they are read.
    if (!to_lease_)
      loading_ = std::async(std::launch::async, [cfg] {
        std::vector<ppo::Trajectory> ref;
        for (const auto& path : cfg.job().bc_captures()) {
          auto st = read_captured_episodes(
              path, [&](CapturedEpisode&& e) { ref.push_back(to_trajectory(e.spec, e.chunks)); });
          spdlog::info("BC reference: {} episodes ({} frames) from {}{}", st.episodes, st.frames, path,
                       st.corruptions.empty()
                           ? ""
                           : fmt::format(" ({} corrupt regions skipped)", st.corruptions.size()));
        }
        if (!cfg.job().bc_gait_run().empty()) load_best_gaits(cfg, cfg.job().bc_gait_run(), ref);
        return ref;
      });
  }

  std::string name() const override { return "bc"; }

  void poll(LeaseTable& table, double) override {
    if (loading_.valid()) {
      if (loading_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
      reference_ = loading_.get();  // a read error is thrown here, as from the constructor before
    }
    if (fit_.valid()) {
      if (fit_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
      finish(fit_.get());
      return;
    }
    if (done_) return;
    while (queued_ < to_lease_) {
      table.add_episode(episode_spec(cfg_, job_policy(cfg_.job()),
                                     episode_seed(SeedStream::kBcReference, cfg_.seed(), queued_),
                                     "bc-reference"));
      ++queued_;
    }
    if (received_ + abandoned_ >= to_lease_) {
      if (reference_.empty() && abandoned_) return;  // failure() says why; nothing to fit on
      if (reference_.empty())
        throw std::runtime_error("BC has no reference episodes: set job.bc_captures or job.episodes");
      if (abandoned_)
        spdlog::warn("BC: {} of {} reference episodes were abandoned; fitting on the {} that ran", abandoned_,
                     to_lease_, received_);
      spdlog::info("BC: fitting on {} reference episodes", reference_.size());
      fit_ = std::async(std::launch::async, [this] { return L_->bc_fit(reference_); });
    }
  }

  void on_episode(CompletedEpisode&& ep) override {
    ++received_;
    reference_.push_back(to_trajectory(ep.spec, ep.chunks));
  }

  // Not replaced: policy and env are the config's, so a replacement would most likely fail the same way. BC
  // fits on the reference episodes that ran; with none, it fails.
  void on_abandoned(const wire::EpisodeSpec&, const std::string& reason) override {
    ++abandoned_;
    last_abandoned_ = reason;
  }

  bool done() const override { return done_; }
  std::string failure() const override {
    if (received_ || !abandoned_ || abandoned_ < to_lease_) return {};
    return fmt::format("every one of the {} BC reference episodes was abandoned (last: {})", to_lease_,
                       last_abandoned_);
  }
  std::string status(double) const override {
    if (loading_.valid()) return "BC reading its reference episodes";
    return fit_.valid() ? "BC fitting"
                        : fmt::format("BC reference episodes {}/{}{}", received_, to_lease_,
                                      abandoned_note(abandoned_));
  }

 private:
  // The captured episodes of a gait search's best gaits (job.bc_gait_run; docs/gait-search.md).
  static void load_best_gaits(const RunConfig& cfg, const std::string& dir,
                              std::vector<ppo::Trajectory>& ref) {
    const auto& gs = cfg.job().gait_search();
    const GaitRank by = gait_rank(gs.rank_by());
    const auto ids = best_gait_episode_ids(dir + "/gaits.csv", by, gs.keep_best());
    if (ids.empty())
      throw std::runtime_error(dir + "/gaits.csv has no gait that ran to its time limit" +
                               std::string(by == GaitRank::kEta ? " with C_T > 0" : "") +
                               ": finish or widen that search, or set job.gait_search.rank_by");
    if (by == GaitRank::kReturn) warn_if_other_preference(cfg, dir);
    const std::set<uint64_t> want(ids.begin(), ids.end());
    const auto st = read_captured_episodes(
        dir + "/capture.fishrec",
        [&](CapturedEpisode&& e) { ref.push_back(to_trajectory(e.spec, e.chunks)); }, &want);
    if (st.episodes < want.size())
      spdlog::warn(
          "BC: {} of the best {} gaits' episodes are missing from {}/capture.fishrec (learner.capture off, "
          "or the capture was cut)",
          want.size() - st.episodes, want.size(), dir);
    spdlog::info("BC reference: the best {} gaits by {} of {}: {} episodes ({} frames)", ids.size(),
                 GaitSearch::Rank_Name(gs.rank_by()), dir, st.episodes, st.frames);
  }

  // Returns in gaits.csv carry the alpha, beta of the search's env; ranking by them serves that preference.
  static void warn_if_other_preference(const RunConfig& cfg, const std::string& dir) {
    try {
      const RunConfig search = load_config_file(dir + "/config.pbtxt");
      const auto &a = search.env().fish(), &b = cfg.env().fish();
      if (a.alpha() != b.alpha() || a.beta() != b.beta())
        spdlog::warn(
            "BC: the gaits of {} were ranked by returns with alpha {} beta {}, this run has alpha {} beta "
            "{}: the best gaits are that search's preference; rank_by CT or ETA does not depend on it",
            dir, a.alpha(), a.beta(), b.alpha(), b.beta());
    } catch (const std::exception& e) {
      spdlog::warn("BC: cannot read {}/config.pbtxt to compare reward preferences: {}", dir, e.what());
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
  std::vector<ppo::Trajectory> reference_;
  std::future<std::vector<ppo::Trajectory>> loading_;
  std::future<ppo::BcStats> fit_;
  uint64_t to_lease_ = 0, queued_ = 0, received_ = 0, abandoned_ = 0;
  std::string last_abandoned_;
  bool done_ = false;
};

}  // namespace

std::unique_ptr<Job> make_bc_job(const RunConfig& cfg, const std::string& run_dir) {
  return std::make_unique<BcJob>(cfg, run_dir);
}

}  // namespace fishrl
