#pragma once
/// @file
/// Exact evaluation of a fixed policy: goal probability, moments of the accumulated cost,
/// certainty equivalent, and the full cost distribution.
///
/// Dead-end semantics are those of solve(): in Penalty mode a state with maximal goal
/// probability 0 is terminal and entering it costs D; in MaxProb mode such states are terminal
/// with cost 0. In addition, a state where the policy is -1 (not a goal) and every state of a
/// closed class of the policy's Markov chain that contains no terminal state (the policy loops
/// there forever) is treated as a dead end (entered at cost D, resp. 0).

#include <cstddef>
#include <vector>

#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/solve.hpp"

namespace riskplan::mdp {

/// Figures of one policy from the initial state.
struct PolicyEvaluation {
  double goal_probability = 0;
  double dead_end_probability = 0;     ///< probability of ending in a dead end
  double expected_cost = 0;            ///< E[C], including penalties (Penalty mode)
  double cost_variance = 0;            ///< Var[C]
  double certainty_equivalent = 0;     ///< ln E[e^(lambda C)] / lambda at gamma; E[C] at gamma = 1; +inf if infinite
  std::size_t reachable_states = 0;    ///< states reachable under the policy
};

/// Evaluates @p policy (one local choice index per state, -1 where none) by sparse linear solves
/// per SCC of its Markov chain (Eigen SparseLU), O(states + transitions) for acyclic chains.
/// The variance comes from the recursion Var(s) = sum p [(c + m(s') - m(s))^2 + Var(s')], not
/// from E[C^2] - E[C]^2. @p gamma in (0, 1] is the gamma of the certainty equivalent.
/// @throws std::invalid_argument if the policy has the wrong size or an out-of-range choice.
PolicyEvaluation evaluate_policy(const ExplicitMdp& m, const Policy& policy, double gamma,
                                 const SolveOptions& opt);

/// The distribution of the accumulated cost of a policy (dead-end outcomes include D in
/// Penalty mode), sorted by value.
struct CostDistribution {
  std::vector<double> values;          ///< distinct accumulated costs, ascending
  std::vector<double> probabilities;   ///< their probabilities
  double dead_end_probability = 0;     ///< mass absorbed in dead ends (included in values)
  double truncated_mass = 0;           ///< mass still unabsorbed when the pass stopped
  /// The same outcomes split by how they end: reaching the goal at a cost, and entering a dead
  /// end having accumulated a cost (D not added), each merged and ascending as `values`.
  std::vector<double> goal_values, goal_probabilities;
  std::vector<double> dead_end_values, dead_end_probabilities;
};

/// Forward pass over (state, accumulated cost) pairs from the initial state; costs within
/// 1e-9 (relative, absolute below 1) are merged, which is exact for integer costs. Stops when the
/// unabsorbed mass is below @p tail_mass or after @p max_steps steps.
/// Time O(steps * distinct (state, cost) pairs per step * branching).
CostDistribution cost_distribution(const ExplicitMdp& m, const Policy& policy, const SolveOptions& opt,
                                   double tail_mass = 1e-9, std::size_t max_steps = 1'000'000);

}  // namespace riskplan::mdp
