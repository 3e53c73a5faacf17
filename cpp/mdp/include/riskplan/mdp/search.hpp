#pragma once
/// @file
/// Heuristic search on implicit models too large to build explicitly: ILAO* (improved LAO*,
/// deterministic) and LRTDP (labelled RTDP, seeded), for expected cost (gamma = 1) and
/// exponential utility in log space (gamma < 1; an admissible h on the expected cost-to-go gives
/// W = ln U >= lambda h, since the certainty equivalent is >= the expected cost).
///
/// Dead ends are handled in Penalty mode only: non-goal states without actions, and states whose
/// fully expanded closure contains no goal (traps), cost D to enter. MaxProb needs the maximal
/// goal probability of every state, hence an explicit model: search() rejects it.
///
/// Soundness: the algorithms grow an envelope of expanded states. When the greedy policy stops
/// expanding, the envelope is solved exactly by solve() with every unexpanded state ("tip")
/// replaced by a terminal of cost h (a relaxation, so its value is a lower bound on the optimum).
/// If that policy reaches a tip, the tips it reaches are expanded and the search goes on;
/// otherwise its value on the states it reaches is exact (the upper bound) and the envelope's
/// value at the initial state is the lower bound.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/model.hpp"
#include "riskplan/mdp/solve.hpp"

namespace riskplan::mdp {

enum class SearchAlgorithm { ILao, Lrtdp };

struct SearchOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::ILao;
  std::size_t state_limit = 5'000'000;  ///< maximum number of expanded states (StateLimitExceeded beyond)
  std::uint64_t seed = 0;               ///< LRTDP outcome sampling
  double epsilon = 1e-6;                ///< Bellman residual (cost units) of the search phase
  /// Wall-clock budget in seconds (0: none); SearchBudgetExceeded beyond. A budget makes the
  /// outcome machine-dependent (solved or stopped), never the values of a completed search.
  double time_limit_s = 0.0;
  /// ILAO*: a pass goes on into the greedy successors of a state it has just expanded while the
  /// backup did not raise that state's value (a long plan with an informed heuristic then grows
  /// by a whole path per pass: the paper's 50states problem needs 4 passes instead of 127 and
  /// one envelope verification instead of two, about 1.5 ms of 8). Off by default: on some
  /// IPPC problems the envelopes it grows take the verification far longer (ippc2006
  /// elevators p09: 0.05 s -> 3 s, ex-blocksworld p10: 0.7 s -> over 3 s).
  bool deep_passes = false;
};

/// Thrown when a search exceeds SearchOptions::time_limit_s. Carries what was established.
class SearchBudgetExceeded : public std::runtime_error {
 public:
  SearchBudgetExceeded(double limit_s, std::size_t expanded, double lower_bound);
  double limit_s;
  std::size_t states_expanded;
  double lower_bound;  ///< a lower bound on the optimum at the initial state (criterion units)
};

struct SearchResult {
  bool feasible = true;
  std::string message;
  double value_at_initial = 0, lower_bound = 0, upper_bound = 0;  ///< objective (expected cost or CE) at s0
  /// Of the returned policy (exact, same dead-end semantics as solve()).
  double goal_probability = 0, expected_cost = 0, cost_variance = 0, certainty_equivalent = 0;
  std::size_t states_expanded = 0, states_generated = 0;
  ExplicitMdp chain;                   ///< the policy's reachable Markov chain (policy_chain)
  std::vector<StateId> chain_states;   ///< model StateId of each chain state
  std::vector<std::string> plan_labels_by_chain_state;  ///< action label per chain state ("" if none)
  std::vector<std::int32_t> policy_by_chain_state;      ///< model action index per chain state (-1 if none)
  std::uint64_t transition_updates = 0;
};

/// A heuristic that also bounds the successors of a state through each of its actions without
/// evaluating them, e.g. by landmark inheritance: a disjunctive action landmark of s that does
/// not contain action a is a landmark of every successor of s through a, so the landmarks of a
/// cost partitioning at s that do not contain a still sum to a lower bound there.
class SuccessorBoundHeuristic {
 public:
  virtual ~SuccessorBoundHeuristic() = default;
  /// A lower bound on the cost to go of @p s (+infinity: no goal is reachable), in the sense of
  /// search()'s heuristic.
  virtual double value(StateId s) = 0;
  /// Fills @p bound with one lower bound per applicable action of @p s (in the model's action
  /// order): every successor of s through action a (other than s itself) has a cost to go of at
  /// least bound[a].
  virtual void successor_bounds(StateId s, std::vector<double>& bound) = 0;
  /// A lower bound on the cost to go of @p s, a successor of @p parent (already evaluated)
  /// through its @p action-th applicable action; it may reuse what the evaluation of @p parent
  /// found (e.g. its landmarks), so it may differ from value(s), but it must be as sound.
  /// The default is value(s).
  virtual double value_from(StateId s, StateId parent, std::size_t action) {
    (void)parent;
    (void)action;
    return value(s);
  }
};

/// Wraps a SuccessorBoundHeuristic as a Heuristic; search() recognises it (through
/// std::function::target) and then evaluates the heuristic lazily, only on states it is about to
/// expand, using the successor bounds of their parents until then, and evaluates a state through
/// value_from with the parent that gave its tightest successor bound.
struct BoundedHeuristic {
  std::shared_ptr<SuccessorBoundHeuristic> impl;
  double operator()(StateId s) const { return impl->value(s); }
};

/// Searches @p model from its initial state. @p h must be a lower bound on the cost to go of the
/// criterion, in cost units: the expected cost for gamma = 1, the certainty-equivalent cost
/// W / lambda for gamma < 1 (any lower bound on the expected cost is one, by Jensen's inequality;
/// h = 0 is always admissible when costs are >= 0); the lower bound reported is only sound if it
/// is.
/// @throws std::invalid_argument for MaxProb mode or invalid options, StateLimitExceeded,
/// SearchBudgetExceeded.
SearchResult search(ImplicitModel& model, const Heuristic& h, const SolveOptions& opt, const SearchOptions& so);

}  // namespace riskplan::mdp
