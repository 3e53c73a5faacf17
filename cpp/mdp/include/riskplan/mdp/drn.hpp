#pragma once
/// @file
/// Export to Storm's explicit DRN format, for cross-checking with the model checker.

#include <ostream>

#include "riskplan/mdp/explicit_mdp.hpp"

namespace riskplan::mdp {

struct DrnOptions {
  /// Replace the choices of every state with maximal goal probability 0 by one choice of cost
  /// dead_end_penalty to a goal state, so that Storm's `Rmin=? [F "goal"]` equals the
  /// Penalty-mode expected cost of solve(). When false, such states keep their choices (dead ends
  /// get a zero-cost self-loop, as Storm needs a choice in every state).
  bool dead_ends_to_goal_with_penalty = true;
  double dead_end_penalty = 1000;
};

/// Writes @p m as a DRN file: `@type: MDP`, one reward model "cost" holding the expected cost
/// sum_s' P c of each choice, labels `init`, `goal` and `deadend` (max goal probability 0),
/// goal states as zero-cost self-loops, probabilities with %.17g. A goal state is appended when
/// dead ends must be redirected and the model has none. O(states + transitions).
void write_drn(const ExplicitMdp& m, std::ostream& os, const DrnOptions& opt = {});

}  // namespace riskplan::mdp
