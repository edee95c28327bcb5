// cone_work_precision (work_precision.hpp): the cone model's cell integrals and merge times against
// their cost.
#include "coarsen2d/work_precision.hpp"

#include "coarsen2d/cell_integrals.hpp"
#include "coarsen2d/initial_cones.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace nvs::coarsen2d {

namespace {

constexpr int reference_points = 32;
constexpr double reference_tolerance = 1e-16;
constexpr double reference_rtol = 1e-12;
constexpr double min_timing_seconds = 0.1;

double cell_error(const CellIntegrals& c, const CellIntegrals& reference) {
  const double scale = reference.I3 / std::sqrt(reference.area);
  return std::max({std::abs(c.area - reference.area) / reference.area, std::abs(c.I3 - reference.I3) / reference.I3,
                   std::abs(c.material - reference.material) / reference.material,
                   std::hypot(c.Ic - reference.Ic, c.Is - reference.Is) / scale});
}

struct MergeComparison {
  double max_relative_error = 0.0;
  int matching = 0;
};

MergeComparison compare_merges(const RunResult& run, const RunResult& reference) {
  MergeComparison c;
  for (std::size_t k = 0; k < run.events.size() && k < reference.events.size(); ++k) {
    const MergeEvent &a = run.events[k], &b = reference.events[k];
    if (a.heap != b.heap || a.into != b.into) break;
    c.max_relative_error = std::max(c.max_relative_error, std::abs(a.time - b.time) / b.time);
    ++c.matching;
  }
  return c;
}

std::vector<CellPrecisionRow> cell_rows(const std::vector<Cone>& state, const ConeModel& model) {
  std::vector<CellPrecisionRow> rows;
  const auto reference_cells = cone_cells(state, model, {reference_points, reference_tolerance});
  for (const double tolerance : {1e-6, 1e-9, 1e-12, 1e-15}) {
    for (const int points : {4, 6, 8, 12, 16, 24}) {
      const CellOptions options{points, tolerance};
      std::vector<CellIntegrals> cells;
      long calls = 0;
      const auto t0 = std::chrono::steady_clock::now();
      double elapsed = 0.0;
      do {
        cells = cone_cells(state, model, options);
        ++calls;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } while (elapsed < min_timing_seconds);
      double error = 0.0;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (!reference_cells[i].hidden) error = std::max(error, cell_error(cells[i], reference_cells[i]));
      }
      rows.push_back({points, tolerance, error, elapsed / static_cast<double>(calls)});
    }
  }
  return rows;
}

}  // namespace

ConeWorkPrecision cone_work_precision(int cell_heaps, int heaps, std::uint64_t seed) {
  const ConeModel model;
  ConeWorkPrecision result;
  result.cells = cell_rows(initial_cones(cell_heaps, Layout::random, seed, 0, model), model);

  const std::vector<Cone> run_state = initial_cones(heaps, Layout::grid, seed, 0, model);
  RunOptions reference_options;
  reference_options.rtol = reference_rtol;
  const RunResult reference = simulate_cones(run_state, model, reference_options);
  result.reference_merges = reference.events.size();
  RunOptions check_options = reference_options;
  check_options.heights = HeightMethod::newton;
  const MergeComparison check = compare_merges(simulate_cones(run_state, model, check_options), reference);
  result.reference_newton_difference = check.max_relative_error;
  result.reference_newton_matching_merges = check.matching;
  auto row = [&](const RunOptions& options) {
    const RunResult r = simulate_cones(run_state, model, options);
    const MergeComparison c = compare_merges(r, reference);
    result.merges.push_back({options.heights, options.cells.quadrature_points, options.rtol, c.max_relative_error,
                             r.wall_time_s, r.steps, r.rhs_evaluations, c.matching});
  };
  for (const HeightMethod method : {HeightMethod::index_reduced, HeightMethod::newton}) {
    for (int e = 4; e <= 11; ++e) {
      RunOptions options;
      options.heights = method;
      options.rtol = std::pow(10.0, -e);
      row(options);
    }
  }
  for (const int points : {8, 12}) {
    RunOptions options;
    options.rtol = 1e-10;
    options.cells.quadrature_points = points;
    row(options);
  }
  return result;
}

}  // namespace nvs::coarsen2d
