#pragma once
// The delete relaxation of a ground model (RelaxedTask: relaxed_task.cpp) and the evaluator of
// the heuristics on it (Evaluator: h_max, h_add and FF in relaxed_eval.cpp, LM-cut in
// lmcut.cpp); heuristics.cpp wraps them in the per-state caches the searches use.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <utility>
#include <vector>

#include "ground_internal.hpp"
#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/heuristics.hpp"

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

namespace detail {

/// Disjunctive action landmarks found by LM-cut, each with the cost LM-cut's cost partitioning
/// gave it; shared by the states whose landmark sets contain them (immutable once added).
struct LandmarkPool {
  std::vector<double> cost;
  std::vector<std::uint32_t> begin{0};  // owners of landmark i: owners[begin[i], begin[i + 1])
  std::vector<std::uint32_t> owners;    // sorted within each landmark
  std::uint32_t add(double m, const std::vector<std::uint32_t>& sorted_owners) {
    cost.push_back(m);
    owners.insert(owners.end(), sorted_owners.begin(), sorted_owners.end());
    begin.push_back(static_cast<std::uint32_t>(owners.size()));
    return static_cast<std::uint32_t>(cost.size() - 1);
  }
  bool contains(std::uint32_t id, std::uint32_t owner) const {
    return std::binary_search(owners.begin() + begin[id], owners.begin() + begin[id + 1], owner);
  }
  std::size_t entries() const { return owners.size() + 2 * cost.size(); }
};

/// One heuristic evaluator with its scratch buffers.
class Evaluator {
 public:
  /// With @p unit_costs (HAdd and FF only) every action costs 1: the relaxed plan's length.
  Evaluator(std::shared_ptr<const RelaxedTask> task, GroundModel::Impl& model, HeuristicKind kind, double gamma,
            bool unit_costs = false);

  /// Of the last LM-cut evaluation: total cost of its landmarks that contain action @p owner.
  double landmark_cost_of(std::uint32_t owner) const { return lm_sum_[owner]; }
  HeuristicKind kind() const { return kind_; }

  double operator()(mdp::StateId s);

  /// FF on @p s (kind FF), and in @p preferred the indices (ascending) of the applicable actions
  /// of s that its relaxed plan uses (helpful actions); empty for goals and relaxed dead ends.
  double ff_with_preferred(mdp::StateId s, std::vector<std::uint32_t>& preferred);

  /// LM-cut on @p s starting from the landmarks @p seed[0, n) of @p pool, which must be
  /// landmarks of s whose costs form a cost partitioning (e.g. those of a predecessor that do
  /// not contain the action leading to s): the residual costs go to a fresh LM-cut, whose
  /// landmarks are added to the pool. The ids of all landmarks used (seeds first) are appended
  /// to @p ids when given. A sum of a cost partitioning, so admissible; a goal state gets 0.
  double lmcut_from(mdp::StateId s, const std::uint32_t* seed, std::size_t n, LandmarkPool& pool,
                    std::vector<std::uint32_t>* ids);

 private:
  std::shared_ptr<const RelaxedTask> t_;
  GroundModel::Impl& m_;
  HeuristicKind kind_;
  std::vector<double> base_cost_, cost_, unit_val_, rc_;
  std::vector<std::uint32_t> remaining_, pcf_, best_, init_, stack_, cut_;
  std::vector<char> zone_, before_, owner_mark_;
  std::vector<double> lm_sum_;  // LM-cut: total cost of the landmarks containing each action
  std::vector<std::uint32_t> lm_touched_;
  std::vector<std::uint32_t> zc_stamp_, zc_remaining_;  // zero_cost_reaches_goal()
  std::vector<std::uint32_t> zone_list_, chain_;         // LM-cut: zone facts, a best-achiever chain
  std::vector<char> reach_;                              // LM-cut: shown reachable avoiding the zone
  std::uint32_t zc_epoch_ = 0;
  static constexpr std::uint32_t kDisabled = 0x40000000u;  // never counts down to 0
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue_;

  // h_max (additive == false) or h_add over the given action costs; fills cost_, pcf_ (the
  // precondition that made each unit applicable last, i.e. one of maximal cost, for h_max) and
  // best_ (cheapest achiever of each fact). Returns the cost of the goal fact.
  double propagate(const std::vector<double>& owner_cost, bool additive);

  double ff();

  void load(mdp::StateId s) {
    const std::uint64_t* w = m_.state(s);
    init_.clear();
    init_.push_back(t_->true_fact);
    for (std::uint32_t b = 0; b < t_->num_atoms; ++b)
      if ((w[b / 64] >> (b % 64)) & 1u) init_.push_back(b);
  }

  // Between LM-cut calls rc_ equals base_cost_ except at the owners charged (lm_touched_: every
  // owner whose rc_ a call lowers is charged, so it is listed there): restoring those is the
  // same as copying base_cost_ (thousands of owners) and much cheaper.
  void reset_charges();

  void charge(std::uint32_t o, double m);

  double lmcut(const std::uint32_t* seed, std::size_t n_seed, LandmarkPool* pool, std::vector<std::uint32_t>* ids);

  // Fills cut_ with the owners of the LM-cut cut (units adding a zone fact whose pcf is reachable
  // from the state avoiding the zone), deciding reachability by best-achiever chains; returns
  // false (cut_ unspecified) when some chain meets the zone, so that the caller must search.
  bool cut_by_chains();

  // Whether the goal fact is reachable from the loaded state through units whose owner's residual
  // cost rc_ is exactly 0, i.e. whether h_max under rc_ is 0 (then propagate(rc_) returns 0).
  bool zero_cost_reaches_goal();

  // After the costs of the owners in cut_ went down: lowers the h_max values that depend on
  // them (a Dijkstra pass over decreases only). Reachability does not change; a unit's value
  // is the max over its preconditions, so only units whose pcf fact went down are recomputed.
  void decrease_hmax();

  // Continues the h_max propagation of the last propagate(rc_, false) call past the goal.
  void finish_hmax();
};

}  // namespace detail

}  // namespace riskplan::ppddl
