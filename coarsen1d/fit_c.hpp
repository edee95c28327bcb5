// Estimating the mobility constant C of eq. 4.1, dx/dt = C (l - r)/(l^2 + r^2), from peak
// trajectories, as in thesis section 4.4 and Fig. 4.6-4.7 (docs/design.md section 4.7).
//
// Input: a long CSV table, header `t,heap,x` optionally followed by `z`, `l`, `r` (what
// `nvs coarsen1d run --trajectory` writes), one row per heap per frame; every heap present in a
// frame carries that frame's t. Slope lengths come from the l, r columns if present; otherwise from
// the valleys of eq. 4.3 (sign corrected) if z is present, xv_i = (x_i + x_{i+1})/2 -
// (z_{i+1} - z_i)/(2 tan alpha), between neighbouring peaks of the same frame; otherwise from valleys
// at the midpoints between peaks (exact only for equal heights). On the ring the last heap's right
// neighbour is the first heap shifted by L; with walls the outer valleys lie on the walls. On the
// ring x may be wrapped into [0, L): each heap's series is unwrapped (steps shorter than L/2).
//
// dx/dt of each heap comes from its own series: a least-squares quadratic in t over a centred window
// of 2 w + 1 consecutive samples (default w = 3), differentiated at the centre, as the thesis
// differentiates fitted polynomials (Fig. 4.6a). A sample is skipped if its window does not fit in
// the heap's series, or if the window straddles a change of the landscape (a heap disappearing, or a
// heap reaching a wall), where dx/dt has a kink. Samples with a slope length <= 1e-9 L (a wall heap,
// which is its own mirror image and does not move, or heights inconsistent with eq. 4.3) are skipped.
// Then dx/dt is regressed on q = (l - r)/(l^2 + r^2) through the origin (GSL gsl_fit_mul): the
// slope is C, its standard error comes from the residual scatter, treating samples as independent.
// It does not include the h^2 bias of the local quadratic (sampling interval h; about
// (7/6) h^2 d^3x/dt^3 in each dx/dt for w = 3), and for white noise in x it overstates the scatter of C,
// since the derivative errors of overlapping windows largely cancel along a trajectory.
#pragma once

#include "coarsen1d/landscape.hpp"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace nvs::coarsen1d {

// Where the slope lengths came from.
enum class ValleySource { columns, heights, midpoints };
std::string to_string(ValleySource source);  // "columns l,r", "eq. 4.3 from z", "midpoints"

struct FitCOptions {
  Boundary boundary = Boundary::periodic;
  double length = 1.0;                          // L: ring length, or distance between the walls
  double tan_alpha = ModelParams{}.tan_alpha;   // slope angle, used only by eq. 4.3
  int half_window = 3;                          // w: dx/dt from a quadratic over 2 w + 1 samples
};

// One point of Fig. 4.7.
struct FitCPoint {
  long long heap = 0;
  double t = 0.0;
  double q = 0.0;     // (l - r)/(l^2 + r^2)
  double dxdt = 0.0;  // from the local quadratic fit
};

struct FitCResult {
  double C = 0.0;
  double C_stderr = 0.0;
  double r_squared = 0.0;  // 1 - SS_res / sum (dx/dt - mean)^2 (centred)
  std::size_t samples = 0;  // points in the regression
  std::size_t heaps = 0;    // distinct heaps contributing points
  ValleySource valleys = ValleySource::columns;
  int window = 0;                   // samples per derivative window, 2 w + 1
  std::size_t rows = 0;             // rows read
  std::size_t skipped_slope = 0;    // rows with a slope length <= 1e-9 L
  std::size_t skipped_window = 0;   // rows without a full centred window inside one landscape
  std::vector<FitCPoint> points;
};

// Reads `peaks_csv` and fits C. Throws InputError (naming the value and file:line where there is
// one) for a missing or malformed file, a non-integral heap id, a repeated (t, heap), a negative
// slope length, a peak outside [0, L] with walls, invalid options, fewer than 3 usable samples, or
// samples that all have l = r; SolverError if a GSL fit fails.
FitCResult fit_c(const std::filesystem::path& peaks_csv, const FitCOptions& options);

}  // namespace nvs::coarsen1d
