// Figures are rendered from the CSV tables a command has just written, by gnuplot scripts kept in
// scripts/figures/ (one script per figure family). Each script reads its tables from `dir` and
// writes PNG and SVG files beside them. A missing gnuplot is a warning, not a failure: the tables,
// which carry the results, are already written.
#pragma once

#include <filesystem>
#include <string>

namespace nvs {

// Runs scripts/figures/<script>.gp with gnuplot's variable dir set to `dir`. Returns true when
// gnuplot ran and exited 0; otherwise prints why on stderr and returns false.
bool render_figures(const std::string& script, const std::filesystem::path& dir);

std::filesystem::path figure_scripts_dir();

}  // namespace nvs
