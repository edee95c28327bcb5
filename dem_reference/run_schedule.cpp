// The force pass's runs of blocks: their cut, their pace, and the claims on them (run_schedule.hpp).
#include "dem_reference/run_schedule.hpp"

#include <algorithm>

namespace nvs::dem {

RunSchedule::RunSchedule(std::size_t threads)
    : threads_(threads), cuts_{0, 0}, seconds_(threads, 0.0), work_(threads, 0.0),
      claims_(std::make_unique<RunClaim[]>(threads)) {}

void RunSchedule::split(const std::vector<double>& work, bool uneven) {
  measure_pace();
  const std::size_t blocks = work.size(), threads = threads_;
  std::vector<double> cost(blocks, 0.0);
  for (std::size_t t = 0; t + 1 < cuts_.size() && pace_.size() == threads; ++t) {
    for (std::size_t b = cuts_[t]; b < std::min(cuts_[t + 1], blocks); ++b) cost[b] = pace_[t];
  }
  double total = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    cost[b] = work[b] * (cost[b] > 0.0 ? cost[b] : 1.0);
    total += cost[b];
  }
  // The share of the work before the end of run k: k / threads, or unevenly a tenth for the first
  // run and the rest in equal parts.
  constexpr double uneven_first_share = 0.1;
  auto share_before = [&](std::size_t k) {
    if (!uneven) return static_cast<double>(k) / static_cast<double>(threads);
    return uneven_first_share + (1.0 - uneven_first_share) * static_cast<double>(k - 1) / static_cast<double>(threads - 1);
  };
  cuts_.assign(1, 0);
  double done = 0.0;
  for (std::size_t b = 0; b < blocks && cuts_.size() < threads; ++b) {
    done += cost[b];
    if (done >= total * share_before(cuts_.size())) cuts_.push_back(b + 1);
  }
  while (cuts_.size() <= threads) cuts_.push_back(blocks);
  steps_since_split_ = 0;
}

void RunSchedule::measure_pace() {
  // Each run's pace relative to the mean, once the busiest run has been timed for pace_window_s;
  // half the new measurement and half the old, so that one interrupted window moves the cut only
  // halfway.
  const std::size_t threads = threads_;
  if (*std::max_element(seconds_.begin(), seconds_.end()) < pace_window_s) return;
  std::vector<double> pace(threads, 1.0);
  double mean = 0.0;
  for (std::size_t t = 0; t < threads; ++t) {
    if (work_[t] > 0.0 && seconds_[t] > 0.0) pace[t] = seconds_[t] / work_[t];
    mean += pace[t] / static_cast<double>(threads);
  }
  const bool first = pace_.size() != threads;
  pace_.resize(threads, 1.0);
  for (std::size_t t = 0; t < threads; ++t) {
    pace_[t] = first ? pace[t] / mean : 0.5 * (pace_[t] + pace[t] / mean);
  }
  seconds_.assign(threads, 0.0);
  work_.assign(threads, 0.0);
}

void RunSchedule::open_claims() {
  for (std::size_t r = 0; r < runs(); ++r) {
    claims_[r].word.store(static_cast<std::uint64_t>(cuts_[r + 1]) << 32 | cuts_[r], std::memory_order_relaxed);
  }
}

}  // namespace nvs::dem
