#include "coarsen2d/cone_dynamics.hpp"

#include "coarsen2d/volume_constraint.hpp"
#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/sundials_support.hpp"

#include <cvode/cvode.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <memory>
#include <chrono>
#include <cmath>
#include <cstdlib>

namespace nvs::coarsen2d {

namespace {

constexpr long max_steps_per_interval = 10'000'000;
constexpr double first_step_fraction = 1e-4;  // of the heaps' time scale
constexpr double max_step_fraction = 0.1;     // steps beyond this would jump past neighbours' approach
constexpr double max_extrapolation = 4.0;     // in units of the last interval between solves
constexpr double linearisation_limit = 1e-5;  // largest relative material residual corrected by one linear step

class Interval {
 public:
  Interval(std::vector<HeapState>& heaps, const ConeModel& model, const RunOptions& options, double relaxation_time)
      : heaps_(heaps), model_(model), options_(options), relaxation_time_(relaxation_time) {
    for (const HeapState& h : heaps_) {
      reference_heights_.push_back(h.cone.h);
      materials_.push_back(h.material);
    }
  }

  // Unknowns of the ODE: (x, y) of every heap, then (index-reduced) every height minus its value at
  // the interval's start, so that the heights' tolerance is absolute and can be set apart from rtol.
  std::size_t unknowns() const { return (options_.heights == HeightMethod::index_reduced ? 3 : 2) * heaps_.size(); }
  double reference_height(std::size_t i) const { return reference_heights_[i]; }

  // The right-hand side at state y and time t; leaves the cells of that state in cells().
  void rates(double t, const double* y, double* dy) {
    if (options_.heights == HeightMethod::index_reduced) index_reduced_rates(y, dy);
    else newton_rates(t, y, dy);
  }

  // Roots: per heap, nearest neighbour distance minus the merge distance; then its distance to the
  // nearest wall it is not yet pinned to.
  void roots(const double* y, double* g) const {
    const std::size_t n = heaps_.size();
    for (std::size_t i = 0; i < n; ++i) {
      double nearest = model_.L;
      if (i < cells_.size()) {
        for (int j : cells_[i].neighbours) {
          const double dx = separation(y[2 * i], y[2 * j], model_), dy = separation(y[2 * i + 1], y[2 * j + 1], model_);
          nearest = std::min(nearest, std::sqrt(dx * dx + dy * dy));
        }
      }
      g[i] = nearest - options_.merge_distance * model_.L;
      double wall = model_.L;
      if (model_.bc == BoxBoundary::walls) {
        if (!heaps_[i].on_wall_x) wall = std::min({wall, y[2 * i], model_.L - y[2 * i]});
        if (!heaps_[i].on_wall_y) wall = std::min({wall, y[2 * i + 1], model_.L - y[2 * i + 1]});
      }
      g[n + i] = wall;
    }
  }

  long long newton_iterations() const { return newton_iterations_; }
  const std::vector<CellIntegrals>& cells() const { return cells_; }
  // Heights of the last right-hand side, on the constraint (index-reduced: after its correction).
  double corrected_height(std::size_t i) const {
    return options_.heights == HeightMethod::index_reduced ? corrected_heights_[i] : cones_[i].h;
  }
  // Largest relative |M_i - M_i^0| at the corrected heights of the last right-hand side (evaluates the cells there).
  double constraint_residual() const {
    std::vector<Cone> cones = cones_;
    for (std::size_t i = 0; i < cones.size(); ++i) cones[i].h = corrected_height(i);
    const std::vector<CellIntegrals> cells = cone_cells(cones, model_, options_.cells);
    double worst = 0.0;
    for (std::size_t i = 0; i < cones.size(); ++i) worst = std::max(worst, std::abs(cells[i].material - materials_[i]) / materials_[i]);
    return worst;
  }
  std::string last_failure;  // why the last right-hand side could not be evaluated

 private:
  void set_apexes(const double* y) {
    cones_.resize(heaps_.size());
    for (std::size_t i = 0; i < heaps_.size(); ++i) {
      cones_[i].x = into_box(y[2 * i], model_);
      cones_[i].y = into_box(y[2 * i + 1], model_);
    }
  }

  // The neighbours of the last right-hand side's cells: the next one's state is near, so they are
  // its cells' neighbours too, but for an edge flip now and then (cone_cells_near checks). None
  // before the first, or if a heap was hidden.
  std::vector<std::vector<int>> neighbours_of_last_cells() const {
    std::vector<std::vector<int>> neighbours;
    if (cells_.size() != heaps_.size()) return neighbours;
    for (const CellIntegrals& c : cells_) {
      if (c.hidden) return {};
      neighbours.push_back(c.neighbours);
    }
    return neighbours;
  }

  void apex_velocities(double* dy) const {
    for (std::size_t i = 0; i < heaps_.size(); ++i) {
      const auto [vx, vy] = peak_velocity(cells_[i], model_.C);
      dy[2 * i] = heaps_[i].on_wall_x ? 0.0 : vx;
      dy[2 * i + 1] = heaps_[i].on_wall_y ? 0.0 : vy;
    }
  }

  // The heights in y are the integrator's; they drift off the constraint by its local error, and
  // near a merge the materials are extremely sensitive to them (dM_i/dh_i reaches 1e5 times the
  // cell's area: a relative height error of 1e-7 is a material error of 10 %). So the right-hand
  // side corrects the heights by one Newton step, dh = -(dM/dh)^-1 (M - M^0), and the velocities
  // to first order in dh through the moments' height derivatives. Measured (docs/coarsen2d.md),
  // the material error after that step is below 3 r^2 for a largest relative residual r before it
  // (6e-10 at most over a 400-heap run with linearisation_limit 1e-5);
  // above linearisation_limit, Newton iterations in full (solve_heights) bring it there first.
  // The heights in y relax towards the corrected ones over relaxation_time.
  void index_reduced_rates(const double* y, double* dy) {
    const std::size_t n = heaps_.size();
    set_apexes(y);
    for (std::size_t i = 0; i < n; ++i) cones_[i].h = reference_heights_[i] + y[2 * n + i];
    std::vector<double> ode_heights(n);
    for (std::size_t i = 0; i < n; ++i) ode_heights[i] = cones_[i].h;
    HeightSolveOptions rough;
    rough.rel_tol = linearisation_limit;
    HeightSolve solve = solve_heights(cones_, materials_, model_, options_.cells, rough, neighbours_of_last_cells());
    newton_iterations_ += solve.iterations;
    cells_ = std::move(solve.cells);
    const ConstraintLinearisation linearisation(cells_);
    const std::vector<double> correction = linearisation.height_correction(materials_);
    corrected_heights_.resize(n);
    for (std::size_t i = 0; i < n; ++i) corrected_heights_[i] = cones_[i].h + correction[i];
    apex_velocities(dy);
    for (std::size_t i = 0; i < n; ++i) {
      const CellIntegrals& c = cells_[i];
      if (!(c.I3 > 0.0)) continue;
      std::array<double, 3> change{};
      for (std::size_t k = 0; k < 3; ++k) change[k] = c.dI_dh_self[k] * correction[i];
      for (const auto& [j, d] : c.dI_dh_neighbours) {
        for (std::size_t k = 0; k < 3; ++k) change[k] += d[k] * correction[static_cast<std::size_t>(j)];
      }
      if (!heaps_[i].on_wall_x) dy[2 * i] += -model_.C * (change[0] - c.Ic / c.I3 * change[2]) / c.I3;
      if (!heaps_[i].on_wall_y) dy[2 * i + 1] += -model_.C * (change[1] - c.Is / c.I3 * change[2]) / c.I3;
    }
    const std::vector<double> velocities(dy, dy + 2 * n);
    const std::vector<double> heights = linearisation.height_rates(velocities);
    for (std::size_t i = 0; i < n; ++i) dy[2 * n + i] = heights[i] + (corrected_heights_[i] - ode_heights[i]) / relaxation_time_;
  }

  // The Newton solve starts from the heights extrapolated linearly in time from the last two
  // solves, which saves about one iteration per call against starting from the last heights.
  void newton_rates(double t, const double* y, double* dy) {
    const std::size_t n = heaps_.size();
    const bool extrapolate = history_.size() == 2 && history_[1].first != history_[0].first;
    const double weight = extrapolate ? (t - history_[1].first) / (history_[1].first - history_[0].first) : 0.0;
    set_apexes(y);
    for (std::size_t i = 0; i < n; ++i) {
      cones_[i].h = heaps_[i].cone.h;
      if (extrapolate && std::abs(weight) <= max_extrapolation) {
        const double guess = history_[1].second[i] + weight * (history_[1].second[i] - history_[0].second[i]);
        if (guess > 0.0) cones_[i].h = guess;
      }
    }
    HeightSolve solve = solve_heights(cones_, materials_, model_, options_.cells, {}, neighbours_of_last_cells());
    newton_iterations_ += solve.iterations;
    cells_ = std::move(solve.cells);
    std::vector<double> heights(n);
    for (std::size_t i = 0; i < n; ++i) heights[i] = cones_[i].h;
    if (history_.empty() || t != history_.back().first) {
      if (history_.size() == 2) history_.erase(history_.begin());
      history_.emplace_back(t, std::move(heights));
    }
    for (std::size_t i = 0; i < n; ++i) heaps_[i].cone.h = cones_[i].h;  // warm start of the next solve
    apex_velocities(dy);
  }

  std::vector<HeapState>& heaps_;
  const ConeModel& model_;
  const RunOptions& options_;
  double relaxation_time_;
  std::vector<double> reference_heights_, materials_, corrected_heights_;
  std::vector<Cone> cones_;
  std::vector<CellIntegrals> cells_;
  std::vector<std::pair<double, std::vector<double>>> history_;  // (t, heights) of the last two Newton solves
  long long newton_iterations_ = 0;
};

// Rate at which the distance between apexes i and j falls, from their velocities at y.
// Rates dy at the root's state y, evaluated by the caller.
double closing_speed_of(const double* y, const std::vector<double>& dy, std::size_t i, std::size_t j, const ConeModel& model) {
  const double dx = separation(y[2 * i], y[2 * j], model), dyy = separation(y[2 * i + 1], y[2 * j + 1], model);
  const double d = std::hypot(dx, dyy);
  if (!(d > 0.0)) return 0.0;
  return -((dy[2 * j] - dy[2 * i]) * dx + (dy[2 * j + 1] - dy[2 * i + 1]) * dyy) / d;
}

int rhs_callback(sunrealtype t, N_Vector y, N_Vector dy, void* user) {
  try {
    static_cast<Interval*>(user)->rates(t, N_VGetArrayPointer(y), N_VGetArrayPointer(dy));
    return 0;
  } catch (const SolverError& e) {
    static_cast<Interval*>(user)->last_failure = e.what();
    return 1;  // recoverable: CVODE retries with a smaller step
  }
}

int root_callback(sunrealtype, N_Vector y, sunrealtype* g, void* user) {
  static_cast<Interval*>(user)->roots(N_VGetArrayPointer(y), g);
  return 0;
}

std::vector<HeapState> initial_heaps(const std::vector<Cone>& initial, const ConeModel& model, const CellOptions& cells) {
  const auto integrals = cone_cells(initial, model, cells);
  std::vector<HeapState> heaps;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (integrals[i].hidden || !(integrals[i].material > 0.0)) {
      throw InputError("heap " + std::to_string(i) + " at (" + format_double(initial[i].x) + ", " +
                       format_double(initial[i].y) + ") is hidden under a neighbour or has no material above the floor");
    }
    HeapState h;
    h.id = static_cast<int>(i);
    h.cone = initial[i];
    h.material = integrals[i].material;
    if (model.bc == BoxBoundary::walls) {
      h.on_wall_x = initial[i].x == 0.0 || initial[i].x == model.L;
      h.on_wall_y = initial[i].y == 0.0 || initial[i].y == model.L;
    }
    heaps.push_back(h);
  }
  return heaps;
}

void squeeze_merge(std::vector<HeapState>& heaps, const ConeModel& model, const CellOptions& cell_options, double t,
                   RunResult& result) {
  std::vector<Cone> cones;
  for (const HeapState& h : heaps) cones.push_back(h.cone);
  const std::vector<CellIntegrals> cells = cone_cells(cones, model, cell_options);
  std::size_t lower = heaps.size(), higher = heaps.size();
  double smallest = INFINITY;
  for (std::size_t i = 0; i < heaps.size() && i < cells.size(); ++i) {
    for (int neighbour : cells[i].neighbours) {
      const auto j = static_cast<std::size_t>(neighbour);
      if (heaps[j].cone.h < heaps[i].cone.h) continue;
      const double margin = std::hypot(separation(heaps[i].cone.x, heaps[j].cone.x, model),
                                       separation(heaps[i].cone.y, heaps[j].cone.y, model)) -
                            (heaps[j].cone.h - heaps[i].cone.h) / model.tan_alpha;
      if (margin < smallest) smallest = margin, lower = i, higher = j;
    }
  }
  if (lower == heaps.size()) {
    throw SolverError("at t = " + format_double(t) + " the heights cannot hold the materials and no heap lies near a higher neighbour");
  }
  result.events.push_back({t, static_cast<int>(heaps.size()), heaps[lower].id, heaps[higher].id});
  ++result.squeeze_merges;
  heaps[higher].material += heaps[lower].material;
  heaps.erase(heaps.begin() + static_cast<std::ptrdiff_t>(lower));
}

}  // namespace

HeightMethod parse_height_method(std::string_view text, std::string_view option) {
  if (text == "index-reduced") return HeightMethod::index_reduced;
  if (text == "newton") return HeightMethod::newton;
  throw InputError(std::string(option) + " = " + std::string(text) + ": must be index-reduced or newton");
}

std::string to_string(HeightMethod method) { return method == HeightMethod::index_reduced ? "index-reduced" : "newton"; }

RunResult simulate_cones(const std::vector<Cone>& initial, const ConeModel& model, const RunOptions& options,
                         const StepObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  std::vector<HeapState> heaps = initial_heaps(initial, model, options.cells);
  double t = 0.0;
  SundialsContext context;
  auto all_pinned = [&] {
    return std::all_of(heaps.begin(), heaps.end(), [](const HeapState& h) { return h.on_wall_x && h.on_wall_y; });
  };
  const bool index_reduced = options.heights == HeightMethod::index_reduced;
  // Heaps pinned in corners cannot move: the landscape is then static and the run ends.
  while (heaps.size() > 1 && t < options.t_end && !all_pinned()) {
    const std::size_t n = heaps.size();
    if (index_reduced) {
      // After a merge the joined heap holds both materials: heights onto the constraint first.
      std::vector<Cone> cones;
      std::vector<double> materials;
      for (const HeapState& h : heaps) cones.push_back(h.cone), materials.push_back(h.material);
      try {
        result.newton_iterations += solve_heights(cones, materials, model, options.cells).iterations;
      } catch (const SolverError&) {
        squeeze_merge(heaps, model, options.cells, t, result);
        continue;
      }
      for (std::size_t i = 0; i < n; ++i) heaps[i].cone.h = cones[i].h;
    }
    // Apexes move at ~C / (cell radius), so the heaps' time scale is ~ (cell radius)^2 / C.
    const double time_scale = model.L * model.L / (static_cast<double>(n) * model.C);
    Interval interval(heaps, model, options, max_step_fraction * time_scale);
    const std::size_t unknowns = interval.unknowns();
    SerialVector y(unknowns, context.get()), tolerances(unknowns, context.get());
    for (std::size_t i = 0; i < n; ++i) {
      y.data()[2 * i] = heaps[i].cone.x;
      y.data()[2 * i + 1] = heaps[i].cone.y;
      tolerances.data()[2 * i] = tolerances.data()[2 * i + 1] = options.rtol * 1e-3 * model.L;
      if (index_reduced) {
        y.data()[2 * n + i] = 0.0;
        tolerances.data()[2 * n + i] = options.rtol * options.height_tolerance_ratio * heaps[i].cone.h;
      }
    }
    void* memory = check_created(CVodeCreate(CV_ADAMS, context.get()), "CVodeCreate");
    SUNNonlinearSolver fixed_point = check_created(SUNNonlinSol_FixedPoint(y.get(), 0, context.get()), "SUNNonlinSol_FixedPoint");
    struct Guard {
      void* m;
      SUNNonlinearSolver s;
      ~Guard() {
        CVodeFree(&m);
        SUNNonlinSolFree(s);
      }
    } guard{memory, fixed_point};
    check_sundials(CVodeInit(memory, rhs_callback, t, y.get()), "CVodeInit");
    check_sundials(CVodeSetNonlinearSolver(memory, fixed_point), "CVodeSetNonlinearSolver");
    check_sundials(CVodeSetUserData(memory, &interval), "CVodeSetUserData");
    check_sundials(CVodeSVtolerances(memory, options.rtol, tolerances.get()), "CVodeSVtolerances");
    check_sundials(CVodeSetMaxNumSteps(memory, max_steps_per_interval), "CVodeSetMaxNumSteps");
    check_sundials(CVodeSetInitStep(memory, first_step_fraction * time_scale), "CVodeSetInitStep");
    check_sundials(CVodeSetMaxStep(memory, max_step_fraction * time_scale), "CVodeSetMaxStep");
    check_sundials(CVodeRootInit(memory, static_cast<int>(2 * n), root_callback), "CVodeRootInit");
    std::vector<int> direction(2 * n, -1);
    check_sundials(CVodeSetRootDirection(memory, direction.data()), "CVodeSetRootDirection");
    check_sundials(CVodeSetNoInactiveRootWarn(memory), "CVodeSetNoInactiveRootWarn");
    if (std::isfinite(options.t_end)) check_sundials(CVodeSetStopTime(memory, options.t_end), "CVodeSetStopTime");

    // The state y at time t into the heaps; with `evaluate`, also the cells and rates there (for
    // the drift, the areas and the closing speeds). False if the rates cannot be evaluated.
    std::vector<double> rates(unknowns);
    auto accept = [&](bool evaluate) {
      for (std::size_t i = 0; i < n; ++i) {
        heaps[i].cone.x = into_box(y.data()[2 * i], model);
        heaps[i].cone.y = into_box(y.data()[2 * i + 1], model);
        if (index_reduced) heaps[i].cone.h = interval.reference_height(i) + y.data()[2 * n + i];
      }
      if (!evaluate) return true;
      try {
        interval.rates(t, y.data(), rates.data());
        if (index_reduced) result.max_material_drift = std::max(result.max_material_drift, interval.constraint_residual());
      } catch (const SolverError& e) {
        interval.last_failure = e.what();
        return false;
      }
      for (std::size_t i = 0; i < n; ++i) {
        heaps[i].cone.h = interval.corrected_height(i);
        heaps[i].area = interval.cells()[i].area;
        if (!index_reduced) {
          result.max_material_drift = std::max(
              result.max_material_drift, std::abs(interval.cells()[i].material - heaps[i].material) / heaps[i].material);
        }
      }
      return true;
    };
    int flag = 0;
    double t_good = t;
    bool squeezed = false;
    for (;;) {
      const double target = std::isfinite(options.t_end) ? options.t_end : t + 1e30;
      flag = CVode(memory, target, y.get(), &t, CV_ONE_STEP);
      if (flag == CV_RHSFUNC_FAIL || flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR ||
          flag == CV_FIRST_RHSFUNC_ERR) {
        squeezed = true;  // the heights can no longer hold the materials: see below
        break;
      }
      if (flag < 0) {
        char* name = CVodeGetReturnFlagName(flag);
        const std::string flag_name = name ? name : std::to_string(flag);
        std::free(name);
        throw SolverError("CVODE failed at t = " + format_double(t) + " with " + std::to_string(n) + " heaps (" + flag_name + ")" +
                          (interval.last_failure.empty() ? "" : ": " + interval.last_failure));
      }
      const bool last = flag == CV_ROOT_RETURN || flag == CV_TSTOP_RETURN || t >= options.t_end;
      if (!accept(!index_reduced || options.audit_steps || (observer && options.observer_evaluates) || last)) {
        squeezed = true;
        break;
      }
      t_good = t;
      if (observer) observer(t, heaps);
      if (last) break;
    }
    long value = 0;
    if (CVodeGetNumSteps(memory, &value) >= 0) result.steps += value;
    if (CVodeGetNumRhsEvals(memory, &value) >= 0) result.rhs_evaluations += value;
    result.newton_iterations += interval.newton_iterations();
    if (squeezed) {
      // A heap squeezed by several neighbours can reach a state where no heights hold every
      // material (its cell would vanish before any apex meets): the constraint ends, and the heap
      // joins the neighbour it is closest to being hidden under (smallest d - (w_j - w_i)), at the
      // last state where the heights were solvable.
      squeeze_merge(heaps, model, options.cells, t_good, result);
      t = t_good;
      continue;
    }
    if (flag != CV_ROOT_RETURN) break;
    std::vector<int> found(2 * n, 0);
    check_sundials(CVodeGetRootInfo(memory, found.data()), "CVodeGetRootInfo");
    for (std::size_t i = 0; i < n; ++i) {
      if (!found[n + i]) continue;
      HeapState& h = heaps[i];
      if (h.cone.x <= model.L * options.merge_distance) h.cone.x = 0.0, h.on_wall_x = true;
      if (h.cone.x >= model.L * (1.0 - options.merge_distance)) h.cone.x = model.L, h.on_wall_x = true;
      if (h.cone.y <= model.L * options.merge_distance) h.cone.y = 0.0, h.on_wall_y = true;
      if (h.cone.y >= model.L * (1.0 - options.merge_distance)) h.cone.y = model.L, h.on_wall_y = true;
    }
    // Merges: the closest neighbouring pair among the heaps whose root fired, one at a time.
    std::size_t removed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!found[i] || heaps[i].material < 0.0) continue;
      std::size_t best = n;
      double best_distance = INFINITY;
      for (std::size_t j = 0; j < heaps.size(); ++j) {
        if (j == i || heaps[j].material < 0.0) continue;
        const double d = std::hypot(separation(heaps[i].cone.x, heaps[j].cone.x, model),
                                    separation(heaps[i].cone.y, heaps[j].cone.y, model));
        if (d < best_distance) best_distance = d, best = j;
      }
      if (best == n || best_distance > 2.0 * options.merge_distance * model.L) continue;
      const std::size_t lower = heaps[i].cone.h <= heaps[best].cone.h ? i : best, higher = lower == i ? best : i;
      // The apexes close at a finite speed (measured: their distance falls linearly), so the meeting
      // itself lies merge_distance / closing speed later; recording that removes the first-order
      // error of stopping at merge_distance.
      const double closing_speed = closing_speed_of(y.data(), rates, i, best, model);
      const double meeting = closing_speed > 0.0 ? t + best_distance / closing_speed : t;
      result.events.push_back({meeting, static_cast<int>(n - removed), heaps[lower].id, heaps[higher].id});
      ++removed;
      heaps[higher].material += heaps[lower].material;
      heaps[lower].material = -1.0;  // marked for removal
    }
    heaps.erase(std::remove_if(heaps.begin(), heaps.end(), [](const HeapState& h) { return h.material < 0.0; }), heaps.end());
  }
  result.final_heaps = heaps;
  result.t_final = t;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace nvs::coarsen2d
