#include "action_file.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fishrl::tools {
namespace {

class ActionFilePolicy final : public ActingPolicy {
 public:
  explicit ActionFilePolicy(std::vector<std::vector<float>> rows) : rows_(std::move(rows)) {}
  void reset(uint64_t) override {}
  Action act(std::span<const float>, uint32_t step, double) override {
    Action a;
    a.action = rows_[std::min<std::size_t>(step, rows_.size() - 1)];
    a.raw_action = a.action;
    return a;
  }

 private:
  std::vector<std::vector<float>> rows_;
};

}  // namespace

std::unique_ptr<ActingPolicy> read_action_file(const std::string& path, int act_dim) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--actions " + path + ": cannot be read");
  std::vector<std::vector<float>> rows;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (auto c = line.find('#'); c != std::string::npos) line.erase(c);
    for (char& ch : line)
      if (ch == ',' || ch == '\t') ch = ' ';
    std::istringstream ss(line);
    std::vector<float> row;
    std::string tok;
    while (ss >> tok) {
      try {
        std::size_t used = 0;
        row.push_back(std::stof(tok, &used));
        if (used != tok.size()) throw std::invalid_argument(tok);
      } catch (const std::exception&) {
        throw std::invalid_argument("--actions " + path + ":" + std::to_string(n) + ": '" + tok +
                                    "' is not a number");
      }
    }
    if (row.empty()) continue;
    if (int(row.size()) != act_dim)
      throw std::invalid_argument("--actions " + path + ":" + std::to_string(n) + ": " +
                                  std::to_string(row.size()) + " numbers, the environment takes " +
                                  std::to_string(act_dim) + " per step");
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw std::invalid_argument("--actions " + path + ": no action rows");
  return std::make_unique<ActionFilePolicy>(std::move(rows));
}

}  // namespace fishrl::tools
