// Work spread over threads: parallel_for hands out indices 0..count-1 dynamically; each index is
// processed exactly once and writes only its own result slot, so results do not depend on the
// number of threads or on scheduling. The first exception thrown by any task is rethrown.
#pragma once

#include <cstddef>
#include <functional>

namespace nvs {

// threads == 0 means std::thread::hardware_concurrency().
unsigned resolve_thread_count(unsigned threads);

void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t index, unsigned worker)>& task);

}  // namespace nvs
