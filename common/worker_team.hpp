// A fixed team of threads for loops that run many thousands of times per second (the DEM time
// step): `for_each_block(blocks, task)` calls task(b) once for every b in [0, blocks) and returns when
// all are done. The caller's thread takes part; the others wait between loops, spinning briefly
// and then sleeping. Which thread runs a block is not fixed, so a task must write only what its
// block owns; results then do not depend on the number of threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace nvs {

class WorkerTeam {
 public:
  explicit WorkerTeam(unsigned threads);  // 0: all hardware threads
  ~WorkerTeam();
  WorkerTeam(const WorkerTeam&) = delete;
  WorkerTeam& operator=(const WorkerTeam&) = delete;

  unsigned size() const { return static_cast<unsigned>(helpers_.size()) + 1; }
  void for_each_block(std::size_t blocks, const std::function<void(std::size_t)>& task);

 private:
  void help();
  void work_on_current();

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<unsigned long long> generation_{0};
  std::atomic<std::size_t> next_{0};
  std::atomic<unsigned> busy_{0};
  std::atomic<bool> stop_{false};
  std::size_t blocks_ = 0;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::exception_ptr error_;
  std::mutex error_mutex_;
};

}  // namespace nvs
