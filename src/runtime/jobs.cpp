// The job pool (include/terra/runtime/jobs.hpp).
#include "terra/runtime/jobs.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace terra::runtime {

void for_each_parallel(std::size_t count, std::size_t workers, const std::function<void(std::size_t)>& f,
                       on_error policy) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  auto work = [&] {
    for (;;) {
      if (policy == on_error::stop && failed.load()) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        f(i);
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  const std::size_t n = std::min(workers, count);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < n; ++t) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no more threads: those started and this one do the jobs
    }
  }
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

auto threads_per_job(std::size_t threads, std::size_t count) -> std::size_t {
  const std::size_t workers = std::max<std::size_t>(1, std::min(threads, std::max<std::size_t>(count, 1)));
  return std::max<std::size_t>(1, threads / workers);
}

}  // namespace terra::runtime
