#include "merge_events.hpp"

namespace nvs::coarsen1d {

namespace {

void remove_heap(Landscape& landscape, HeapRecords& records, std::size_t heap) {
  const auto offset = static_cast<std::ptrdiff_t>(heap);
  landscape.l.erase(landscape.l.begin() + offset);
  landscape.r.erase(landscape.r.begin() + offset);
  records.ids.erase(records.ids.begin() + offset);
}

}  // namespace

bool slope_is_active(const Landscape& landscape, std::size_t heap, Side side) {
  if (side == Side::left && heap == 0 && landscape.left_wall_heap) return false;
  if (side == Side::right && heap + 1 == landscape.size() && landscape.right_wall_heap) return false;
  return true;
}

EventKind apply_slope_event(Landscape& landscape, HeapRecords& records, std::size_t heap, Side side,
                            Boundary boundary, double tan_alpha) {
  const std::size_t n = landscape.size();
  const std::size_t last = n - 1;
  if (boundary == Boundary::walls) {
    if (side == Side::left && heap == 0) {
      landscape.l[0] = 0.0;
      landscape.left_wall_heap = true;
      return EventKind::wall;
    }
    if (side == Side::right && heap == last) {
      landscape.r[last] = 0.0;
      landscape.right_wall_heap = true;
      return EventKind::wall;
    }
  }
  if (side == Side::right) {
    const std::size_t into = heap == last ? 0 : heap + 1;
    landscape.l[into] += landscape.l[heap];
    if (heap == last) {
      // On the ring heap N-1 joins heap 0, whose left valley is now the one left of heap N-1.
      records.first_valley_x -= landscape.l[heap] + landscape.r[heap];
      records.first_valley_z -= tan_alpha * (landscape.l[heap] - landscape.r[heap]);
    }
    if (heap == 0) landscape.left_wall_heap = false;
    remove_heap(landscape, records, heap);
    return EventKind::merge;
  }
  const std::size_t into = heap == 0 ? last : heap - 1;
  landscape.r[into] += landscape.r[heap];
  if (heap == 0) {
    // On the ring heap 0 joins heap N-1: the first valley is now the one right of old heap 0.
    records.first_valley_x += landscape.l[0] + landscape.r[0];
    records.first_valley_z += tan_alpha * (landscape.l[0] - landscape.r[0]);
  }
  if (heap == last) landscape.right_wall_heap = false;
  remove_heap(landscape, records, heap);
  return EventKind::merge;
}

}  // namespace nvs::coarsen1d
