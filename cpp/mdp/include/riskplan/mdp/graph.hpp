#pragma once
/// @file
/// Graph analyses of explicit MDPs: reachability, strongly connected components (iterative
/// Tarjan, no recursion) and the qualitative probability-0 / probability-1 analyses.
/// All functions are O(states + transitions) unless stated otherwise.

#include <cstdint>
#include <vector>

#include "riskplan/mdp/explicit_mdp.hpp"

namespace riskplan::mdp {

/// A partition of (a subset of) the states into strongly connected components.
/// Components are numbered in reverse topological order: every edge from component i leads to a
/// component j <= i, so processing components 0, 1, 2, ... visits successors first.
struct SccDecomposition {
  static constexpr std::uint32_t none = 0xffffffffu;
  std::vector<std::uint32_t> component;  ///< per state: its component, or `none` if excluded
  std::vector<std::uint32_t> begin{0};   ///< size num_components()+1, into `states`
  std::vector<StateId> states;           ///< the states of component i: [begin[i], begin[i+1])
  std::size_t num_components() const { return begin.size() - 1; }
};

/// 1 for every state reachable from @p from (including itself) under some policy.
std::vector<std::uint8_t> reachable_states(const ExplicitMdp& m, StateId from);

/// SCCs of the graph with an edge s -> t for every transition of every choice of s.
/// @param choice_enabled  optional, one flag per global choice; disabled choices contribute no edges
/// @param no_successors   optional, one flag per state; flagged states get no outgoing edges
/// Iterative Tarjan, O(states + transitions) time and memory.
SccDecomposition strongly_connected_components(const ExplicitMdp& m,
                                               const std::vector<std::uint8_t>* choice_enabled = nullptr,
                                               const std::vector<std::uint8_t>* no_successors = nullptr);

/// 1 for every state from which the goal is unreachable under every policy (max goal
/// probability 0). Goal states are 0; non-goal states without choices are 1.
std::vector<std::uint8_t> prob0_max(const ExplicitMdp& m);

/// prob0_max from the model's SCCs, @p scc = strongly_connected_components(m) (no choice mask,
/// no state cut off: goal states have no choices anyway): one pass over the transitions in
/// component order, without the reverse graph, for callers that need the SCCs as well.
/// Throws std::invalid_argument when @p scc does not cover the states of @p m.
std::vector<std::uint8_t> prob0_max(const ExplicitMdp& m, const SccDecomposition& scc);

/// 1 for every state from which some policy reaches the goal with probability 1 (Prob1E, the
/// nested fixpoint of de Alfaro). O(states * (states + transitions)) in the worst case.
std::vector<std::uint8_t> prob1_max(const ExplicitMdp& m);

/// 1 for every state from which every policy reaches the goal with probability 1 (Prob1A:
/// no policy can avoid the goal with positive probability).
std::vector<std::uint8_t> prob1_min(const ExplicitMdp& m);

}  // namespace riskplan::mdp
