// Fit of the mobility constant C of eq. 4.1 from peak trajectories (thesis Fig. 4.6-4.7): slope
// lengths per frame (columns, eq. 4.3 valleys or midpoints), dx/dt per heap from a centred local
// quadratic (gsl_multifit_linear), then dx/dt against (l - r)/(l^2 + r^2) through the origin
// (gsl_fit_mul). Outputs C, its standard error, R^2 and the points of Fig. 4.7.
#include "fit_c.hpp"

#include "common/csv_table.hpp"
#include "common/error.hpp"
#include "common/gsl_errors.hpp"
#include "common/number_format.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <utility>

namespace nvs::coarsen1d {

namespace {

constexpr double zero_slope_fraction = 1e-9;  // slope lengths <= this times L count as zero
constexpr double wall_slack_fraction = 1e-9;  // with walls, peaks may lie this far (times L) outside [0, L]
constexpr std::size_t min_samples = 3;
constexpr std::size_t quadratic_terms = 3;                // 1, tau, tau^2
constexpr double largest_exact_integer = 9007199254740992.0;  // 2^53: heap ids beyond are not exact

struct Row {
  double t = 0.0;
  long long heap = 0;
  double x = 0.0;
  double z = 0.0;
  double l = 0.0;
  double r = 0.0;
  int line = 0;
  bool moving = false;     // both slope lengths above zero: eq. 4.1 applies
  std::size_t epoch = 0;   // index of the landscape (set of heaps and of wall heaps) the frame belongs to
};

std::string where(const CsvTable& table, int line) { return table.source.string() + ":" + std::to_string(line); }

void validate_options(const FitCOptions& options) {
  if (!std::isfinite(options.length) || options.length <= 0.0) {
    throw InputError("fit-c: length L = " + format_double(options.length) + " must be positive and finite");
  }
  if (!std::isfinite(options.tan_alpha) || options.tan_alpha <= 0.0) {
    throw InputError("fit-c: tan alpha = " + format_double(options.tan_alpha) + " must be positive and finite");
  }
  if (options.half_window < 1) {
    throw InputError("fit-c: half window w = " + std::to_string(options.half_window) + " must be at least 1");
  }
}

ValleySource valley_source(const CsvTable& table) {
  const bool has_l = table.column("l") >= 0;
  const bool has_r = table.column("r") >= 0;
  if (has_l != has_r) {
    throw InputError(table.source.string() + ": has column " + (has_l ? "l" : "r") + " but not " +
                     (has_l ? "r" : "l") + " (give both slope lengths or neither)");
  }
  if (has_l) return ValleySource::columns;
  return table.column("z") >= 0 ? ValleySource::heights : ValleySource::midpoints;
}

std::vector<Row> rows_of(const CsvTable& table, ValleySource source, const FitCOptions& options) {
  const int col_z = table.column("z");
  const int col_l = table.column("l");
  const int col_r = table.column("r");
  const double slack = wall_slack_fraction * options.length;
  std::vector<Row> rows;
  rows.reserve(table.rows.size());
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto& values = table.rows[i];
    Row row;
    row.line = table.line_numbers[i];
    row.t = values[0];
    const double heap = values[1];
    if (heap != std::floor(heap) || std::abs(heap) > largest_exact_integer) {
      throw InputError(where(table, row.line) + ": heap = " + format_double(heap) + " is not an integer id");
    }
    row.heap = static_cast<long long>(heap);
    row.x = values[2];
    if (options.boundary == Boundary::walls && (row.x < -slack || row.x > options.length + slack)) {
      throw InputError(where(table, row.line) + ": x = " + format_double(row.x) + " lies outside the walls [0, " +
                       format_double(options.length) + "] (check the length L)");
    }
    if (col_z >= 0) row.z = values[static_cast<std::size_t>(col_z)];
    if (source == ValleySource::columns) {
      row.l = values[static_cast<std::size_t>(col_l)];
      row.r = values[static_cast<std::size_t>(col_r)];
      for (const auto& [name, value] : {std::pair{"l", row.l}, std::pair{"r", row.r}}) {
        if (value < 0.0) {
          throw InputError(where(table, row.line) + ": " + name + " = " + format_double(value) +
                           " is negative (slope lengths must be >= 0)");
        }
      }
    }
    rows.push_back(row);
  }
  return rows;
}

// Slope lengths of the heaps of one frame from their valleys (eq. 4.3, or midpoints when the
// heights are unknown); `frame` is reordered by position along the line.
void frame_slopes(std::vector<Row*>& frame, ValleySource source, const FitCOptions& options) {
  const double L = options.length;
  const auto position = [&](const Row* row) {
    return options.boundary == Boundary::periodic ? row->x - L * std::floor(row->x / L) : row->x;
  };
  std::sort(frame.begin(), frame.end(), [&](const Row* a, const Row* b) { return position(a) < position(b); });
  const std::size_t n = frame.size();
  const bool ring = options.boundary == Boundary::periodic;
  const std::size_t valleys = ring ? n : n - 1;
  for (std::size_t i = 0; i < valleys; ++i) {
    Row& left = *frame[i];
    Row& right = *frame[(i + 1) % n];
    const double gap = position(&right) + (i + 1 == n ? L : 0.0) - position(&left);
    const double rise = source == ValleySource::heights ? right.z - left.z : 0.0;
    // eq. 4.3, corrected sign: xv_i - x_i = (x_{i+1} - x_i)/2 - (z_{i+1} - z_i)/(2 tan alpha)
    left.r = 0.5 * gap - rise / (2.0 * options.tan_alpha);
    right.l = gap - left.r;
  }
  if (!ring) {  // the wall valleys stay on the walls
    frame.front()->l = position(frame.front());
    frame.back()->r = L - position(frame.back());
  }
}

template <auto Free>
struct GslFree {
  template <class T>
  void operator()(T* p) const { Free(p); }
};

// Least-squares quadratic in t over the 2 w + 1 samples centred on one sample; its derivative
// there is dx/dt. Times are centred and scaled to [-1, 1] so the design matrix is well conditioned.
class LocalQuadratic {
 public:
  explicit LocalQuadratic(std::size_t half_window)
      : w_(half_window),
        design_(require_gsl_allocation(gsl_matrix_alloc(2 * half_window + 1, quadratic_terms), "fit-c: design matrix")),
        x_(require_gsl_allocation(gsl_vector_alloc(2 * half_window + 1), "fit-c: sample vector")),
        coefficients_(require_gsl_allocation(gsl_vector_alloc(quadratic_terms), "fit-c: coefficient vector")),
        covariance_(require_gsl_allocation(gsl_matrix_alloc(quadratic_terms, quadratic_terms), "fit-c: covariance matrix")),
        work_(require_gsl_allocation(gsl_multifit_linear_alloc(2 * half_window + 1, quadratic_terms),
                                     "fit-c: least-squares workspace")) {}

  double derivative(const std::vector<const Row*>& series, std::size_t centre) {
    const double t0 = series[centre]->t;
    const double scale = std::max(series[centre + w_]->t - t0, t0 - series[centre - w_]->t);
    for (std::size_t j = 0; j < 2 * w_ + 1; ++j) {
      const Row& row = *series[centre - w_ + j];
      const double tau = (row.t - t0) / scale;
      gsl_matrix_set(design_.get(), j, 0, 1.0);
      gsl_matrix_set(design_.get(), j, 1, tau);
      gsl_matrix_set(design_.get(), j, 2, tau * tau);
      gsl_vector_set(x_.get(), j, row.x);
    }
    double chi2 = 0.0;
    const int status =
        gsl_multifit_linear(design_.get(), x_.get(), coefficients_.get(), covariance_.get(), &chi2, work_.get());
    if (status != GSL_SUCCESS) {
      throw SolverError("fit-c: local quadratic fit for heap " + std::to_string(series[centre]->heap) + " at t = " +
                        format_double(t0) + " failed: " + gsl_strerror(status));
    }
    return gsl_vector_get(coefficients_.get(), 1) / scale;
  }

 private:
  std::size_t w_;
  std::unique_ptr<gsl_matrix, GslFree<gsl_matrix_free>> design_;
  std::unique_ptr<gsl_vector, GslFree<gsl_vector_free>> x_;
  std::unique_ptr<gsl_vector, GslFree<gsl_vector_free>> coefficients_;
  std::unique_ptr<gsl_matrix, GslFree<gsl_matrix_free>> covariance_;
  std::unique_ptr<gsl_multifit_linear_workspace, GslFree<gsl_multifit_linear_free>> work_;
};

}  // namespace

std::string to_string(ValleySource source) {
  switch (source) {
    case ValleySource::columns: return "columns l,r";
    case ValleySource::heights: return "eq. 4.3 from z";
    case ValleySource::midpoints: return "midpoints";
  }
  return "unknown";
}

FitCResult fit_c(const std::filesystem::path& peaks_csv, const FitCOptions& options) {
  validate_options(options);
  const CsvTable table = read_numeric_csv(peaks_csv, {"t", "heap", "x"}, {"z", "l", "r"});
  FitCResult result;
  result.valleys = valley_source(table);
  result.window = 2 * options.half_window + 1;
  std::vector<Row> rows = rows_of(table, result.valleys, options);
  result.rows = rows.size();

  // Frames in time order, each heap once per frame.
  std::map<double, std::vector<Row*>> frames;
  for (Row& row : rows) frames[row.t].push_back(&row);
  const double zero_slope = zero_slope_fraction * options.length;
  std::vector<std::pair<long long, bool>> previous_landscape;
  std::size_t epoch = 0;
  for (auto& [t, frame] : frames) {
    std::sort(frame.begin(), frame.end(), [](const Row* a, const Row* b) { return a->heap < b->heap; });
    for (std::size_t i = 1; i < frame.size(); ++i) {
      if (frame[i]->heap == frame[i - 1]->heap) {
        throw InputError(where(table, frame[i]->line) + ": heap " + std::to_string(frame[i]->heap) + " at t = " +
                         format_double(t) + " repeats line " + std::to_string(frame[i - 1]->line));
      }
    }
    if (result.valleys != ValleySource::columns) frame_slopes(frame, result.valleys, options);
    std::vector<std::pair<long long, bool>> landscape;
    for (Row* row : frame) {
      row->moving = row->l > zero_slope && row->r > zero_slope;
      landscape.emplace_back(row->heap, row->moving);
    }
    std::sort(landscape.begin(), landscape.end());
    if (landscape != previous_landscape && !previous_landscape.empty()) ++epoch;
    previous_landscape = std::move(landscape);
    for (Row* row : frame) row->epoch = epoch;
  }

  // Each heap's own series, in time order; on the ring, undo any wrapping of x into [0, L).
  std::map<long long, std::vector<const Row*>> series;
  for (const auto& [t, frame] : frames) {
    for (Row* row : frame) {
      auto& s = series[row->heap];
      if (options.boundary == Boundary::periodic && !s.empty()) {
        row->x -= options.length * std::round((row->x - s.back()->x) / options.length);
      }
      s.push_back(row);
    }
  }

  const std::size_t w = static_cast<std::size_t>(options.half_window);
  LocalQuadratic quadratic(w);
  std::set<long long> contributing;
  std::vector<double> q, dxdt;
  for (const auto& [heap, s] : series) {
    for (std::size_t k = 0; k < s.size(); ++k) {
      const Row& row = *s[k];
      if (!row.moving) {
        ++result.skipped_slope;
        continue;
      }
      // the window must lie in the series and in one landscape (epochs only grow with t)
      if (k < w || k + w >= s.size() || s[k - w]->epoch != s[k + w]->epoch) {
        ++result.skipped_window;
        continue;
      }
      FitCPoint point;
      point.heap = heap;
      point.t = row.t;
      point.q = (row.l - row.r) / (row.l * row.l + row.r * row.r);  // eq. 4.1 without C
      point.dxdt = quadratic.derivative(s, k);
      q.push_back(point.q);
      dxdt.push_back(point.dxdt);
      result.points.push_back(point);
      contributing.insert(heap);
    }
  }
  result.samples = q.size();
  result.heaps = contributing.size();
  if (result.samples < min_samples) {
    throw InputError(peaks_csv.string() + ": only " + std::to_string(result.samples) + " usable samples (need at least " +
                     std::to_string(min_samples) + "): of " + std::to_string(result.rows) + " rows, " +
                     std::to_string(result.skipped_slope) + " have a zero slope length and " +
                     std::to_string(result.skipped_window) + " lack a full window of " + std::to_string(result.window) +
                     " samples inside one landscape");
  }
  double sum_q2 = 0.0;
  for (const double value : q) sum_q2 += value * value;
  if (sum_q2 == 0.0) {
    throw InputError(peaks_csv.string() + ": every usable sample has l = r, so dx/dt does not depend on C");
  }

  double c1 = 0.0, cov11 = 0.0, sumsq = 0.0;
  require_gsl_success(gsl_fit_mul(q.data(), 1, dxdt.data(), 1, q.size(), &c1, &cov11, &sumsq),
                      "fit-c: dx/dt against (l - r)/(l^2 + r^2) through the origin (gsl_fit_mul)");
  result.C = c1;
  result.C_stderr = std::sqrt(cov11);
  double mean = 0.0;
  for (const double value : dxdt) mean += value;
  mean /= static_cast<double>(dxdt.size());
  double total = 0.0;
  for (const double value : dxdt) total += (value - mean) * (value - mean);
  result.r_squared = total > 0.0 ? 1.0 - sumsq / total : 0.0;
  return result;
}

}  // namespace nvs::coarsen1d
