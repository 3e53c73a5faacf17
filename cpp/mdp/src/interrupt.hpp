#pragma once
// SolveOptions::interrupt polled from a long loop: called at most every kInterval of wall-clock
// time, so that a check taking a lock (Python's GIL) costs nothing next to the work between calls.

#include <chrono>
#include <functional>

namespace riskplan::mdp::detail {

class InterruptPoll {
 public:
  static constexpr std::chrono::milliseconds kInterval{5};
  explicit InterruptPoll(const std::function<void()>* check = nullptr) : check_(check) {}
  /// Calls the check when one is set and kInterval has passed since the last call; whatever it
  /// throws propagates.
  void operator()() {
    if (check_ != nullptr) (*this)(*check_);
  }
  /// The same with @p check given here (for owners that may move, such as a search's state).
  void operator()(const std::function<void()>& check) {
    if (check) call_at(std::chrono::steady_clock::now(), check);
  }
  /// The same at a time @p now the caller has just read (no clock read of its own).
  void at(std::chrono::steady_clock::time_point now) {
    if (check_ != nullptr && *check_) call_at(now, *check_);
  }

 private:
  void call_at(std::chrono::steady_clock::time_point now, const std::function<void()>& check) {
    if (now < next_) return;
    next_ = now + kInterval;
    check();
  }

  const std::function<void()>* check_;
  std::chrono::steady_clock::time_point next_{};
};

}  // namespace riskplan::mdp::detail
