// merge_times.csv, written and read back with its checks (merge_times_file.hpp).
#include "common/merge_times_file.hpp"

#include "common/error.hpp"
#include "common/number_format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>

namespace nvs {

namespace {

std::string leading_columns(const MergeTimesFormat& format) {
  std::string text = "realisation";
  for (const auto& column : format.columns) (text += ',') += column.name;
  return text + ",merges";
}

std::string header(const MergeTimesFormat& format) {
  std::string text = leading_columns(format);
  if (format.times == TimeColumns::ellipsis) return text + ",times...";
  for (int k = 1; k < format.heaps; ++k) (text += ",t_") += std::to_string(k);
  return text;
}

// The header as a message names it: the numbered time columns shortened to their first and last.
std::string header_in_words(const MergeTimesFormat& format) {
  if (format.times == TimeColumns::ellipsis || format.heaps <= 3) return header(format);
  return leading_columns(format) + ",t_1,...,t_" + std::to_string(format.heaps - 1);
}

std::string clipped(std::string_view text) {
  constexpr std::size_t shown = 60;
  return text.size() <= shown ? std::string(text) : std::string(text.substr(0, shown)) + "...";
}

std::vector<std::string_view> fields_of(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// The whole field as a number of type T, with nothing around it (no space, no other characters).
template <class T>
bool parse_field(std::string_view field, T& value) {
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  return ec == std::errc() && end == field.data() + field.size();
}

bool in_shard(std::uint64_t realisation, const MergeTimesFormat& format) {
  const auto index = static_cast<std::uint64_t>(format.shard_index), count = static_cast<std::uint64_t>(format.shard_count);
  return realisation < static_cast<std::uint64_t>(format.runs) && realisation >= index && (realisation - index) % count == 0;
}

}  // namespace

MergeTimesText::MergeTimesText(const MergeTimesFormat& format) : text_(header(format) + "\n") {}

void MergeTimesText::add(std::uint64_t realisation, const std::vector<int>& columns, const std::vector<double>& merge_times) {
  text_ += std::to_string(realisation);
  for (int value : columns) (text_ += ',') += std::to_string(value);
  (text_ += ',') += std::to_string(merge_times.size());
  for (double t : merge_times) (text_ += ',') += format_double(t);
  text_ += '\n';
}

std::vector<MergeTimesRow> read_merge_times(const std::filesystem::path& path, const MergeTimesFormat& format) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open");
  int number = 1;
  auto fail = [&](const std::string& what) { throw InputError(path.string() + ":" + std::to_string(number) + ": " + what); };
  std::string line;
  if (!std::getline(in, line) || line != header(format)) {
    fail("header '" + clipped(line) + "', expected '" + header_in_words(format) + "'");
  }
  const std::size_t leading = format.columns.size() + 2;  // realisation, the model's columns, merges
  const std::size_t most_merges = static_cast<std::size_t>(std::max(0, format.heaps - 1));
  std::vector<MergeTimesRow> rows;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = fields_of(line);
    if (fields.size() < leading) {
      const std::string shown = clipped(line);
      fail("'" + shown + "' is not a record (" + header_in_words(format) + ")");
    }
    MergeTimesRow row;
    if (!parse_field(fields[0], row.realisation)) fail("realisation '" + std::string(fields[0]) + "' is not a whole number");
    if (!in_shard(row.realisation, format)) {
      fail("realisation " + std::to_string(row.realisation) + " is not one of shard " + std::to_string(format.shard_index) + "/" +
           std::to_string(format.shard_count) + " of " + std::to_string(format.runs) + " runs");
    }
    if (!rows.empty() && row.realisation <= rows.back().realisation) {
      fail("realisation " + std::to_string(row.realisation) + " after realisation " + std::to_string(rows.back().realisation) +
           ": each must come once, in increasing order");
    }
    for (std::size_t c = 0; c < format.columns.size(); ++c) {
      const WholeColumn& column = format.columns[c];
      int value = 0;
      if (!parse_field(fields[c + 1], value) || value < 0 || value > column.max) {
        fail(column.name + " '" + std::string(fields[c + 1]) + "' is not a whole number in 0.." + std::to_string(column.max));
      }
      row.columns.push_back(value);
    }
    std::size_t merges = 0;
    if (!parse_field(fields[leading - 1], merges)) fail("merges '" + std::string(fields[leading - 1]) + "' is not a whole number");
    // N0 heaps merge at most N0 - 1 times; more would index lifetimes of N < 1 heaps.
    if (merges > most_merges) {
      fail(std::to_string(merges) + " merges, but " + std::to_string(format.heaps) + " heaps merge at most " +
           std::to_string(most_merges) + " times");
    }
    if (fields.size() != leading + merges) {
      fail("the record says " + std::to_string(merges) + " merges but holds " + std::to_string(fields.size() - leading) + " merge times");
    }
    for (std::size_t k = 0; k < merges; ++k) {
      double t = 0.0;
      const std::string_view field = fields[leading + k];
      if (!parse_field(field, t) || !std::isfinite(t)) fail("merge time '" + std::string(field) + "' is not a finite number");
      // A run starts at t = 0 and merges in time order: a time out of order makes a negative lifetime.
      const double earlier = row.merge_times.empty() ? 0.0 : row.merge_times.back();
      if (t < earlier) {
        fail("merge time " + format_double(t) + " comes before " +
             (row.merge_times.empty() ? "the start, t = 0" : "the merge before it, " + format_double(earlier)));
      }
      row.merge_times.push_back(t);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace nvs
