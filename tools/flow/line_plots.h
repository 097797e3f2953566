// Line plots (wake profiles, energy per link, midline) are drawn by plot_flow.py with matplotlib from the
// CSVs the tool writes; Python is optional: without it (or without matplotlib) the CSVs stay and a warning
// says the PNG line plots were skipped.
#pragma once
#include <optional>
#include <string>

namespace fishrl::flow {

// The plotting script: next to the executable (the build copies it to bin/), else in the source tree.
std::optional<std::string> find_plot_script();

// A Python that can import matplotlib: `preferred` if given, else $FISHRL_PYTHON, python3 on the PATH, then
// /usr/bin/python3 (a PATH python3 from pyenv or a venv may lack the distribution's matplotlib).
std::optional<std::string> find_matplotlib_python(const std::string& preferred = "");

// Runs `python script out_dir`; true if it exited with 0. Its output goes to stderr.
bool run_plot_script(const std::string& python, const std::string& script, const std::string& out_dir);

}  // namespace fishrl::flow
