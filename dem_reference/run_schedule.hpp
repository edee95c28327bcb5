// How the force pass's blocks are shared among the engine's threads (simulation.hpp): contiguous
// runs of blocks, one per thread, cut to about equal cost; each owner claims its run's blocks one
// at a time from the front, and a thread that has finished its own run takes over the tail of
// another's. Which thread computes a block never changes a result (the engine sums in a fixed
// order whoever does the work); the schedule only moves work between threads.
// The cost of a block is a model of its work (given by the engine) times the measured pace of the
// run it was in (seconds per unit of modelled work: each thread's time in the force pass over the
// work it did there, its own and what it took over). The pace is what the model misses, and on a
// virtual machine also how fast each core is lent: one of this machine's two cores ran the same
// one-thread job at 0.63 s and the other at 0.89 s, alone or together. It is measured over
// pace_window_s of the busiest run's time, across list builds, and the runs are cut again at every
// build and after rebalance_steps steps without one.
// Contiguous runs, not interleaved blocks: a thread then mostly reads neighbours it wrote itself
// instead of taking them from the other core's cache (interleaved blocks ran two threads at the
// speed of one, measured). Takeover: a core of this virtual machine is sometimes lent for a
// fraction of a step, and no cut made in advance can follow that.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace nvs::dem {

class RunSchedule {
 public:
  explicit RunSchedule(std::size_t threads);

  std::size_t runs() const { return cuts_.size() - 1; }
  std::size_t first_block(std::size_t run) const { return cuts_[run]; }
  std::size_t end_block(std::size_t run) const { return cuts_[run + 1]; }

  // Cuts work.size() blocks (work[b]: block b's modelled work) into runs of about equal cost, or
  // with `uneven` a tenth of it for the first run and the rest in equal parts (tests of takeover).
  void split(const std::vector<double>& work, bool uneven);
  // Steps since the last cut, counted by the caller: true when the runs should be cut again.
  bool count_step() { return ++steps_since_split_ >= rebalance_steps; }

  // At the start of a force pass: each run's claim word from its cut.
  void open_claims();
  // The owner of `run` claims its next block; false when none is left. `end`: the run's end at the
  // claim (a thief may have moved it back since the run began, never before a claimed block's
  // partners).
  bool claim(std::size_t run, std::uint32_t& block, std::uint32_t& end);
  // A thief takes the tail of `victim`'s run, blocks [first, end): the second half of what is left,
  // or with `earliest` all from the earliest allowed, never before allowed(next) (next: the
  // victim's next unclaimed block; allowed gives the first block beyond every partner of the blocks
  // before it). False when the run was taken already or fewer than least_blocks_to_take are left.
  template <class Allowed>
  bool take(std::size_t victim, bool earliest, const Allowed& allowed, std::uint32_t& first, std::uint32_t& end);
  // Run `run`'s time in a pass and the modelled work it did there (its own and what it took over).
  void record(std::size_t run, double seconds, double work) {
    seconds_[run] += seconds;
    work_[run] += work;
  }

 private:
  void measure_pace();
  static constexpr long long rebalance_steps = 500;
  static constexpr double pace_window_s = 0.02;
  static constexpr std::uint32_t least_blocks_to_take = 4;
  // A run's next block (low 32 bits), its end (the next 31) and whether it was taken (top bit), in
  // one atomic word: the owner claims from the front, a thief moves the end back once per pass.
  struct alignas(64) RunClaim {
    std::atomic<std::uint64_t> word{0};
  };
  static constexpr std::uint64_t taken_bit = std::uint64_t{1} << 63;
  static std::uint32_t next_block(std::uint64_t word) { return static_cast<std::uint32_t>(word); }
  static std::uint32_t run_end(std::uint64_t word) { return static_cast<std::uint32_t>((word & ~taken_bit) >> 32); }

  std::size_t threads_;
  std::vector<std::size_t> cuts_;  // run t holds blocks [cuts_[t], cuts_[t + 1])
  std::vector<double> seconds_, work_, pace_;
  long long steps_since_split_ = 0;
  std::unique_ptr<RunClaim[]> claims_;
};

inline bool RunSchedule::claim(std::size_t run, std::uint32_t& block, std::uint32_t& end) {
  std::atomic<std::uint64_t>& word_of_run = claims_[run].word;
  std::uint64_t word = word_of_run.load(std::memory_order_acquire);
  while (next_block(word) < run_end(word)) {
    // The end read with the claim: a thief that has moved it has left this block's partners alone.
    if (word_of_run.compare_exchange_weak(word, word + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
      block = next_block(word);
      end = run_end(word);
      return true;
    }
  }
  return false;
}

template <class Allowed>
bool RunSchedule::take(std::size_t victim, bool earliest, const Allowed& allowed, std::uint32_t& first, std::uint32_t& end) {
  std::atomic<std::uint64_t>& claim = claims_[victim].word;
  std::uint64_t word = claim.load(std::memory_order_acquire);
  for (;;) {
    const std::uint32_t next = next_block(word);
    end = run_end(word);
    if ((word & taken_bit) != 0 || end < next + least_blocks_to_take) return false;
    first = std::max(earliest ? next : next + (end - next) / 2, allowed(next));
    if (first >= end) return false;
    const std::uint64_t taken = taken_bit | static_cast<std::uint64_t>(first) << 32 | next;
    if (claim.compare_exchange_weak(word, taken, std::memory_order_acq_rel, std::memory_order_acquire)) return true;
  }
}

}  // namespace nvs::dem
