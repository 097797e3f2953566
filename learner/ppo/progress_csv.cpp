#include "progress_csv.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace fishrl::ppo {

size_t drop_rows_after(const std::string& path, const std::string& column, double last) {
  std::ifstream in(path);
  std::string header;
  if (!in || !std::getline(in, header)) return 0;
  std::stringstream hs(header);
  int col = -1, i = 0;
  for (std::string c; std::getline(hs, c, ','); ++i)
    if (c == column) col = i;
  if (col < 0) return 0;
  std::string kept = header + "\n", line;
  size_t dropped = 0;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (int k = 0; k <= col && std::getline(ls, cell, ','); ++k) {
    }
    if (!cell.empty() && std::strtod(cell.c_str(), nullptr) > last)
      ++dropped;
    else
      kept += line + "\n";
  }
  in.close();
  if (!dropped) return 0;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << kept;
    if (!out.flush()) throw std::runtime_error("cannot write " + tmp + ": " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot replace " + path + ": " + std::strerror(errno));
  return dropped;
}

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
