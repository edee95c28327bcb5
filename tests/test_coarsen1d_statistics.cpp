// Ensemble statistics and the work-precision study against known answers:
//  - synthetic ensembles whose N-state lifetimes are drawn exponential with mean 2 N^-3: tau_N
//    within its standard error of 2 N^-3, the fitted exponent's 95 % interval covering -3, KS
//    distances below the 1 % critical value, tau_N.csv and summary.json as the contract says;
//  - work-precision on a small set: the two references agree, and tightening the tolerance
//    reduces every integrator's merge-time error.
#include "coarsen1d/ensemble_statistics.hpp"
#include "coarsen1d/work_precision.hpp"
#include "common/csv_table.hpp"
#include "common/random_streams.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace nvs::coarsen1d;

namespace {

EnsembleData synthetic_ensemble(int runs, int heaps, std::uint64_t seed) {
  EnsembleData data;
  data.spec.runs = runs;
  data.spec.initial.heaps = heaps;
  data.spec.seed = seed;
  data.slope_counts.assign(static_cast<std::size_t>(heaps) + 1, {});
  for (int r = 0; r < runs; ++r) {
    auto stream = nvs::realisation_stream(seed, static_cast<std::uint64_t>(r));
    RealisationRecord record;
    record.index = static_cast<std::uint64_t>(r);
    double t = 0.0;
    for (int n = heaps; n >= 2; --n) {
      t += -2.0 * std::pow(n, -3.0) * std::log(nvs::uniform_open01(stream));
      record.merge_times.push_back(t);
    }
    data.records.push_back(record);
  }
  return data;
}

}  // namespace

TEST_CASE("ensemble statistics recover a known exponential-lifetime power law", "[coarsen1d][statistics]") {
  const auto dir = std::filesystem::temp_directory_path() / ("nvs-stats-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const EnsembleData data = synthetic_ensemble(2000, 60, 17);
  const auto summary = write_ensemble_statistics(data, dir, "test");
  const auto table = nvs::read_numeric_csv(dir / "tau_N.csv", {"N", "mean_tau", "stderr", "count"});
  REQUIRE(table.rows.size() == 59);
  int within_three_sigma = 0;
  for (const auto& row : table.rows) {
    const double expected = 2.0 * std::pow(row[0], -3.0);
    CHECK(row[3] == 2000);
    // exponential: the standard error is mean / sqrt(n)
    CHECK(row[2] == Approx(expected / std::sqrt(2000.0)).epsilon(0.15));
    within_three_sigma += std::abs(row[1] - expected) < 3.0 * row[2];
  }
  CHECK(within_three_sigma >= 57);
  const double lo = summary["exponent_ci95"][0].get<double>();
  const double hi = summary["exponent_ci95"][1].get<double>();
  CHECK(lo < -3.0);
  CHECK(hi > -3.0);
  CHECK(summary["exponent"].get<double>() == Approx(-3.0).margin(3.0 * (hi - lo)));
  CHECK(summary["fit_range"][0] == 3);
  CHECK(summary["fit_range"][1] == 50);
  for (const auto& [n, distance] : summary["ks_exponential"].items()) {
    CHECK(distance.get<double>() < 1.63 / std::sqrt(2000.0));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("work-precision: references agree and errors fall with the tolerance", "[coarsen1d][work-precision]") {
  WorkPrecisionSpec spec;
  spec.realisations = 3;
  spec.heaps = 12;
  spec.rtols = {1e-4, 1e-9};
  spec.fit_min = 3;
  spec.fit_max = 10;
  const WorkPrecisionResult result = run_work_precision(spec);
  CHECK(result.reference_disagreement < 1e-9);
  REQUIRE(result.rows.size() == 2 * all_integrators().size());
  for (std::size_t i = 0; i < result.rows.size(); i += 2) {
    const auto& loose = result.rows[i];
    const auto& tight = result.rows[i + 1];
    INFO(to_string(loose.integrator));
    CHECK(tight.max_rel_error < loose.max_rel_error);
    CHECK(tight.max_rel_error < 1e-5);
    CHECK(tight.rhs_evals > loose.rhs_evals);
  }
}
