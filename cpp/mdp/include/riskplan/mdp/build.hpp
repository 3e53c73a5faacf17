#pragma once
/// @file
/// Building explicit MDPs from implicit models.

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/model.hpp"
#include "riskplan/mdp/stop.hpp"

namespace riskplan::mdp {

/// Thrown when more states are reachable than the caller allowed (or, as ModelTooLarge, when the
/// explicit model would outgrow its memory or time budget first).
class StateLimitExceeded : public std::runtime_error {
 public:
  StateLimitExceeded(std::size_t limit, const std::string& what_to_raise);
  std::size_t limit() const { return limit_; }
  /// The budget that stopped the exploration: StateLimit, or a ModelTooLarge's MemoryLimit or
  /// TimeLimit.
  StopReason stopped_by() const { return stopped_by_; }

 protected:
  StateLimitExceeded(const std::string& message, std::size_t limit, StopReason by)
      : std::runtime_error(message), limit_(limit), stopped_by_(by) {}

 private:
  std::size_t limit_;
  StopReason stopped_by_ = StopReason::StateLimit;
};

/// The explicit model of a build_explicit() call would exceed BuildLimits::memory_bytes
/// (@p by = MemoryLimit) or BuildLimits::time_limit_s (TimeLimit); limit() is the number of
/// states built when it stopped. (Callers passing on a failed build may give StateLimit.)
class ModelTooLarge : public StateLimitExceeded {
 public:
  ModelTooLarge(const std::string& message, std::size_t states, StopReason by) : StateLimitExceeded(message, states, by) {}
};

/// Figures of a running build_explicit() (BuildLimits::progress).
struct BuildProgress {
  double elapsed_s = 0;         ///< wall-clock seconds since the build started
  std::size_t states_built = 0;       ///< states whose choices are in the model
  std::size_t states_discovered = 0;  ///< states reached (built, or waiting to be)
  std::size_t transitions = 0;        ///< transitions so far
};

/// Budgets of build_explicit() besides its state limit.
struct BuildLimits {
  /// Approximate bytes of the explicit model (transitions, choices, states and labels); 0: none.
  /// The default keeps a model with many actions per state from exhausting memory long before
  /// the state limit.
  std::size_t memory_bytes = std::size_t{4} << 30;
  double time_limit_s = 0.0;  ///< wall-clock budget (s); 0: none
  /// Called about every progress_interval_s of wall-clock time while the build runs (never for a
  /// build that ends sooner); null: never. It changes nothing in the model. An exception it
  /// throws aborts the build and propagates out of build_explicit() (from Python: Ctrl-C).
  std::function<void(const BuildProgress&)> progress;
  double progress_interval_s = 1.0;  ///< must be > 0 when progress is set (std::invalid_argument)
};

/// Breadth-first exploration from the initial state. Explicit state i is the i-th state
/// discovered; `initial` is 0. With @p with_labels, state and choice labels are copied.
/// @param model_ids optional output: the model's StateId of each explicit state
/// @throws StateLimitExceeded when more than @p state_limit states are reachable
/// Time O(reachable states + transitions), plus the model's cost per call.
/// @throws ModelTooLarge (a StateLimitExceeded) when @p limits are exceeded first
ExplicitMdp build_explicit(ImplicitModel& model, std::size_t state_limit, bool with_labels = true,
                           std::vector<StateId>* model_ids = nullptr, const BuildLimits& limits = {});

/// The Markov chain reachable from the initial state under @p policy (model state -> action
/// index, or -1 for none): one choice per non-goal state (or none for dead ends / -1), with the
/// action and state labels. @p model_ids receives the model's StateId of each chain state.
/// @throws StateLimitExceeded when more than @p state_limit states are reachable
/// @throws std::invalid_argument for an out-of-range action index
ExplicitMdp policy_chain(ImplicitModel& model, const std::function<int(StateId)>& policy,
                         std::size_t state_limit, std::vector<StateId>* model_ids = nullptr);

}  // namespace riskplan::mdp
