// An ensemble's realisations in batches, each batch written to its own folder under DIR/partial/
// as soon as its last realisation is done, so that an interrupted ensemble (killed, out of time)
// resumes from what it had finished (`--resume DIR`) and loses at most the batches under way.
// A batch folder is whole or absent: it is written under a temporary name and renamed. What the
// batches hold is the model's business (its raw-record writer and reader); the journal knows only
// slots 0..slots-1 of the shard, cut into batches of `batch_size`, and DIR/partial/journal.json,
// the experiment's description (checked on resume) with the batch size.
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

namespace nvs {

class BatchJournal {
 public:
  // A journal for a new run in `dir`: DIR/partial/ is created afresh (InputError if `dir` already
  // holds an unfinished run: it should be resumed, or removed).
  static BatchJournal start(const std::filesystem::path& dir, const nlohmann::json& experiment, std::size_t slots);
  // The journal an interrupted run left in `dir` (InputError naming the folder when there is none).
  static BatchJournal resume(const std::filesystem::path& dir);

  const nlohmann::json& experiment() const { return experiment_; }
  std::size_t batches() const { return (slots_ + batch_size_ - 1) / batch_size_; }
  std::size_t batch_of(std::size_t slot) const { return slot / batch_size_; }
  std::size_t first_slot(std::size_t batch) const { return batch * batch_size_; }
  std::size_t end_slot(std::size_t batch) const;
  bool done(std::size_t batch) const;
  std::filesystem::path folder(std::size_t batch) const;

  // Counts one finished slot; true for the call that finishes its batch, whose caller then writes it.
  bool finish_slot(std::size_t slot);
  // Writes batch `batch` by `write(folder)` into a temporary folder, then renames it into place.
  void write_batch(std::size_t batch, const std::function<void(const std::filesystem::path&)>& write) const;
  // Removes DIR/partial (once the run's own outputs are written).
  void remove() const;

  // The slots of the unfinished batches, in order; each finished batch's records are read by
  // `read(folder)` (the model's raw-record reader) and handed to `take(first_slot, records)`.
  // InputError naming the folder when a batch holds another experiment or another count.
  template <class Read, class Description, class Take>
  std::vector<std::size_t> slots_to_run(const Read& read, const Description& experiment_of, const Take& take) const {
    std::vector<std::size_t> slots;
    for (std::size_t b = 0; b < batches(); ++b) {
      if (!done(b)) {
        for (std::size_t slot = first_slot(b); slot < end_slot(b); ++slot) slots.push_back(slot);
        continue;
      }
      auto batch = read(folder(b));
      if (experiment_of(batch) != experiment_ || batch.records.size() != end_slot(b) - first_slot(b)) {
        throw_foreign_batch(b);
      }
      take(b, batch);
    }
    return slots;
  }

 private:
  BatchJournal(std::filesystem::path partial, nlohmann::json experiment, std::size_t slots, std::size_t batch_size);
  [[noreturn]] void throw_foreign_batch(std::size_t batch) const;
  std::filesystem::path partial_;
  nlohmann::json experiment_;
  std::size_t slots_ = 0, batch_size_ = 1;
  std::unique_ptr<std::atomic<std::size_t>[]> remaining_;  // per batch, slots not yet finished
};

}  // namespace nvs
