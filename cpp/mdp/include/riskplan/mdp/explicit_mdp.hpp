#pragma once
/// @file
/// Explicit MDPs in compressed sparse row form with row groups (one group of choices per state,
/// one row of transitions per choice), the layout Storm and PRISM use.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "riskplan/mdp/model.hpp"

namespace riskplan::mdp {

/// An explicit MDP. Choice `c` of state `s` is the global choice index `state_begin[s] + c`;
/// its transitions are `[choice_begin[k], choice_begin[k+1])` in `target`, `probability`, `cost`.
struct ExplicitMdp {
  std::vector<std::uint64_t> state_begin{0};   ///< size num_states()+1, into the choices
  std::vector<std::uint64_t> choice_begin{0};  ///< size num_choices()+1, into the transitions
  std::vector<StateId> target;                 ///< successor of each transition
  std::vector<double> probability;             ///< probability of each transition
  std::vector<double> cost;                    ///< cost of each transition
  std::vector<std::uint8_t> goal;              ///< 1 for goal states (absorbing, no choices)
  StateId initial = 0;                         ///< initial state
  std::vector<std::string> choice_labels;      ///< optional, one per choice
  std::vector<std::string> state_labels;       ///< optional, one per state

  std::size_t num_states() const { return goal.size(); }
  std::size_t num_choices() const { return choice_begin.size() - 1; }
  std::size_t num_transitions() const { return target.size(); }
  std::size_t num_choices(StateId s) const { return state_begin[s + 1] - state_begin[s]; }
  bool is_goal(StateId s) const { return goal[s] != 0; }
  /// A non-goal state without choices.
  bool is_dead_end(StateId s) const { return !is_goal(s) && num_choices(s) == 0; }

  /// Appends a state with no choices yet; returns its id. Choices are added to the last state.
  StateId add_state(bool is_goal_state);
  /// Appends a choice (with the given transitions) to the last added state.
  void add_choice(const std::vector<Outcome>& outcomes, std::string label = {});

  /// Checks the structural invariants (sizes, ranges, probabilities summing to 1 within 1e-9,
  /// goal states without choices) and throws std::invalid_argument naming the first violation.
  void validate() const;
};

}  // namespace riskplan::mdp
