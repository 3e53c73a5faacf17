#pragma once
// The delete relaxation of a ground model (RelaxedTask, relaxed_task.cpp), which the heuristics
// (heuristics.cpp) evaluate.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "ground_internal.hpp"
#include "riskplan/ppddl/ground.hpp"

namespace riskplan::ppddl {

namespace detail {
constexpr double kInf = std::numeric_limits<double>::infinity();
/// A disjunction of conjunctions of facts.
using Dnf = std::vector<std::vector<std::uint32_t>>;
}  // namespace detail

/// The relaxed task: facts are the state atoms plus an always-true fact and a goal fact.
class RelaxedTask {
 public:
  struct Unit {
    std::uint32_t pre_begin, pre_count, add_begin, add_count, owner;
  };
  /// Static probability of the outcomes of each action that change no atom in any state
  /// (statically empty effects), and the self-loop-aware relaxed cost min_cost / (1 - q).
  std::vector<double> noop_probability;
  std::vector<double> min_cost;  // per action: the cheapest outcome's cost
  std::size_t num_facts = 0;
  std::uint32_t true_fact = 0, goal_fact = 0;
  std::vector<Unit> units;
  std::vector<std::uint32_t> pre, add;
  std::vector<double> owner_cost;  // min outcome cost per action, then the goal units (0), then the shared-precondition units (0)
  std::vector<std::uint32_t> pre_of_begin, pre_of;  // fact -> units having it as precondition
  std::vector<std::uint32_t> units_of_begin, units_of;  // owner -> its units
  std::vector<std::uint32_t> add_of_begin, add_of;  // fact -> units adding it
  /// fact -> units that need it FALSE; only for atoms that no action ever deletes, so a unit
  /// listed here is inapplicable in every state reachable from a state where the fact is true.
  std::vector<std::uint32_t> neg_of_begin, neg_of;
  std::vector<char> never_deleted;  // per atom
  bool negative = false;
  std::size_t num_atoms = 0;  // facts [0, num_atoms) are the state's atoms
  /// Owner of the units that make shared-precondition facts (see share_preconditions): costs 0
  /// under every criterion, and is no action. kNoOwner when there are none.
  static constexpr std::uint32_t kNoOwner = ~std::uint32_t{0};
  std::uint32_t shared_owner = kNoOwner;
  std::uint32_t goal_owner = 0;  ///< owner of the goal units (cost 0, no action)

  /// Relaxed action costs for the exponential-utility criterion with risk parameter @p gamma
  /// (owner_cost itself for gamma = 1), in cost units: W(s) / lambda >= relaxed cost to go.
  /// For an action of cheapest outcome cost c whose outcomes of mass q change nothing, every
  /// log-utility value satisfies e^W(s) >= q e^{lambda c} e^W(s) + (1 - q) e^{lambda c + W(t)}
  /// for the best other outcome t, so W(s) >= W(t) + lambda c + log((1 - q) / (1 - q
  /// e^{lambda c})): the macro action costs c + log((1 - q) / (1 - q e^{lambda c})) / lambda
  /// (>= c / (1 - q), its expected-cost counterpart), and is unusable when q e^{lambda c} >= 1.
  /// Costs are capped at kCostCap so that the cost partitionings stay finite.
  std::vector<double> costs_for(double gamma) const;
  static constexpr double kCostCap = 1e12;

  /// With @p likely_ratio > 0, the relaxation of the likely-outcome determinization: each
  /// probabilistic effect keeps only its branches whose probability is at least likely_ratio
  /// times its most likely branch's (the implicit no-change branch included where the node is
  /// not the action's whole effect; GroundModel::replan_heuristic(ratio)).
  explicit RelaxedTask(const GroundModel::Impl& m, double likely_ratio = 0.0);

 private:
  using Dnf = detail::Dnf;
  const GroundModel::Impl& m_;
  double likely_ratio_ = 0.0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> neg_lits_;  // (fact, unit) while building
  std::vector<std::uint32_t> adds_scratch_;

  bool leaf_empty(const detail::ENode& e) const;

  void mark_deletes(std::uint32_t node);

  /// Probability that the effect changes no atom whatever the state (a lower bound on the
  /// probability of a no-op outcome; independent conjuncts multiply).
  double noop(std::uint32_t node) const;

  void add_unit(const std::vector<std::uint32_t>& p, const std::vector<std::uint32_t>& adds, std::uint32_t owner);

  /// Atoms that are preconditions of exactly the same units (two or more atoms, in two or more
  /// units; typically a universally quantified precondition such as zenotravel's "no person is
  /// boarding", twenty atoms in each of 10,752 flight units) become one fact, made by a unit of
  /// cost 0 that needs them all: each unit then counts one precondition instead of the group.
  /// h_max and h_add values are unchanged (the shared fact's cost is the max, resp. the sum, of
  /// the group's), a relaxed plan through the new unit uses the same actions, and an LM-cut cut
  /// never holds the zero-cost unit (its precondition of maximal cost lies in the goal zone
  /// whenever its fact does), so LM-cut stays a cost partitioning of the same actions. The
  /// evaluation's work on the group drops from (atoms x units) to (atoms + units).
  void share_preconditions();

  void index(std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& list, bool of_pre);

  Dnf formula_dnf(std::uint32_t node) const;

  Dnf cond_dnf(const detail::Cond& c) const;

  /// The units of effect @p node under the condition @p ctx. @p root: the node is the action's
  /// whole effect (its root, or the body of a root `when`).
  void effects(std::uint32_t node, const Dnf& ctx, std::uint32_t owner, bool root = false);
};

}  // namespace riskplan::ppddl
