#include "area_model.hpp"

#include "common/error.hpp"
#include "model_state.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <string>

namespace nvs::coarsen1d {

namespace {

constexpr int max_newton_iterations = 30;
constexpr double newton_relative_tolerance = 1e-14;

struct NeighbourPeak {
  double x, z;
  bool mirror;  // a wall's mirror image: the valley is on the wall, independent of heights
};

NeighbourPeak left_neighbour(const PeakLandscape& p, Boundary boundary, std::size_t i) {
  if (i > 0) return {p.x[i - 1], p.z[i - 1], false};
  if (boundary == Boundary::periodic) return {p.x.back() - p.length, p.z.back(), false};
  return {-p.x[0], p.z[0], true};
}

NeighbourPeak right_neighbour(const PeakLandscape& p, Boundary boundary, std::size_t i) {
  if (i + 1 < p.x.size()) return {p.x[i + 1], p.z[i + 1], false};
  if (boundary == Boundary::periodic) return {p.x.front() + p.length, p.z.front(), false};
  return {2.0 * p.length - p.x[i], p.z[i], true};
}

}  // namespace

void slopes_from_peaks(const PeakLandscape& peaks, Boundary boundary, double tan_alpha, std::vector<double>& l,
                       std::vector<double>& r) {
  const std::size_t n = peaks.x.size();
  l.resize(n);
  r.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const NeighbourPeak left = left_neighbour(peaks, boundary, i);
    const NeighbourPeak right = right_neighbour(peaks, boundary, i);
    // eq. 4.3 for the valleys either side of peak i
    l[i] = 0.5 * (peaks.x[i] - left.x) + (peaks.z[i] - left.z) / (2.0 * tan_alpha);
    r[i] = 0.5 * (right.x - peaks.x[i]) - (right.z - peaks.z[i]) / (2.0 * tan_alpha);
  }
}

std::vector<double> heap_areas(const PeakLandscape& peaks, Boundary boundary, double tan_alpha) {
  std::vector<double> l, r;
  slopes_from_peaks(peaks, boundary, tan_alpha, l, r);
  std::vector<double> areas(l.size());
  for (std::size_t i = 0; i < l.size(); ++i) {
    areas[i] = peaks.z[i] * (l[i] + r[i]) - 0.5 * tan_alpha * (l[i] * l[i] + r[i] * r[i]);
  }
  return areas;
}

void solve_heights(PeakLandscape& peaks, const std::vector<double>& target, Boundary boundary, double tan_alpha) {
  const std::size_t n = peaks.x.size();
  const auto size = static_cast<Eigen::Index>(n);
  std::vector<double> l, r;
  Eigen::VectorXd residual(size);
  Eigen::SparseMatrix<double> jacobian(size, size);
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  double height_scale = tan_alpha * peaks.length;
  for (double z : peaks.z) height_scale = std::max(height_scale, std::abs(z));
  double area_scale = 0.0;
  for (double a : target) area_scale = std::max(area_scale, std::abs(a));
  for (int iteration = 0; iteration < max_newton_iterations; ++iteration) {
    slopes_from_peaks(peaks, boundary, tan_alpha, l, r);
    triplets.clear();
    const double half_inverse_slope = 0.5 / tan_alpha;
    for (std::size_t i = 0; i < n; ++i) {
      residual[static_cast<Eigen::Index>(i)] =
          peaks.z[i] * (l[i] + r[i]) - 0.5 * tan_alpha * (l[i] * l[i] + r[i] * r[i]) - target[i];
      // dA_i/dz_j = delta_ij (l + r) + (z_i - tan(alpha) l_i) dl_i/dz_j + (z_i - tan(alpha) r_i) dr_i/dz_j
      const double left_valley = peaks.z[i] - tan_alpha * l[i];
      const double right_valley = peaks.z[i] - tan_alpha * r[i];
      const auto row = static_cast<Eigen::Index>(i);
      triplets.emplace_back(row, row, l[i] + r[i]);
      const std::size_t im = i > 0 ? i - 1 : n - 1;
      const std::size_t ip = i + 1 < n ? i + 1 : 0;
      if (!left_neighbour(peaks, boundary, i).mirror) {
        triplets.emplace_back(row, row, left_valley * half_inverse_slope);
        triplets.emplace_back(row, static_cast<Eigen::Index>(im), -left_valley * half_inverse_slope);
      }
      if (!right_neighbour(peaks, boundary, i).mirror) {
        triplets.emplace_back(row, row, right_valley * half_inverse_slope);
        triplets.emplace_back(row, static_cast<Eigen::Index>(ip), -right_valley * half_inverse_slope);
      }
    }
    if (residual.cwiseAbs().maxCoeff() <= newton_relative_tolerance * area_scale) return;
    jacobian.setFromTriplets(triplets.begin(), triplets.end());
    lu.compute(jacobian);
    if (lu.info() != Eigen::Success) {
      throw SolverError("area model: the height constraints dA/dz are singular (" + lu.lastErrorMessage() + ")");
    }
    const Eigen::VectorXd step = lu.solve(-residual);
    for (std::size_t i = 0; i < n; ++i) peaks.z[i] += step[static_cast<Eigen::Index>(i)];
    if (step.cwiseAbs().maxCoeff() <= newton_relative_tolerance * height_scale) return;
  }
  throw SolverError("area model: Newton on the area constraints did not converge in " +
                    std::to_string(max_newton_iterations) + " iterations");
}

namespace {

// The ODE of the area model: unknowns are the peak positions x_i; heights are solved inside.
class AreaSystem final : public OdeSystem {
 public:
  AreaSystem(const PeakLandscape& peaks, std::vector<double> areas, const ModelParams& params, double atol)
      : peaks_(peaks), areas_(std::move(areas)), params_(params), atol_(atol) {}

  std::size_t size() const override { return peaks_.x.size(); }

  int rhs(const double* y, double* ydot) override {
    if (!update(y)) return 1;
    for (std::size_t i = 0; i < size(); ++i) {
      if (!(l_[i] + r_[i] > 0.0)) return 1;
      const bool wall_heap = (i == 0 && peaks_.left_wall_heap) || (i + 1 == size() && peaks_.right_wall_heap);
      // eq. 4.1
      ydot[i] = wall_heap ? 0.0 : params_.C * (l_[i] - r_[i]) / (l_[i] * l_[i] + r_[i] * r_[i]);
    }
    return 0;
  }

  std::size_t root_count() const override { return 2 * size(); }

  void roots(const double* y, double* g) override {
    // On a failed height solve the last solved slopes stand in; the next step will fail anyway.
    update(y);
    for (std::size_t i = 0; i < size(); ++i) {
      g[2 * i] = l_[i];
      g[2 * i + 1] = r_[i];
    }
    if (peaks_.left_wall_heap) g[0] = 1.0;
    if (peaks_.right_wall_heap) g[2 * size() - 1] = 1.0;
  }

  bool jacobian(const double*, std::vector<JacobianEntry>&) override { return false; }
  bool band_is_exact() const override { return true; }
  int upper_bandwidth() const override { return static_cast<int>(size()) - 1; }
  int lower_bandwidth() const override { return static_cast<int>(size()) - 1; }
  double absolute_tolerance(std::size_t) const override { return atol_; }

  int root_component(std::size_t) const override { return -1; }
  bool invariant_correction(const double*, double*) const override { return false; }
  double characteristic_time() const override {
    const double mean_slope = peaks_.length / (2.0 * static_cast<double>(size()));
    return mean_slope * mean_slope / params_.C;
  }

  double time_scale(const double* y) override {
    std::vector<double> ydot(size());
    if (rhs(y, ydot.data()) != 0) return 1.0;
    double shortest = INFINITY;
    for (std::size_t i = 0; i < size(); ++i) {
      if (ydot[i] != 0.0) shortest = std::min(shortest, std::min(l_[i], r_[i]) / std::abs(ydot[i]));
    }
    return std::isfinite(shortest) && shortest > 0.0 ? shortest : 1.0;
  }

  const PeakLandscape& peaks() const { return peaks_; }
  const std::string& last_failure() const { return failure_; }

  // Solves the heights for positions y; false (with the reason kept) if Newton fails.
  bool update(const double* y) {
    std::copy(y, y + size(), peaks_.x.begin());
    try {
      solve_heights(peaks_, areas_, params_.boundary, params_.tan_alpha);
    } catch (const SolverError& e) {
      failure_ = e.what();
      return false;
    }
    slopes_from_peaks(peaks_, params_.boundary, params_.tan_alpha, l_, r_);
    return true;
  }

 private:
  PeakLandscape peaks_;
  std::vector<double> areas_;
  ModelParams params_;
  double atol_;
  std::vector<double> l_, r_;
  std::string failure_;
};

class AreaModelState final : public ModelState {
 public:
  AreaModelState(const Landscape& initial, const ModelParams& params, double atol, double bed_height_fraction)
      : params_(params), atol_(atol) {
    const Profile profile = reconstruct_profile(initial, params.tan_alpha);
    const double length = initial.total_length();
    // Lift the profile so that its mean height above the floor is the stated bed height.
    double area_above_first_valley = 0.0;
    for (std::size_t i = 0; i < initial.size(); ++i) {
      const double base = i == 0 ? 0.0 : profile.valley_z[i - 1];
      area_above_first_valley += (profile.peak_z[i] + base) * 0.5 * initial.l[i] +
                                 (profile.peak_z[i] + profile.valley_z[i]) * 0.5 * initial.r[i];
    }
    const double lift = bed_height_fraction * length - area_above_first_valley / length;
    peaks_.length = length;
    peaks_.left_wall_heap = initial.left_wall_heap;
    peaks_.right_wall_heap = initial.right_wall_heap;
    for (std::size_t i = 0; i < initial.size(); ++i) {
      peaks_.x.push_back(profile.peak_x[i]);
      peaks_.z.push_back(profile.peak_z[i] + lift);
      ids_.push_back(static_cast<int>(i));
    }
    areas_ = heap_areas(peaks_, params.boundary, params.tan_alpha);
    rebuild();
  }

  OdeSystem& system() override { return *system_; }
  void state_vector(std::vector<double>& y) const override { y = peaks_.x; }

  void load(const std::vector<double>& y) override {
    if (!system_->update(y.data())) throw SolverError("area model at a merge interval's end: " + system_->last_failure());
    peaks_ = system_->peaks();
    refresh_landscape();
  }

  const Landscape& landscape() const override { return landscape_; }

  EventKind apply_event(std::size_t heap, Side side) override {
    const std::size_t last = peaks_.x.size() - 1;
    EventKind kind = EventKind::merge;
    if (params_.boundary == Boundary::walls && side == Side::left && heap == 0) {
      peaks_.x[0] = 0.0;
      peaks_.left_wall_heap = true;
      kind = EventKind::wall;
    } else if (params_.boundary == Boundary::walls && side == Side::right && heap == last) {
      peaks_.x[last] = peaks_.length;
      peaks_.right_wall_heap = true;
      kind = EventKind::wall;
    } else {
      // In peak form a merge deletes the peak: its neighbour's slope already runs through it.
      const std::size_t into = side == Side::right ? (heap == last ? 0 : heap + 1) : (heap == 0 ? last : heap - 1);
      areas_[into] += areas_[heap];
      if (heap == 0) peaks_.left_wall_heap = false;
      if (heap == last) peaks_.right_wall_heap = false;
      const auto offset = static_cast<std::ptrdiff_t>(heap);
      peaks_.x.erase(peaks_.x.begin() + offset);
      peaks_.z.erase(peaks_.z.begin() + offset);
      areas_.erase(areas_.begin() + offset);
      ids_.erase(ids_.begin() + offset);
    }
    solve_heights(peaks_, areas_, params_.boundary, params_.tan_alpha);
    rebuild();
    return kind;
  }

  const std::vector<int>& ids() const override { return ids_; }

  Snapshot snapshot(double t) const override {
    Snapshot s;
    s.t = t;
    s.ids = ids_;
    s.x = peaks_.x;
    s.z = peaks_.z;
    s.l = landscape_.l;
    s.r = landscape_.r;
    return s;
  }

 private:
  void refresh_landscape() {
    slopes_from_peaks(peaks_, params_.boundary, params_.tan_alpha, landscape_.l, landscape_.r);
    landscape_.left_wall_heap = peaks_.left_wall_heap;
    landscape_.right_wall_heap = peaks_.right_wall_heap;
  }

  void rebuild() {
    refresh_landscape();
    system_ = std::make_unique<AreaSystem>(peaks_, areas_, params_, atol_);
  }

  ModelParams params_;
  double atol_;
  PeakLandscape peaks_;
  std::vector<int> ids_;       // stable heap ids
  std::vector<double> areas_;  // each heap's area, constant between merges, summed at a merge
  Landscape landscape_;
  std::unique_ptr<AreaSystem> system_;
};

}  // namespace

std::unique_ptr<ModelState> make_area_model_state(const Landscape& initial, const ModelParams& params, double atol,
                                                  double bed_height_fraction) {
  return std::make_unique<AreaModelState>(initial, params, atol, bed_height_fraction);
}

}  // namespace nvs::coarsen1d
