// The batches of an ensemble and their folders (batch_journal.hpp).
#include "common/batch_journal.hpp"

#include "common/atomic_file.hpp"
#include "common/error.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

namespace nvs {

namespace {

// About this many batches a run: each costs a few small files, and an interruption loses at most
// the batches under way (one per thread).
constexpr std::size_t batches_per_run = 200;

std::filesystem::path partial_folder(const std::filesystem::path& dir) { return dir / "partial"; }

}  // namespace

BatchJournal::BatchJournal(std::filesystem::path partial, nlohmann::json experiment, std::size_t slots, std::size_t batch_size)
    : partial_(std::move(partial)), experiment_(std::move(experiment)), slots_(slots), batch_size_(std::max<std::size_t>(1, batch_size)),
      remaining_(std::make_unique<std::atomic<std::size_t>[]>(batches())) {
  for (std::size_t b = 0; b < batches(); ++b) remaining_[b] = done(b) ? 0 : end_slot(b) - first_slot(b);
}

BatchJournal BatchJournal::start(const std::filesystem::path& dir, const nlohmann::json& experiment, std::size_t slots) {
  const auto partial = partial_folder(dir);
  if (std::filesystem::exists(partial)) {
    throw InputError(partial.string() + ": an unfinished ensemble is here: continue it with --resume " + dir.string() +
                     ", or remove the folder");
  }
  ensure_directory(partial, "--out");
  const std::size_t batch_size = (slots + batches_per_run - 1) / batches_per_run;
  write_json_atomically(partial / "journal.json", {{"experiment", experiment}, {"slots", slots}, {"batch_size", batch_size}});
  return BatchJournal(partial, experiment, slots, batch_size);
}

BatchJournal BatchJournal::resume(const std::filesystem::path& dir) {
  const auto file = partial_folder(dir) / "journal.json";
  std::ifstream in(file);
  if (!in) throw InputError("--resume " + dir.string() + ": no unfinished ensemble there (" + file.string() + " is missing)");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    return BatchJournal(partial_folder(dir), j.at("experiment"), j.at("slots").get<std::size_t>(), j.at("batch_size").get<std::size_t>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not an ensemble journal (" + e.what() + ")");
  }
}

std::size_t BatchJournal::end_slot(std::size_t batch) const { return std::min(slots_, (batch + 1) * batch_size_); }

std::filesystem::path BatchJournal::folder(std::size_t batch) const {
  char name[32];
  std::snprintf(name, sizeof name, "batch_%06zu", batch);
  return partial_ / name;
}

bool BatchJournal::done(std::size_t batch) const { return std::filesystem::is_directory(folder(batch)); }

bool BatchJournal::finish_slot(std::size_t slot) { return remaining_[batch_of(slot)].fetch_sub(1) == 1; }

void BatchJournal::write_batch(std::size_t batch, const std::function<void(const std::filesystem::path&)>& write) const {
  const auto final_folder = folder(batch);
  auto temporary = final_folder;
  temporary += ".writing";
  std::filesystem::remove_all(temporary);
  std::filesystem::create_directories(temporary);
  write(temporary);
  std::filesystem::rename(temporary, final_folder);
}

void BatchJournal::remove() const { std::filesystem::remove_all(partial_); }

void BatchJournal::throw_foreign_batch(std::size_t batch) const {
  throw InputError(folder(batch).string() + ": not a batch of this ensemble (another experiment, or another number of realisations)");
}

}  // namespace nvs
