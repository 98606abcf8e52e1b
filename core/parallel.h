// The core's only way to run work in parallel: on exactly the number of threads its parameters
// give (Params::threads), the calling thread included, and none beyond it.
#pragma once

#include <functional>

namespace jp {

// Calls task(0) .. task(count - 1), each once, on min(threads, count) threads (the caller is
// one of them; with threads <= 1 it runs them in order on the caller); returns when all are done.
// Tasks must not throw.
void ParallelFor(int threads, int count, const std::function<void(int)>& task);

}  // namespace jp
