// The sharding shared by the 1D and 2D ensembles (coarsen1d/ensemble.hpp, coarsen2d/cone_ensemble.hpp):
// shard I of K computes realisations I, I+K, I+2K, ... of an experiment's R, and `combine` takes
// shard folders that describe one experiment (their ensemble.json descriptions equal but for the
// shard) and cover each of the K shards once.
#pragma once

#include <cstdint>
#include <filesystem>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

namespace nvs {

// The realisation numbers of shard `index` of `count` among `runs`.
std::vector<std::uint64_t> shard_realisations(int runs, int index, int count);

// Checks the shard folders handed to `combine`, one at a time, then that all were given.
class ShardCheck {
 public:
  // `description`: the folder's experiment with its "shard": [index, count]. InputError naming the
  // folder if it belongs to another experiment, is of another shard count, or repeats a shard.
  void add(const std::filesystem::path& folder, const nlohmann::json& description);
  // InputError unless every shard of the count was added (and at least one folder).
  void require_complete() const;

 private:
  nlohmann::json experiment_;  // the first folder's, without its shard
  std::filesystem::path first_;
  int count_ = 0;
  std::set<int> seen_;
};

}  // namespace nvs
