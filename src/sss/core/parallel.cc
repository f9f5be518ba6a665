#include "sss/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace sss {

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

void ParallelFor(int begin, int end, const std::function<void(int)>& body, int threads,
                 int chunk) {
  if (end <= begin) return;
  chunk = std::max(chunk, 1);
  const int workers = std::min(threads > 0 ? threads : HardwareThreads(),
                               (end - begin + chunk - 1) / chunk);
  std::atomic<int> next{begin};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&]() {
    for (;;) {
      const int start = next.fetch_add(chunk);
      if (start >= end) return;
      try {
        for (int i = start; i < std::min(start + chunk, end); ++i) body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(end);
        return;
      }
    }
  };
  if (workers <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace sss
