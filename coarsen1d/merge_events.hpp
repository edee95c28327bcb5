// The merge rule of docs/design.md section 4.4 applied to a landscape when slope `side` of heap
// `heap` has reached zero: r_i -> 0 joins heap i to heap i+1 (l_{i+1} := l_i + l_{i+1}); l_i -> 0
// joins heap i to heap i-1 (r_{i-1} := r_{i-1} + r_i); on the ring the indices wrap. With walls, an
// end heap whose outer slope reaches zero becomes a wall heap instead (event kind `wall`).
#pragma once

#include "coarsen1d/landscape.hpp"
#include "coarsen1d/simulate.hpp"

#include <vector>

namespace nvs::coarsen1d {

// What travels with the slopes through merges.
struct HeapRecords {
  std::vector<int> ids;        // stable id: index of the heap in the initial landscape
  double first_valley_x = 0.0; // valley left of heap 0 (moves when heap 0 or heap N-1 wraps)
  double first_valley_z = 0.0;
};

// Applies the event and returns its kind. Heap and side refer to the landscape as it is now.
EventKind apply_slope_event(Landscape& landscape, HeapRecords& records, std::size_t heap, Side side,
                            Boundary boundary, double tan_alpha);

// True if the slope can still produce an event (not the fixed outer slope of a wall heap).
bool slope_is_active(const Landscape& landscape, std::size_t heap, Side side);

}  // namespace nvs::coarsen1d
