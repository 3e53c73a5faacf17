#pragma once
// The evaluator of the heuristics on the delete relaxation (Evaluator: h_max, h_add and FF in
// relaxed_eval.inc, LM-cut in lmcut.inc) and LM-cut's landmark pool.
// Included by heuristics.cpp and its parts only: everything here has internal linkage (see
// heuristics.cpp).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <queue>
#include <utility>
#include <vector>

#include "relaxed_task.hpp"
#include "riskplan/ppddl/heuristics.hpp"

namespace riskplan::ppddl {

namespace detail {
namespace {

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

}  // namespace
}  // namespace detail

}  // namespace riskplan::ppddl
