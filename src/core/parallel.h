#pragma once
// Parallelism is across independent items (shapes, scales), never inside BLAS, and every item
// writes only its own output slot, so results do not depend on the thread count.
#include <cstddef>
#include <functional>

namespace pr {

// 0 = all hardware threads. Applies to every later parallel_for in the process.
void set_thread_count(int threads);
int thread_count();

// Calls body(i) for i in [0, n), possibly concurrently. Exceptions are rethrown on the caller
// (the one from the smallest index wins, so error messages are deterministic).
void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body);

}  // namespace pr
