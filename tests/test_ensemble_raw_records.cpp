// The raw records of an ensemble folder, shared by coarsen1d and coarsen2d (common/ensemble_folder.hpp,
// common/merge_times_file.hpp, common/combine_shards.hpp), for both models:
// (1) written and read back, the records (merge times, failures, coarsen2d's final_heaps and
//     squeeze_merges) and coarsen1d's slope counts are those written, and merge_times.csv has the
//     model's header;
// (2) a malformed merge_times.csv is refused by an InputError naming the file and line: a wrong
//     header; a realisation that is not a whole number, not of the shard, or not after the one before;
//     merges not a whole number, more than N0 - 1, or not the number of times; a time that is not a
//     finite number; a record too short; and for coarsen2d a final_heaps or squeeze_merges out of range;
// (3) ensemble.json failures that name a realisation without a record, or give no string, and a
//     shard I/K outside 0 <= I < K are refused naming ensemble.json;
// (4) combine refuses a shard folder that lacks one of its shard's realisations.
#include "cli_sandbox.hpp"
#include "coarsen1d/ensemble.hpp"
#include "coarsen2d/cone_ensemble.hpp"
#include "common/combine_shards.hpp"
#include "common/ensemble_folder.hpp"
#include "common/error.hpp"

#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using namespace nvs::test;
using Catch::Matchers::Contains;
using nvs::coarsen1d::LandscapeEnsemble;
using nvs::coarsen2d::ConeEnsemble;

// Four realisations of N0 = 5 heaps, shard `index` of `count` of them; realisation 2 (when the
// shard has it) failed.
template <class M>
typename M::Data sample(int index = 0, int count = 1) {
  typename M::Spec spec;
  spec.runs = 4;
  spec.shard_index = index;
  spec.shard_count = count;
  if constexpr (std::is_same_v<M, LandscapeEnsemble>) {
    spec.initial.heaps = 5;
  } else {
    spec.heaps = 5;
  }
  typename M::Data data = nvs::empty_ensemble<M>(spec);
  for (auto k : nvs::shard_realisations(spec.runs, index, count)) {
    typename M::Record record;
    record.index = k;
    for (std::uint64_t m = 0; m < k + 1; ++m) record.merge_times.push_back(0.125 * static_cast<double>(m + k));
    if (k == 2) record.failure = "step size underflow";
    if constexpr (std::is_same_v<M, ConeEnsemble>) {
      record.final_heaps = 4 - static_cast<int>(k);
      record.squeeze_merges = static_cast<int>(k % 2);
    }
    data.records.push_back(record);
  }
  if constexpr (std::is_same_v<M, LandscapeEnsemble>) data.slope_counts[3][7] = 11;
  return data;
}

// The columns a merge_times.csv record of model M has before `merges`.
template <class M>
std::string own_columns() {
  return std::is_same_v<M, ConeEnsemble> ? "2,0," : "";
}

// `text` with its line `number` (1-based) replaced by `line`.
std::string with_line(const std::string& text, int number, const std::string& line) {
  std::istringstream in(text);
  std::string out;
  int n = 0;
  for (std::string current; std::getline(in, current);) out += (++n == number ? line : current) + "\n";
  return out;
}

template <class M>
void write_folder(const typename M::Data& data, const fs::path& dir) {
  fs::create_directories(dir);
  nvs::write_ensemble_raw<M>(data, dir);
}

// The message of the InputError that `read` throws ("" and a failed check if none).
template <class Call>
std::string input_error(const Call& read) {
  try {
    read();
  } catch (const nvs::InputError& e) {
    return e.what();
  }
  FAIL_CHECK("no InputError");
  return "";
}

template <class M>
void check_round_trip(Sandbox& box) {
  const typename M::Data written = sample<M>();
  write_folder<M>(written, box.dir / "raw");
  const typename M::Data read = nvs::read_ensemble_raw<M>(box.dir / "raw");
  CHECK(nvs::ensemble_description<M>(read.spec) == nvs::ensemble_description<M>(written.spec));
  REQUIRE(read.records.size() == written.records.size());
  for (std::size_t r = 0; r < read.records.size(); ++r) {
    CHECK(read.records[r].index == written.records[r].index);
    CHECK(read.records[r].merge_times == written.records[r].merge_times);
    CHECK(read.records[r].failure == written.records[r].failure);
    if constexpr (std::is_same_v<M, ConeEnsemble>) {
      CHECK(read.records[r].final_heaps == written.records[r].final_heaps);
      CHECK(read.records[r].squeeze_merges == written.records[r].squeeze_merges);
    }
  }
  if constexpr (std::is_same_v<M, LandscapeEnsemble>) CHECK(read.slope_counts == written.slope_counts);
  const std::string header = read_text(box.dir / "raw" / "merge_times.csv").substr(0, 60);
  CHECK(header.starts_with(std::is_same_v<M, ConeEnsemble> ? "realisation,final_heaps,squeeze_merges,merges,times...\n"
                                                            : "realisation,merges,t_1,t_2,t_3,t_4\n"));
}

template <class M>
void check_refusals(Sandbox& box) {
  const auto dir = box.dir / "bad";
  write_folder<M>(sample<M>(), dir);
  const auto file = dir / "merge_times.csv";
  const std::string original = read_text(file);
  const std::string own = own_columns<M>();
  struct Case {
    int line;
    std::string text, message;
  };
  std::vector<Case> cases = {
      {1, "realisation,merges,t_1", "header 'realisation,merges,t_1', expected"},
      {3, "x," + own + "1,0.5", "realisation 'x' is not a whole number"},
      {3, "-1," + own + "1,0.5", "realisation '-1' is not a whole number"},
      {3, "7," + own + "1,0.5", "realisation 7 is not one of shard 0/1 of 4 runs"},
      {3, "0," + own + "1,0.5", "realisation 0 after realisation 0"},
      {3, "1," + own + "1.5,0.5", "merges '1.5' is not a whole number"},
      {3, "1," + own + "5,0.1,0.2,0.3,0.4,0.5", "5 merges, but 5 heaps merge at most 4 times"},
      {3, "1," + own + "2,0.1", "the record says 2 merges but holds 1 merge times"},
      {3, "1," + own + "1,nan", "merge time 'nan' is not a finite number"},
      {3, "1," + own + "1,inf", "merge time 'inf' is not a finite number"},
      {3, "1," + own + "1,1e999", "merge time '1e999' is not a finite number"},
      {3, "1," + own + "1,0.5x", "merge time '0.5x' is not a finite number"},
      {3, "1," + own + "1,-0.5", "merge time -0.5 comes before the start, t = 0"},
      {3, "1," + own + "2,0.5,0.25", "merge time 0.25 comes before the merge before it, 0.5"},
      {3, "1", "'1' is not a record (realisation,"},
  };
  if constexpr (std::is_same_v<M, ConeEnsemble>) {
    cases.push_back({3, "1,6,0,1,0.5", "final_heaps '6' is not a whole number in 0..5"});
    cases.push_back({3, "1,2,-1,1,0.5", "squeeze_merges '-1' is not a whole number in 0..4"});
  }
  for (const Case& c : cases) {
    INFO(c.text);
    box.write("bad/merge_times.csv", with_line(original, c.line, c.text));
    const std::string message = input_error([&] { nvs::read_ensemble_raw<M>(dir); });
    CHECK_THAT(message, Contains(file.string() + ":" + std::to_string(c.line) + ": ") && Contains(c.message));
  }
}

template <class M>
void check_failures_and_combine(Sandbox& box) {
  const auto dir = box.dir / "failures";
  write_folder<M>(sample<M>(), dir);
  const auto description_file = dir / "ensemble.json";
  nlohmann::json description = nlohmann::json::parse(read_text(description_file));
  description["failures"] = {{"9", "lost"}};
  box.write("failures/ensemble.json", description.dump());
  CHECK_THAT(input_error([&] { nvs::read_ensemble_raw<M>(dir); }),
             Contains(description_file.string()) && Contains("realisation 9 has no record in merge_times.csv"));
  description["failures"] = {{"2", 3}};
  box.write("failures/ensemble.json", description.dump());
  CHECK_THAT(input_error([&] { nvs::read_ensemble_raw<M>(dir); }),
             Contains(description_file.string()) && Contains("realisation 2: the reason is not a string"));
  description["failures"] = nlohmann::json::object();
  description["shard"] = {0, 0};  // no shard of zero: its realisations would be counted modulo 0
  box.write("failures/ensemble.json", description.dump());
  CHECK_THAT(input_error([&] { nvs::read_ensemble_raw<M>(dir); }),
             Contains(description_file.string()) && Contains("shard 0/0: need at least 1 run and a shard I/K with 0 <= I < K"));

  const auto s0 = box.dir / "s0", s1 = box.dir / "s1";
  write_folder<M>(sample<M>(0, 2), s0);
  write_folder<M>(sample<M>(1, 2), s1);
  CHECK(nvs::combine_shards<M>({s0, s1}).records.size() == 4);
  box.write("s1/merge_times.csv", with_line(read_text(s1 / "merge_times.csv"), 3, ""));  // realisation 3 lost
  CHECK_THAT(input_error([&] { nvs::combine_shards<M>({s0, s1}); }),
             Contains((s1 / "merge_times.csv").string() + " holds 1 realisations, shard 1/2 has 2"));
}

}  // namespace

TEST_CASE("ensemble raw records: written and read back, for both models", "[common][ensemble]") {
  Sandbox box;
  SECTION("coarsen1d") { check_round_trip<LandscapeEnsemble>(box); }
  SECTION("coarsen2d") { check_round_trip<ConeEnsemble>(box); }
}

TEST_CASE("ensemble raw records: a malformed merge_times.csv is refused naming its file and line, for both models",
          "[common][ensemble][input]") {
  Sandbox box;
  SECTION("coarsen1d") { check_refusals<LandscapeEnsemble>(box); }
  SECTION("coarsen2d") { check_refusals<ConeEnsemble>(box); }
}

TEST_CASE("ensemble raw records: bad failures or shard, and a shard that lacks a realisation are refused, for both models",
          "[common][ensemble][input]") {
  Sandbox box;
  SECTION("coarsen1d") { check_failures_and_combine<LandscapeEnsemble>(box); }
  SECTION("coarsen2d") { check_failures_and_combine<ConeEnsemble>(box); }
}
