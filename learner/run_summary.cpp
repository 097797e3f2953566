#include "run_summary.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace fishrl {
namespace {

double metric(const EvalResult& r, const char* k) {
  auto it = r.metrics.find(k);
  return it == r.metrics.end() ? 0.0 : it->second;
}

const EvalResult* find(const std::vector<EvalResult>& rs, const std::string& label) {
  for (auto& r : rs)
    if (r.label == label) return &r;
  return nullptr;
}

// The best gait of the search's first stage and the best of the same search with the optimiser's episodes
// too (job.gait_search.optimiser: the budget PPO has).
constexpr const char* kGait = "best trig gait";
constexpr const char* kOptGait = "best trig gait (equal budget)";

// The gaits of the refinement check: the training grid's best ("best trig gait") and the search's next ones
// ("trig gait (rank k)", finer grids only). The equal-budget gait is a baseline of its own, not one of these.
bool is_gait(const EvalResult& r) {
  return r.label == "best trig gait" || r.label.rfind("trig gait (rank ", 0) == 0;
}

// PPO's checkpoints of the refinement check: the final and the next best by the training grid's return
// ("PPO checkpoint (rank k)", job.refine_checkpoints).
bool is_checkpoint(const EvalResult& r) {
  return r.label == "PPO final" || r.label.rfind("PPO checkpoint (rank ", 0) == 0;
}

// The best on grid res by return of the results `of` picks (the gaits, or the checkpoints), among those that
// ran to the time limit (as the search and the final's choice rank); count: how many ran there at all.
const EvalResult* best_at(const std::vector<EvalResult>& rs, uint32_t res, bool (*of)(const EvalResult&),
                          size_t* count) {
  const EvalResult* best = nullptr;
  *count = 0;
  for (auto& r : rs)
    if (r.resolution == res && of(r) && r.failed.empty()) {
      ++*count;
      if (r.early_stop.empty() && (!best || r.ret > best->ret)) best = &r;
    }
  return best;
}
const EvalResult* best_gait_at(const std::vector<EvalResult>& rs, uint32_t res, size_t* count) {
  return best_at(rs, res, is_gait, count);
}
const EvalResult* best_checkpoint_at(const std::vector<EvalResult>& rs, uint32_t res, size_t* count) {
  return best_at(rs, res, is_checkpoint, count);
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream o(path, std::ios::trunc);
  o << text;
  if (!o) throw std::runtime_error("cannot write " + path);
}

}  // namespace

std::string write_run_summary(const std::string& run_dir, const RunConfig& cfg,
                              const std::vector<EvalResult>& all, const std::vector<StageTime>& times) {
  const auto& f = cfg.env().fish();
  std::vector<EvalResult> results, refined;  // on the run's grid; on finer grids
  for (auto& r : all) (r.resolution == 0 || r.resolution == f.resolution() ? results : refined).push_back(r);
  const bool pressure_only = f.reward_loads() == FishConfig::PRESSURE;
  std::string md = fmt::format("# {}: summary\n\n", cfg.name());
  md += fmt::format(
      "Reward preference alpha = {}, beta = {} (s_I = {}, s_W = {}); {} cells per L*, Re {}, {} steps of {} "
      "per "
      "episode. Every row is one deterministic episode of the same environment (C_T, C_P, eta over the "
      "last whole periods). C_T, C_P, eta are given with the viscous force (the force on the body) and "
      "from the surface pressure alone (what Lily-Pad, the paper's solver, integrates); the reward uses {} "
      "(env.fish.reward_loads).\n\n",
      f.alpha(), f.beta(), f.s_thrust(), f.s_work(), f.resolution(), f.reynolds(), cfg.env().max_steps(),
      f.control_dt(), pressure_only ? "the pressure alone" : "pressure and viscous force");
  md +=
      "| policy | return | C_T | C_P | eta | C_T (p only) | C_P (p only) | eta (p only) | C_L | St | steps | "
      "early stop | what |\n";
  md += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
  // Rows from gaits.csv know only the headline coefficients: "-" where a split is unknown.
  auto num = [](const EvalResult& r, const char* k) {
    auto it = r.metrics.find(k);
    return it == r.metrics.end() ? std::string("-") : fmt::format("{:.4f}", it->second);
  };
  for (auto& r : results)
    md += r.failed.empty()
              ? fmt::format(
                    "| {} | {:.2f} | {} | {} | {} | {} | {} | {} | {:.4f} | {:.3f} | {} | {} | {} |\n",
                    r.label, r.ret, num(r, "ct_total"), num(r, "cp_total"), num(r, "eta_total"),
                    num(r, "ct_pressure"), num(r, "cp_pressure"), num(r, "eta_pressure"), metric(r, "cl"),
                    metric(r, "st"), r.steps, r.early_stop.empty() ? "-" : r.early_stop, r.what)
              : fmt::format("| {} | - | - | - | - | - | - | - | - | - | - | {} | {} |\n", r.label, r.failed,
                            r.what);
  // A failed evaluation has no numbers to compare.
  auto usable = [&](const char* label) {
    const EvalResult* r = find(results, label);
    return r && r->failed.empty() ? r : nullptr;
  };
  const EvalResult *gait = usable(kGait), *opt = usable(kOptGait), *bc = usable("BC start"),
                   *ppo = usable("PPO final");
  // The return is the training objective (and ranks the gaits); the paper's front is drawn on (C_T, eta),
  // where a higher return need not mean a better swimmer (symlog rewards a steady thrust; the penalties count
  // too).
  auto on_front = [&](const EvalResult& a, const EvalResult& b) {
    const double dct = metric(a, "ct") - metric(b, "ct"), deta = metric(a, "eta") - metric(b, "eta");
    if (dct >= 0 && deta >= 0) return "on (C_T, eta) it dominates the gait";
    if (dct <= 0 && deta <= 0) return "on (C_T, eta) the gait dominates it";
    return dct > 0 ? "on (C_T, eta) it trades efficiency for thrust"
                   : "on (C_T, eta) it trades thrust for efficiency";
  };
  // "PPO final against WHAT: return ..., C_T ..., eta ...; on (C_T, eta) ...", one wording for every baseline
  // and grid; `yes`/`no` name the verdict.
  auto against = [&](const EvalResult& p, const EvalResult& b, const char* what, const char* yes,
                     const char* no) {
    return fmt::format("PPO final against {}: return {:+.2f} ({}), C_T {:+.4f}, eta {:+.4f}; {}", what,
                       p.ret - b.ret, p.ret > b.ret ? yes : no, metric(p, "ct") - metric(b, "ct"),
                       metric(p, "eta") - metric(b, "eta"), on_front(p, b));
  };
  auto refined_verdict = [&](uint32_t g, const EvalResult& p, const EvalResult& b, const char* what) {
    return fmt::format("At {} cells per L*: ", g) +
           against(p, b, what, "better: survives", "NOT better: does not survive") +
           (b.early_stop.empty() ? "" : fmt::format(" (the gait stopped early: {})", b.early_stop)) + ".\n";
  };
  md += "\n";
  if (ppo && gait) md += against(*ppo, *gait, "the best trig gait", "better", "NOT better") + ".\n";
  if (ppo && opt)
    md += against(*ppo, *opt, "the best trig gait (equal budget)", "better", "NOT better") + ".\n";
  if (ppo && bc)
    md += fmt::format("PPO final against its BC start: return {:+.2f} ({}).\n", ppo->ret - bc->ret,
                      ppo->ret > bc->ret ? "better" : "NOT better");
  if (!refined.empty()) {
    // A result counts only where it survives refinement (docs/pipeline.md): the same policies on finer grids.
    md += fmt::format(
        "\n## Refinement check\n\nThe same deterministic policies evaluated on finer grids (trained and "
        "selected at {} cells per L*).\n\n",
        f.resolution());
    md +=
        "| policy | cells per L* | return | C_T | C_P | eta | C_T (p only) | eta (p only) | steps | early "
        "stop |\n";
    md += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
    std::vector<uint32_t> grids;
    for (auto& r : refined)
      if (std::find(grids.begin(), grids.end(), r.resolution) == grids.end()) grids.push_back(r.resolution);
    auto row = [&](const EvalResult& r, uint32_t res) {
      return r.failed.empty()
                 ? fmt::format("| {} | {} | {:.2f} | {} | {} | {} | {} | {} | {} | {} |\n", r.label, res,
                               r.ret, num(r, "ct_total"), num(r, "cp_total"), num(r, "eta_total"),
                               num(r, "ct_pressure"), num(r, "eta_pressure"), r.steps,
                               r.early_stop.empty() ? "-" : r.early_stop)
                 : fmt::format("| {} | {} | - | - | - | - | - | - | - | {} |\n", r.label, res, r.failed);
    };
    for (const char* label :
         {kGait, "trig gait (rank ", kOptGait, "BC start", "PPO final", "PPO checkpoint (rank "}) {
      // Every "... (rank k)" in rank order; the gaits' ranks run on the finer grids only, the checkpoints' on
      // the training grid too (their evaluations there are PPO's own).
      const bool ranks = std::string(label).back() == ' ';
      auto match = [&](const EvalResult& r) {
        return ranks ? r.label.rfind(label, 0) == 0 : r.label == label;
      };
      for (auto& r : results)
        if (match(r)) md += row(r, f.resolution());
      for (uint32_t g : grids)
        for (auto& r : refined)
          if (r.resolution == g && match(r)) md += row(r, g);
    }
    md += "\n";
    for (uint32_t g : grids) {
      const EvalResult *pg = nullptr, *gg = nullptr, *og = nullptr;
      for (auto& r : refined)
        if (r.resolution == g && r.failed.empty()) {
          if (r.label == "PPO final") pg = &r;
          if (r.label == kGait) gg = &r;
          if (r.label == kOptGait) og = &r;
        }
      // An episode cut short by a limit is no swimming gait (as in the ranking): its return does not compare.
      if (pg && gg && !pg->early_stop.empty())
        md += fmt::format(
            "At {} cells per L*: the PPO final stopped early ({}, after {} steps): it does not survive.\n", g,
            pg->early_stop, pg->steps);
      else if (pg && gg)
        md += refined_verdict(g, *pg, *gg, "the best trig gait");
      if (pg && og && pg->early_stop.empty())
        md += refined_verdict(g, *pg, *og, "the best trig gait (equal budget)");
      // PPO's checkpoints were ranked on the training grid too (job.refine_checkpoints): which leads here.
      // Not a verdict: picking on this grid would make it a second training grid.
      size_t nc = 0;
      const EvalResult* bc_fine = best_checkpoint_at(refined, g, &nc);
      if (nc >= 2 && bc_fine && bc_fine->label == "PPO final")
        md += fmt::format(
            "At {} cells per L*: the PPO final is still the best of PPO's best {} checkpoints there.\n", g,
            nc);
      else if (nc >= 2 && bc_fine)
        md += fmt::format(
            "At {} cells per L*: of PPO's best {} checkpoints on the training grid, {} leads there ({}: "
            "return "
            "{:.2f}{}); the verdict above is the PPO final's, picked at {} cells.\n",
            g, nc, bc_fine->label, bc_fine->what, bc_fine->ret,
            pg ? fmt::format(", {:+.2f} against the PPO final", bc_fine->ret - pg->ret) : "", f.resolution());
      else if (nc >= 2)
        md +=
            fmt::format("At {} cells per L*: every one of PPO's best {} checkpoints stopped early.\n", g, nc);
      // The search ranked its gaits on the training grid; on this one another may lead (job.refine_gaits).
      size_t n = 0;
      const EvalResult* bg = best_gait_at(refined, g, &n);
      if (n < 2) continue;
      if (!bg)
        md +=
            fmt::format("At {} cells per L*: every one of the search's best {} gaits stopped early.\n", g, n);
      else if (bg->label == "best trig gait")
        md += fmt::format(
            "At {} cells per L*: the training grid's best gait is still the best of the search's best {} "
            "there.\n",
            g, n);
      else {
        md += fmt::format(
            "At {} cells per L*: of the search's best {} gaits, {} leads there ({}: return {:.2f})", g, n,
            bg->label, bg->what, bg->ret);
        md +=
            pg && pg->early_stop.empty()
                ? fmt::format("; PPO final against it: return {:+.2f} ({}), C_T {:+.4f}, eta {:+.4f}; {}.\n",
                              pg->ret - bg->ret,
                              pg->ret > bg->ret ? "better: survives" : "NOT better: does not survive",
                              metric(*pg, "ct") - metric(*bg, "ct"), metric(*pg, "eta") - metric(*bg, "eta"),
                              on_front(*pg, *bg))
                : std::string(".\n");
      }
    }
  }
  if (!times.empty()) {
    md += "\n| stage | wall time |\n|---|---:|\n";
    double total = 0;
    for (auto& t : times) md += fmt::format("| {} | {:.0f} s |\n", t.stage, t.wall_s), total += t.wall_s;
    md += fmt::format("| total | {:.0f} s |\n", total);
  }
  write_file(run_dir + "/summary.md", md);

  using Json = nlohmann::ordered_json;  // members in the order written: deploy/figures.sh reads label, what
  auto one = [](const EvalResult& r) {
    Json o;
    o["label"] = r.label;
    o["what"] = r.what;
    if (!r.failed.empty()) {
      o["failed"] = r.failed;
      return o;
    }
    o["return"] = r.ret;
    o["steps"] = r.steps;
    o["early_stop"] = r.early_stop.empty() ? Json(nullptr) : Json(r.early_stop);
    for (auto& [k, v] : r.metrics) o[k] = v;
    return o;
  };
  Json js;
  js["name"] = cfg.name();
  js["alpha"] = f.alpha();
  js["beta"] = f.beta();
  js["results"] = Json::array();
  for (auto& r : results) js["results"].push_back(one(r));
  js["refined"] = Json::array();
  for (auto& r : refined) js["refined"].push_back({{"resolution", r.resolution}, {"result", one(r)}});
  if (ppo) js["final_eval"] = one(*ppo);
  if (gait) js["best_gait"] = one(*gait);
  if (opt) js["best_gait_equal_budget"] = one(*opt);
  if (bc) js["bc_start"] = one(*bc);
  js["stages"] = Json::object();
  for (auto& t : times) js["stages"][t.stage] = t.wall_s;
  // Bytes that are not UTF-8 (a path, a name) become U+FFFD instead of failing the summary.
  write_file(run_dir + "/summary.json", js.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n");

  auto col = [&](const EvalResult* r, const char* k) { return r ? fmt::format("{}", metric(*r, k)) : ""; };
  auto ret = [&](const EvalResult* r) { return r ? fmt::format("{}", r->ret) : ""; };
  // One row per run for a study's table: the headline (the reward's loads), the pressure-only pair, and the
  // first finer grid of the refinement check.
  const EvalResult *fine_gait = nullptr, *fine_ppo = nullptr, *fine_opt = nullptr;
  const uint32_t fine_res = refined.empty() ? 0 : refined.front().resolution;
  for (auto& r : refined)
    if (r.resolution == fine_res && r.failed.empty()) {
      if (r.label == kGait) fine_gait = &r;
      if (r.label == kOptGait) fine_opt = &r;
      if (r.label == "PPO final") fine_ppo = &r;
    }
  size_t n_fine_gaits = 0;
  const EvalResult* fine_best = fine_res ? best_gait_at(refined, fine_res, &n_fine_gaits) : nullptr;
  auto stop = [](const EvalResult* r) { return r ? (r->early_stop.empty() ? "-" : "stopped") : ""; };
  std::string csv =
      "name,alpha,beta,gait_return,gait_ct,gait_eta,bc_return,bc_ct,bc_eta,ppo_return,ppo_ct,ppo_eta,ppo_"
      "minus_gait,gait_ct_pressure,gait_eta_pressure,ppo_ct_pressure,ppo_eta_pressure,fine_resolution,"
      "fine_gait_return,fine_gait_ct,fine_gait_eta,fine_ppo_return,fine_ppo_ct,fine_ppo_eta,fine_ppo_stop,"
      "fine_ppo_minus_gait,fine_best_gait,fine_best_gait_return,fine_best_gait_ct,fine_best_gait_eta,"
      "fine_ppo_minus_best_gait,fine_best_checkpoint,fine_best_checkpoint_return,opt_gait_return,opt_gait_ct,"
      "opt_gait_eta,ppo_minus_opt_gait,fine_opt_gait_return,fine_opt_gait_ct,fine_opt_gait_eta,fine_ppo_"
      "minus_"
      "opt_gait\n";
  csv += fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},", cfg.name(), f.alpha(),
      f.beta(), ret(gait), col(gait, "ct"), col(gait, "eta"), ret(bc), col(bc, "ct"), col(bc, "eta"),
      ret(ppo), col(ppo, "ct"), col(ppo, "eta"), ppo && gait ? fmt::format("{}", ppo->ret - gait->ret) : "",
      col(gait, "ct_pressure"), col(gait, "eta_pressure"), col(ppo, "ct_pressure"), col(ppo, "eta_pressure"),
      fine_res ? std::to_string(fine_res) : "", ret(fine_gait), col(fine_gait, "ct"), col(fine_gait, "eta"),
      ret(fine_ppo), col(fine_ppo, "ct"), col(fine_ppo, "eta"), stop(fine_ppo),
      fine_ppo && fine_gait ? fmt::format("{}", fine_ppo->ret - fine_gait->ret) : "");
  // The refined baseline: the best of the search's best gaits on that grid (its label names the rank).
  csv += fmt::format("{},{},{},{},{},", fine_best ? fine_best->label : "", ret(fine_best),
                     col(fine_best, "ct"), col(fine_best, "eta"),
                     fine_ppo && fine_best ? fmt::format("{}", fine_ppo->ret - fine_best->ret) : "");
  // The best of PPO's refined checkpoints there (job.refine_checkpoints > 1), for the record, not the
  // verdict.
  size_t n_fine_ckpts = 0;
  const EvalResult* fine_ckpt = fine_res ? best_checkpoint_at(refined, fine_res, &n_fine_ckpts) : nullptr;
  if (n_fine_ckpts < 2) fine_ckpt = nullptr;
  csv += fmt::format("{},{},", fine_ckpt ? fine_ckpt->label : "", ret(fine_ckpt));
  // The equal-budget baseline (job.gait_search.optimiser): the best of the first stage and the optimiser.
  csv += fmt::format("{},{},{},{},{},{},{},{}\n", ret(opt), col(opt, "ct"), col(opt, "eta"),
                     ppo && opt ? fmt::format("{}", ppo->ret - opt->ret) : "", ret(fine_opt),
                     col(fine_opt, "ct"), col(fine_opt, "eta"),
                     fine_ppo && fine_opt ? fmt::format("{}", fine_ppo->ret - fine_opt->ret) : "");
  write_file(run_dir + "/summary.csv", csv);
  return run_dir + "/summary.md";
}

}  // namespace fishrl
