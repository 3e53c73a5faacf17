// Monte Carlo over runs on a std::thread pool: an atomic run counter hands out run indices, results
// are stored by index (so they do not depend on the thread count), and the calling thread reports
// progress and propagates a stop or an exception.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "riskplan/sim/simulator.hpp"

namespace riskplan::sim {

MonteCarloResult Simulator::monte_carlo(const motion::Trajectory& trajectory, std::size_t runs, std::uint64_t seed,
                                        std::size_t threads, const MonteCarloOptions& options) const {
  trajectory.validate();
  for (std::size_t r : options.history_runs)
    if (r >= runs)
      throw std::invalid_argument("MonteCarloOptions.history_runs: run " + std::to_string(r) + " is not below runs (" +
                                  std::to_string(runs) + ")");
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::max<std::size_t>(1, std::min(threads, runs));
  const auto t0 = std::chrono::steady_clock::now();

  MonteCarloResult out;
  out.threads = threads;
  std::vector<RunResult> results(runs);
  std::vector<char> finished(runs, 0);
  out.histories.resize(options.history_runs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> halt{false};
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable wake;
  auto stop_requested = [&] { return halt.load() || (options.stop && options.stop->load()); };

  auto worker = [&] {
    try {
      for (;;) {
        if (stop_requested()) return;
        const std::size_t i = next.fetch_add(1);
        if (i >= runs) return;
        History* history = nullptr;
        for (std::size_t h = 0; h < options.history_runs.size(); ++h)
          if (options.history_runs[h] == i) history = &out.histories[h];
        results[i] = run(trajectory, seed, i, options.fix_actions, history);
        // Copies for repeated history runs (the same index listed twice).
        for (std::size_t h = 0; h < options.history_runs.size(); ++h)
          if (options.history_runs[h] == i && &out.histories[h] != history) out.histories[h] = *history;
        finished[i] = 1;
        done.fetch_add(1);
        wake.notify_one();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      halt = true;
      wake.notify_one();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (std::size_t i = 0; i < threads; ++i) pool.emplace_back(worker);

  std::exception_ptr callback_failure;
  auto report = [&] {
    if (!options.progress || callback_failure) return;
    try {
      options.progress(done.load(), runs);
    } catch (...) {
      callback_failure = std::current_exception();
      halt = true;
    }
  };
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex);
    wake.wait_for(lock, std::chrono::milliseconds(100));
    lock.unlock();
    if (done.load() >= runs || halt.load() || (options.stop && options.stop->load())) break;
    report();
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  report();
  if (callback_failure) std::rethrow_exception(callback_failure);

  for (std::size_t i = 0; i < runs; ++i)
    if (finished[i]) {
      out.simulated_s += results[i].exec_time_s;
      out.runs.push_back(std::move(results[i]));
    }
  out.stopped = out.runs.size() < runs;
  if (out.stopped) {
    // Only the histories of finished runs are meaningful.
    std::vector<History> kept;
    for (std::size_t h = 0; h < options.history_runs.size(); ++h)
      if (finished[options.history_runs[h]]) kept.push_back(std::move(out.histories[h]));
    out.histories = std::move(kept);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace riskplan::sim
