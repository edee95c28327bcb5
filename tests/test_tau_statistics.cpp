// The ensemble statistics shared by the 1D and 2D models (common/tau_statistics), on synthetic
// merge times whose lifetimes are exponential with mean N^-2, so the exponent is known: -2.
// (1) the fitted exponent's bootstrap interval holds -2;
// (2) a state that only one realisation reaches (its lifetime counted once) does not steer the
//     bootstrap: a resample that draws that realisation several times has no spread at that state,
//     so the state stays out of the refit, and the interval equals the one computed without it.
#include "common/tau_statistics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

namespace {

constexpr int heaps = 30, last_common_state = 4, runs = 100;

nvs::MergeTimes synthetic_merge_times() {
  std::mt19937_64 stream(20261215);
  nvs::MergeTimes times(runs);
  for (auto& realisation : times) {
    double t = 0.0;
    for (int n = heaps; n >= last_common_state; --n) {
      std::exponential_distribution<double> lifetime(static_cast<double>(n) * n);
      t += lifetime(stream);
      realisation.push_back(t);
    }
  }
  return times;
}

nlohmann::json summary_of(const nvs::MergeTimes& times, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("nvs-tau-statistics-" + name + "-" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  nvs::TauExperiment experiment;
  experiment.heaps = heaps;
  experiment.seed = 7;
  experiment.fit_min = 3;
  experiment.fit_max = heaps;
  const nlohmann::json summary = nvs::write_tau_statistics(experiment, times, dir);
  std::filesystem::remove_all(dir);
  return summary;
}

}  // namespace

TEST_CASE("tau statistics: a state reached by one realisation does not steer the bootstrap interval", "[statistics]") {
  nvs::MergeTimes times = synthetic_merge_times();
  const nlohmann::json without = summary_of(times, "without");
  // Realisation 7 alone also ends its 3-heap state.
  times[7].push_back(times[7].back() + 0.3937125140499699);
  const nlohmann::json with = summary_of(times, "with");
  const double lo = with["exponent_ci95"][0], hi = with["exponent_ci95"][1];
  CHECK(lo < -2.0);
  CHECK(hi > -2.0);
  CHECK(with["exponent"].get<double>() == Approx(without["exponent"].get<double>()).epsilon(1e-12));
  CHECK(lo == Approx(without["exponent_ci95"][0].get<double>()).epsilon(1e-12));
  CHECK(hi == Approx(without["exponent_ci95"][1].get<double>()).epsilon(1e-12));
}
