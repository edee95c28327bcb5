// `combine` for either model M (ensemble_model.hpp): the raw records of shard folders merged into
// the unsharded ensemble's, after checking that they belong to one experiment and cover every
// shard once (ShardCheck, ensemble_shards.hpp) and that each holds every realisation of its shard.
// Records are sorted by realisation, tallies and compute times summed.
#pragma once

#include "common/ensemble_folder.hpp"
#include "common/ensemble_shards.hpp"
#include "common/error.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace nvs {

template <EnsembleModel M>
typename M::Data combine_shards(const std::vector<std::filesystem::path>& dirs) {
  typename M::Data combined;
  ShardCheck check;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::filesystem::path& dir = dirs[i];
    typename M::Data shard = read_ensemble_raw<M>(dir);
    check.add(dir, ensemble_description<M>(shard.spec));
    const std::size_t expected = shard_realisations(shard.spec.runs, shard.spec.shard_index, shard.spec.shard_count).size();
    if (shard.records.size() != expected) {
      throw InputError("combine: " + (dir / "merge_times.csv").string() + " holds " + std::to_string(shard.records.size()) +
                       " realisations, shard " + std::to_string(shard.spec.shard_index) + "/" +
                       std::to_string(shard.spec.shard_count) + " has " + std::to_string(expected));
    }
    if (i == 0) combined = empty_ensemble<M>(shard.spec);
    for (auto& record : shard.records) combined.records.push_back(std::move(record));
    M::add_tallies(combined, shard);
    combined.wall_time_s += shard.wall_time_s;
  }
  check.require_complete();
  std::sort(combined.records.begin(), combined.records.end(),
            [](const RealisationRecord& a, const RealisationRecord& b) { return a.index < b.index; });
  combined.spec.shard_index = 0;
  combined.spec.shard_count = 1;
  return combined;
}

}  // namespace nvs
