// merge_times.csv, the record of every realisation's merges that an ensemble writes and `combine`
// and `--resume` read back (coarsen1d and coarsen2d alike): the header
// `realisation,[model columns,]merges,<times>`, then one line per realisation in increasing order:
// its index, the model's whole-number columns (coarsen2d: final_heaps,squeeze_merges), its number of
// merges M and its M merge times (round-trip decimals). The reader checks every value and names
// the file and line of anything wrong (InputError, exit status 2).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace nvs {

// The header's time columns: t_1,...,t_{N0-1} (coarsen1d), or one `times...` (coarsen2d).
enum class TimeColumns { numbered, ellipsis };

// A column of the model's own between `realisation` and `merges`: whole numbers 0..max.
struct WholeColumn {
  std::string name;
  int max = 0;
};

struct MergeTimesFormat {
  int heaps = 0;  // N0: a realisation merges at most N0 - 1 times
  std::vector<WholeColumn> columns;
  TimeColumns times = TimeColumns::numbered;
  // The realisations a file may hold (checked on reading): those of shard I/K among R runs.
  int runs = 0, shard_index = 0, shard_count = 1;
};

struct MergeTimesRow {
  std::uint64_t realisation = 0;
  std::vector<int> columns;  // the format's own columns, in order
  std::vector<double> merge_times;
};

// Builds the file's text row by row.
class MergeTimesText {
 public:
  explicit MergeTimesText(const MergeTimesFormat& format);
  void add(std::uint64_t realisation, const std::vector<int>& columns, const std::vector<double>& merge_times);
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// Reads `path`: the header as the format writes it, and each record checked: the realisation a
// whole number of the format's shard, after the one before; the model's columns whole numbers in
// their range; M whole in 0..N0-1 with M finite merge times, none negative or before the one
// before it. Blank lines are skipped.
std::vector<MergeTimesRow> read_merge_times(const std::filesystem::path& path, const MergeTimesFormat& format);

}  // namespace nvs
