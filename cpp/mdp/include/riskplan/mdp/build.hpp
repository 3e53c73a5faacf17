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

namespace riskplan::mdp {

/// Thrown when more states are reachable than the caller allowed.
class StateLimitExceeded : public std::runtime_error {
 public:
  StateLimitExceeded(std::size_t limit, const std::string& what_to_raise);
  std::size_t limit() const { return limit_; }

 private:
  std::size_t limit_;
};

/// Breadth-first exploration from the initial state. Explicit state i is the i-th state
/// discovered; `initial` is 0. With @p with_labels, state and choice labels are copied.
/// @param model_ids optional output: the model's StateId of each explicit state
/// @throws StateLimitExceeded when more than @p state_limit states are reachable
/// Time O(reachable states + transitions), plus the model's cost per call.
ExplicitMdp build_explicit(ImplicitModel& model, std::size_t state_limit, bool with_labels = true,
                           std::vector<StateId>* model_ids = nullptr);

/// The Markov chain reachable from the initial state under @p policy (model state -> action
/// index, or -1 for none): one choice per non-goal state (or none for dead ends / -1), with the
/// action and state labels. @p model_ids receives the model's StateId of each chain state.
/// @throws StateLimitExceeded, std::invalid_argument for an out-of-range action index
ExplicitMdp policy_chain(ImplicitModel& model, const std::function<int(StateId)>& policy,
                         std::size_t state_limit, std::vector<StateId>* model_ids = nullptr);

}  // namespace riskplan::mdp
