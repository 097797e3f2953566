#include "progress_csv.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace fishrl::ppo {

ProgressCsv::ProgressCsv(const std::string& path) : path_(path) {
  {
    std::ifstream in(path);
    std::string header;
    if (in && std::getline(in, header) && !header.empty()) {
      std::stringstream ss(header);
      std::string c;
      while (std::getline(ss, c, ',')) columns_.push_back(c);
    }
  }
  f_ = std::fopen(path.c_str(), "a");
  if (!f_) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
}

ProgressCsv::~ProgressCsv() {
  if (f_) std::fclose(f_);
}

void ProgressCsv::row(const std::vector<std::pair<std::string, double>>& values) {
  if (columns_.empty()) {
    for (auto& [k, v] : values) columns_.push_back(k);
    for (size_t i = 0; i < columns_.size(); ++i) std::fprintf(f_, "%s%s", i ? "," : "", columns_[i].c_str());
    std::fprintf(f_, "\n");
  }
  std::map<std::string, double> m(values.begin(), values.end());
  for (auto& [k, v] : values)
    if (std::find(columns_.begin(), columns_.end(), k) == columns_.end() && warned_.insert(k).second)
      spdlog::warn("{}: column '{}' is not in the header; dropped", path_, k);
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) std::fputc(',', f_);
    auto it = m.find(columns_[i]);
    if (it != m.end() && std::isfinite(it->second))
      std::fprintf(f_, "%.10g", it->second);
    else if (it != m.end())
      std::fprintf(f_, "nan");
  }
  std::fputc('\n', f_);
  std::fflush(f_);
}

}  // namespace fishrl::ppo
