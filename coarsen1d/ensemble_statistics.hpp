// Statistics of a 1D ensemble (docs/design.md section 4.6): the tau_N statistics shared with 2D
// (common/tau_statistics.hpp) plus the slope-length histograms of the 1D model.
#pragma once

#include "coarsen1d/ensemble.hpp"

#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

namespace nvs::coarsen1d {

// Writes tau_N.csv, tau_N_fit.csv, N_of_t.csv, lifetime_distribution.csv, slope_histograms.csv,
// summary.json, and renders the figures; returns the summary.
nlohmann::json write_ensemble_statistics(const EnsembleData& data, const std::filesystem::path& dir,
                                         const nlohmann::json& tolerance_basis);

}  // namespace nvs::coarsen1d
