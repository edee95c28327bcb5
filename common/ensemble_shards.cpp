// Shards of an ensemble and the checks of `combine` (ensemble_shards.hpp).
#include "common/ensemble_shards.hpp"

#include "common/error.hpp"

#include <string>

namespace nvs {

std::vector<std::uint64_t> shard_realisations(int runs, int index, int count) {
  std::vector<std::uint64_t> realisations;
  for (auto k = static_cast<std::uint64_t>(index); k < static_cast<std::uint64_t>(runs); k += static_cast<std::uint64_t>(count)) {
    realisations.push_back(k);
  }
  return realisations;
}

void ShardCheck::add(const std::filesystem::path& folder, const nlohmann::json& description) {
  nlohmann::json experiment = description;
  int index = 0, count = 0;
  try {
    index = experiment.at("shard").at(0).get<int>();
    count = experiment.at("shard").at(1).get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError("combine: " + folder.string() + ": no shard in its description (" + e.what() + ")");
  }
  experiment.erase("shard");
  if (seen_.empty() && first_.empty()) {
    experiment_ = experiment;
    first_ = folder;
    count_ = count;
  } else if (experiment != experiment_) {
    throw InputError("combine: " + folder.string() + " belongs to another experiment than " + first_.string() + " (" + experiment.dump() +
                     " against " + experiment_.dump() + ")");
  } else if (count != count_) {
    throw InputError("combine: " + folder.string() + " is shard " + std::to_string(index) + "/" + std::to_string(count) + ", " +
                     first_.string() + " one of " + std::to_string(count_));
  }
  if (!seen_.insert(index).second) throw InputError("combine: shard " + std::to_string(index) + " given twice (" + folder.string() + ")");
}

void ShardCheck::require_complete() const {
  if (first_.empty()) throw InputError("combine: no shard folders given");
  if (static_cast<int>(seen_.size()) != count_) {
    throw InputError("combine: " + std::to_string(seen_.size()) + " of " + std::to_string(count_) + " shards given");
  }
}

}  // namespace nvs
