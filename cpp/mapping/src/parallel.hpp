#pragma once
// A fork-join loop over [0, n) on std::threads. Work is handed out in fixed chunks through an
// atomic counter, so which thread runs an index varies but what an index computes does not.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

namespace riskplan::mapping::detail {

inline std::size_t resolve_threads(std::size_t threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  return threads;
}

/// Joins every thread of a pool when it goes out of scope, also during unwinding: a joinable
/// std::thread destroyed would call std::terminate.
class JoinAll {
 public:
  explicit JoinAll(std::vector<std::thread>& pool) : pool_(pool) {}
  ~JoinAll() {
    for (auto& t : pool_)
      if (t.joinable()) t.join();
  }
  JoinAll(const JoinAll&) = delete;
  JoinAll& operator=(const JoinAll&) = delete;

 private:
  std::vector<std::thread>& pool_;
};

/// Calls body(begin, end) on disjoint chunks covering [0, n). The first exception thrown by any
/// chunk is rethrown here after all threads have joined. `check`, when set, is called on the
/// calling thread between the chunks it runs (a stop request: an exception it throws stops the
/// loop like one from a chunk). When a thread cannot be started the loop runs on those that were.
template <typename Body>
void parallel_for(std::size_t n, std::size_t threads, std::size_t chunk, Body&& body,
                  const std::function<void()>& check = {}) {
  if (n == 0) return;
  chunk = std::max<std::size_t>(1, chunk);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  threads = std::min(resolve_threads(threads), chunks);
  if (threads <= 1) {
    if (!check) {
      body(std::size_t{0}, n);
      return;
    }
    for (std::size_t c = 0; c < chunks; ++c) {
      check();
      body(c * chunk, std::min(n, (c + 1) * chunk));
    }
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto fail = [&] {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (!error) error = std::current_exception();
    next.store(chunks, std::memory_order_relaxed);
  };
  auto worker = [&](bool caller) {
    for (;;) {
      try {
        if (caller && check) check();
      } catch (...) {
        fail();
        return;
      }
      const std::size_t c = next.fetch_add(1, std::memory_order_relaxed);
      if (c >= chunks) return;
      try {
        body(c * chunk, std::min(n, (c + 1) * chunk));
      } catch (...) {
        fail();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  {
    JoinAll join(pool);
    try {
      pool.reserve(threads - 1);
      for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker, false);
    } catch (const std::system_error&) {
      // No more threads (a resource limit): the ones started and this one do the work.
    } catch (const std::bad_alloc&) {
    }
    worker(true);
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace riskplan::mapping::detail
