#include "line_plots.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#ifndef FISHRL_FLOW_SOURCE_DIR
#define FISHRL_FLOW_SOURCE_DIR ""
#endif

namespace fishrl::flow {
namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::optional<std::string> find_plot_script() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> where;
  if (!ec) {
    where.push_back(exe.parent_path() / "plot_flow.py");  // the build's bin/
    where.push_back(exe.parent_path().parent_path() / "share" / "fishrl" / "plot_flow.py");  // installed
  }
  where.push_back(fs::path(FISHRL_FLOW_SOURCE_DIR) / "plot_flow.py");
  for (const auto& p : where)
    if (fs::is_regular_file(p, ec)) return p.string();
  return std::nullopt;
}

std::optional<std::string> find_matplotlib_python(const std::string& preferred) {
  std::vector<std::string> cands;
  if (!preferred.empty()) cands.push_back(preferred);
  if (const char* e = std::getenv("FISHRL_PYTHON"); e && *e) cands.push_back(e);
  cands.push_back("python3");
  cands.push_back("/usr/bin/python3");
  for (const auto& c : cands) {
    const std::string cmd = shell_quote(c) + " -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return c;
  }
  return std::nullopt;
}

bool run_plot_script(const std::string& python, const std::string& script, const std::string& out_dir) {
  const std::string cmd =
      shell_quote(python) + " " + shell_quote(script) + " " + shell_quote(out_dir) + " 1>&2";
  return std::system(cmd.c_str()) == 0;
}

}  // namespace fishrl::flow
