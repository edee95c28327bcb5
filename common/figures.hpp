// Figures are rendered from the CSV tables a command has just written, by gnuplot scripts kept in
// scripts/figures/ (one script per figure family). Each script reads its tables from `dir` and
// writes PNG and SVG files beside them. A missing gnuplot is a warning, not a failure: the tables,
// which carry the results, are already written.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace nvs {

// Runs scripts/figures/<script>.gp with gnuplot's variable dir set to `dir`. Returns true when
// gnuplot ran and exited 0; otherwise prints why on stderr and returns false.
bool render_figures(const std::string& script, const std::filesystem::path& dir);

// As above, with further gnuplot string variables (name -> value) for scripts that draw one named
// table rather than a whole folder.
bool render_figures(const std::string& script, const std::filesystem::path& dir,
                    const std::vector<std::pair<std::string, std::string>>& variables);

std::filesystem::path figure_scripts_dir();

}  // namespace nvs
