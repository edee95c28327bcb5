// What an ensemble of coarsening runs holds, shared by the 1D and 2D models: one record per
// realisation (its merge times, or why its solver stopped) and, for an ensemble or one of its
// shards, the experiment, the records in increasing realisation order and the compute time. A model
// adds its own fields to both (coarsen2d's final heap count, coarsen1d's slope-length tallies).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nvs {

struct RealisationRecord {
  std::uint64_t index = 0;
  std::vector<double> merge_times;  // time of the k-th merge (N0 - k + 1 -> N0 - k heaps), in order
  std::string failure;              // why the solver stopped early (the realisation is then left out of every statistic)
};

template <class Spec, class Record>
struct EnsembleRecords {
  Spec spec;
  std::vector<Record> records;  // sorted by realisation index
  double wall_time_s = 0.0;     // compute time (summed over shards after combine)
};

}  // namespace nvs
