// Runs the realisations of an ensemble's shard over threads, for either model M (ensemble_model.hpp):
// shard I/K computes realisations I, I+K, ... (ensemble_shards.hpp), each from its own random
// stream, so that the results do not depend on the thread count; a realisation whose solver fails
// is kept with its reason and left out of the tallies; progress goes to a terminal's stderr. With a
// journal (batch_journal.hpp) each finished batch is written as raw records into its folder
// (ensemble_folder.hpp), and the batches the journal already holds are read instead of run (a
// resumed run): the result is the same either way.
#pragma once

#include "common/batch_journal.hpp"
#include "common/ensemble_folder.hpp"
#include "common/ensemble_shards.hpp"
#include "common/error.hpp"
#include "common/progress.hpp"
#include "common/thread_pool.hpp"

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace nvs {

template <EnsembleModel M>
typename M::Data run_ensemble(const typename M::Spec& spec, BatchJournal* journal = nullptr) {
  using Data = typename M::Data;
  const auto start = std::chrono::steady_clock::now();
  Data data = empty_ensemble<M>(spec);
  const std::vector<std::uint64_t> indices = shard_realisations(spec.runs, spec.shard_index, spec.shard_count);
  data.records.resize(indices.size());
  // The slots still to run; a journal's finished batches are read back instead.
  std::vector<std::size_t> to_run;
  std::vector<std::optional<Data>> batch_tallies;  // each made when its batch counts a first realisation, freed when it is written
  std::vector<std::unique_ptr<std::mutex>> batch_locks;
  if (journal) {
    batch_tallies.resize(journal->batches());
    for (std::size_t b = 0; b < journal->batches(); ++b) batch_locks.push_back(std::make_unique<std::mutex>());
    to_run = journal->slots_to_run(read_ensemble_raw<M>, [](const Data& d) { return ensemble_description<M>(d.spec); },
                                   [&](std::size_t b, Data& batch) {
                                     for (std::size_t slot = journal->first_slot(b); slot < journal->end_slot(b); ++slot) {
                                       data.records[slot] = std::move(batch.records[slot - journal->first_slot(b)]);
                                     }
                                     M::add_tallies(data, batch);
                                   });
  } else {
    for (std::size_t slot = 0; slot < indices.size(); ++slot) to_run.push_back(slot);
  }
  std::mutex total_lock;
  Progress progress(M::progress_label, to_run.size());
  parallel_for(to_run.size(), resolve_thread_count(spec.threads), [&](std::size_t job, unsigned) {
    const std::size_t slot = to_run[job];
    typename M::Record record;
    record.index = indices[slot];
    Data own = empty_ensemble<M>(spec);
    try {
      M::run_realisation(spec, record, own);
    } catch (const SolverError& e) {
      record.failure = e.what();  // its tallies are left out with it
    }
    const bool counted = record.failure.empty();
    data.records[slot] = std::move(record);
    progress.advance();
    if (counted) {
      const std::lock_guard<std::mutex> hold(total_lock);
      M::add_tallies(data, own);
    }
    if (!journal) return;
    const std::size_t b = journal->batch_of(slot);
    if (counted) {
      const std::lock_guard<std::mutex> hold(*batch_locks[b]);
      if (batch_tallies[b]) {
        M::add_tallies(*batch_tallies[b], own);
      } else {
        batch_tallies[b] = std::move(own);
      }
    }
    if (!journal->finish_slot(slot)) return;
    Data batch = batch_tallies[b] ? std::move(*batch_tallies[b]) : empty_ensemble<M>(spec);  // empty: every realisation of the batch failed
    batch_tallies[b].reset();
    batch.records.assign(data.records.begin() + static_cast<std::ptrdiff_t>(journal->first_slot(b)),
                         data.records.begin() + static_cast<std::ptrdiff_t>(journal->end_slot(b)));
    journal->write_batch(b, [&](const std::filesystem::path& folder) { write_ensemble_raw<M>(batch, folder); });
  });
  data.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return data;
}

// The journal of a new run of `spec` in `dir` (BatchJournal::start with the shard's slots).
template <EnsembleModel M>
BatchJournal start_journal(const std::filesystem::path& dir, const typename M::Spec& spec) {
  return BatchJournal::start(dir, ensemble_description<M>(spec), shard_realisations(spec.runs, spec.shard_index, spec.shard_count).size());
}

}  // namespace nvs
