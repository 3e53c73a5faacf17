#pragma once
/// @file
/// The implicit-model interface every solver in riskplan::mdp works on, and the types shared by
/// explicit and implicit models.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace riskplan::mdp {

/// Index of a state. States are numbered densely from 0 in the order a model discovers them.
using StateId = std::uint32_t;

/// One outcome of applying an action in a state.
struct Outcome {
  StateId target = 0;       ///< successor state
  double probability = 0.0; ///< in (0, 1]; the outcomes of one action sum to 1
  double cost = 0.0;        ///< cost paid on this transition (may depend on the outcome)
};

/// A Markov decision process given implicitly: initial state, goal test, applicable actions and
/// their outcomes on demand. Calls may discover (and number) new states, so the interface is
/// not const. Goal states are absorbing and have no actions; a non-goal state with no applicable
/// action is a dead end.
class ImplicitModel {
 public:
  virtual ~ImplicitModel() = default;

  /// The initial state (always StateId 0 once discovered).
  virtual StateId initial_state() = 0;
  /// True when @p s satisfies the goal.
  virtual bool is_goal(StateId s) = 0;
  /// Number of actions applicable in @p s (0 for goal states and dead ends).
  virtual std::size_t num_actions(StateId s) = 0;
  /// Outcomes of the @p a-th applicable action of @p s, one entry per distinct successor
  /// (probabilities of equal successors merged). Replaces the contents of @p out.
  virtual void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) = 0;
  /// A readable label of the @p a-th applicable action of @p s, e.g. "(move auv wp1 wp2)".
  virtual std::string action_label(StateId s, std::size_t a) = 0;
  /// A readable label of @p s (e.g. its true atoms).
  virtual std::string state_label(StateId s) = 0;
  /// Number of states discovered so far.
  virtual std::size_t num_states() const = 0;
  /// A key of @p s that is equal for two states exactly when some automorphism of the model
  /// (a renaming of interchangeable objects, say) maps one onto the other, so that a search for
  /// a continuation to the goal needs only one state of each orbit; false (the default, @p key
  /// unspecified) where the model knows no symmetry.
  virtual bool canonical_key(StateId s, std::vector<std::uint64_t>& key) {
    (void)s;
    (void)key;
    return false;
  }
  /// A lower bound on the cost of every transition of the model (the default, 0, is what a
  /// search of a model without negative costs may always assume). A search bounds the
  /// cost-to-go of a non-goal state from below by it where the heuristic is not computed yet:
  /// every run from that state takes at least one more step.
  virtual double min_transition_cost() { return 0; }
};

/// A lower bound on the expected cost-to-go of a state (an admissible heuristic).
using Heuristic = std::function<double(StateId)>;

}  // namespace riskplan::mdp
