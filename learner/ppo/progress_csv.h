// DIR/progress.csv: one row per iteration (SB3 / CleanRL style). The columns are fixed by the first row (or
// by the header of an existing file, so a resumed run appends under the same header); keys missing from a row
// are left empty, keys not in the header are dropped (logged once).
#pragma once
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace fishrl::ppo {

// Drops the rows of `path` whose `column` is above `last` (a resumed run's rows after its checkpoint, which
// it writes again); returns how many. A missing file or column drops nothing.
size_t drop_rows_after(const std::string& path, const std::string& column, double last);

class ProgressCsv {
 public:
  explicit ProgressCsv(const std::string& path);  // appends if the file exists
  ~ProgressCsv();
  ProgressCsv(const ProgressCsv&) = delete;
  ProgressCsv& operator=(const ProgressCsv&) = delete;

  void row(const std::vector<std::pair<std::string, double>>& values);
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  std::vector<std::string> columns_;
  std::set<std::string> warned_;
};

}  // namespace fishrl::ppo
