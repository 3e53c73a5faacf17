#pragma once
/// @file
/// Heuristics for ground PPDDL models, computed on the delete relaxation of the all-outcome
/// determinization.
///
/// Relaxation: every ground action becomes one relaxed action whose cost is the minimum cost
/// over its outcomes and whose (conditional) add effects are the union of the add effects of
/// all its outcomes; each add effect is conditioned on the `when` conditions on its path (an
/// (action, outcome, condition) triple becomes a relaxed unit whose preconditions are the
/// action's preconditions plus its effect conditions, all units of one action sharing the
/// action's cost). Negative literals are dropped; disjunctive conditions are split into their
/// disjuncts (at most 64 per condition, beyond that the condition is dropped, which only
/// relaxes further). Every plan of the determinization is a relaxed plan of no smaller cost,
/// and every run that reaches the goal is a plan of the determinization, so h_max and LM-cut
/// are lower bounds on the optimal expected cost to the goal (admissible).
///
/// - Zero: 0 everywhere.
/// - HMax: h_max (Bonet & Geffner 2001). Admissible, weak with many independent goals.
/// - LmCut: LM-cut (Helmert & Domshlak 2009), costs of the units of one action reduced together
///   (each landmark is a set of actions). Admissible, dominates h_max.
/// - HAdd: h_add. NOT admissible (counts shared subgoals repeatedly).
/// - FF: cost of the relaxed plan extracted from h_add best supporters (Hoffmann & Nebel 2001),
///   each action counted once. NOT admissible.
///
/// A state from which the relaxation cannot reach the goal gets +infinity: it is a dead end;
/// callers map it to their dead-end penalty. HMax and LmCut throw std::invalid_argument when
/// the model may have negative costs (rewards); HAdd and FF then use max(cost, 0).

#include <string>

namespace riskplan::ppddl {

enum class HeuristicKind { Zero, HMax, LmCut, HAdd, FF };

/// "zero", "hmax", "lmcut", "hadd", "ff".
std::string to_string(HeuristicKind kind);
/// Inverse of to_string (case-insensitive, also accepts "h_max", "lm-cut", "h_add");
/// std::invalid_argument for anything else.
HeuristicKind heuristic_kind_from_string(const std::string& name);
/// True for Zero, HMax and LmCut.
bool is_admissible(HeuristicKind kind);

}  // namespace riskplan::ppddl
