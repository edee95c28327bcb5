#include "common/worker_team.hpp"

#include "common/thread_pool.hpp"

namespace nvs {

namespace {

// Polls of the generation counter before a waiting helper goes to sleep (~0.5 ms): long enough to
// span the serial work between two loops of a DEM step, a neighbour-list rebuild included (waking a
// sleeping helper costs tens of microseconds per loop: 17.2 against 19.0 million particle-steps/s
// on the Faraday box's flight phase with 20,000 polls, measured).
constexpr int spins_before_sleep = 400000;

}  // namespace

WorkerTeam::WorkerTeam(unsigned threads) {
  const unsigned n = resolve_thread_count(threads);
  for (unsigned t = 1; t < n; ++t) helpers_.emplace_back([this] { help(); });
}

WorkerTeam::~WorkerTeam() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (auto& t : helpers_) t.join();
}

void WorkerTeam::work_on_current() {
  for (;;) {
    const std::size_t b = next_.fetch_add(1);
    if (b >= blocks_) return;
    try {
      (*task_)(b);
    } catch (...) {
      std::lock_guard lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

void WorkerTeam::help() {
  unsigned long long seen = 0;
  for (;;) {
    int spins = 0;
    while (generation_.load(std::memory_order_acquire) == seen && spins < spins_before_sleep) ++spins;
    if (generation_.load(std::memory_order_acquire) == seen) {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_) return;
    work_on_current();
    busy_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void WorkerTeam::for_each_block(std::size_t blocks, const std::function<void(std::size_t)>& task) {
  if (helpers_.empty() || blocks <= 1) {
    for (std::size_t b = 0; b < blocks; ++b) task(b);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    task_ = &task;
    blocks_ = blocks;
    next_ = 0;
    error_ = nullptr;
    busy_ = static_cast<unsigned>(helpers_.size());
    generation_.fetch_add(1, std::memory_order_release);
  }
  wake_.notify_all();
  work_on_current();
  while (busy_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
  if (error_) std::rethrow_exception(error_);
}

}  // namespace nvs
