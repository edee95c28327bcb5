// Progress of long runs on stderr (runs done, rate, time left), only when stderr is a terminal, so
// logs and pipes stay quiet (docs/design.md section 3.2). Thread-safe; reports at most a few times a
// second.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace nvs {

class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void advance(std::size_t done = 1);

 private:
  void print(std::size_t done, bool final_line);
  std::string label_;
  std::size_t total_;
  bool enabled_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
};

}  // namespace nvs
