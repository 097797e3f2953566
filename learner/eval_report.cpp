#include "eval_report.h"

#include <nlohmann/json.hpp>

namespace fishrl {

std::string eval_report_json(const EvalReport& r) {
  using Json = nlohmann::ordered_json;  // members in the order they are written, as readers expect them
  double sum = 0;
  Json results = Json::array();
  for (const auto& s : r.results) {
    sum += s.episode_return();
    Json e;
    e["episode_id"] = s.episode_id();
    e["return"] = s.episode_return();
    e["steps"] = s.steps();
    e["early_stop"] = s.early_stop().empty() ? Json(nullptr) : Json(s.early_stop());
    for (const auto& [k, v] : s.metrics()) e[k] = v;
    results.push_back(std::move(e));
  }
  Json abandoned = Json::array();
  for (const auto& [id, why] : r.abandoned) abandoned.push_back({{"episode_id", id}, {"reason", why}});
  Json j;
  j["checkpoint"] = r.checkpoint;
  j["weights_version"] = r.weights_version;
  j["episodes"] = r.results.size();
  j["mean_return"] = r.results.empty() ? 0.0 : sum / double(r.results.size());
  j["results"] = std::move(results);
  j["abandoned"] = std::move(abandoned);
  j["failed"] = r.failed.empty() ? Json(nullptr) : Json(r.failed);
  // Bytes that are not UTF-8 (a path, a worker's message) become U+FFFD instead of failing the report.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace fishrl
