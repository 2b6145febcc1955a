// terra::runtime the job pool: independent jobs f(0) ... f(count - 1) on a few threads, with
// results that do not depend on how many (each job writes only its own slot).
#pragma once

#include <cstddef>
#include <functional>

namespace terra::runtime {

/// What the pool does once a job has thrown.
enum class on_error {
  finish,  ///< run every other job still, then rethrow
  stop,    ///< start no further job (those running finish), then rethrow
};

/// f(i) for every i in [0, count) exactly once (with on_error::stop: until a job throws), on up to
/// `workers` threads, the calling thread one of them; indices are handed out in increasing order.
/// workers <= 1 or count <= 1: inline, in order, on the calling thread. An exception thrown by
/// f(i) is kept for its index; after every thread has joined, the one of the lowest index is
/// rethrown. f must be safe to call from several threads at once for different indices.
void for_each_parallel(std::size_t count, std::size_t workers, const std::function<void(std::size_t)>& f,
                       on_error policy = on_error::finish);

/// How many threads each of `count` jobs gets when `threads` are shared among at most `threads`
/// workers running the jobs side by side: threads / min(threads, max(count, 1)), at least 1.
auto threads_per_job(std::size_t threads, std::size_t count) -> std::size_t;

}  // namespace terra::runtime
