#pragma once
#include <string>
#include <vector>

namespace edwards::cli {

// Draws the PNG figures of an experiment's HDF5 file with scripts/plot_<kind>.py (matplotlib,
// through scripts/python.sh, which finds a python3 with h5py). Returns false, with a note on
// stderr, when that is not possible; the data file is complete either way.
bool draw_figures(const std::string& kind, const std::string& h5_path);

// Runs scripts/<name>.py with the given arguments the same way.
bool run_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace edwards::cli
