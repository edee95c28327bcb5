#include "progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace nvs {

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), enabled_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

Progress::~Progress() {
  if (enabled_ && done_.load() > 0) print(done_.load(), true);
}

void Progress::advance(std::size_t done) {
  const std::size_t now_done = done_.fetch_add(done) + done;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - last_print_ < std::chrono::milliseconds(250)) return;
  last_print_ = now;
  print(now_done, false);
}

void Progress::print(std::size_t done, bool final_line) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double left = rate > 0 ? static_cast<double>(total_ - std::min(done, total_)) / rate : 0.0;
  std::fprintf(stderr, "\r%s: %zu/%zu  %.1f/s  %.0f s left   %s", label_.c_str(), done, total_, rate, left,
               final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace nvs
