#pragma once
// A minimal parallel-for over an index range. Work items are handed out in chunks from an
// atomic counter; the result of each item must not depend on which thread runs it, so results
// stay deterministic whatever the thread count.

#include <functional>

namespace sss {

// Number of hardware threads (at least 1).
int HardwareThreads();

// Calls body(i) for every i in [begin, end) on `threads` workers (0 = all cores). Exceptions
// thrown by body are rethrown (the first one) after all workers stop.
void ParallelFor(int begin, int end, const std::function<void(int)>& body, int threads = 0,
                 int chunk = 1);

}  // namespace sss
