#pragma once
// Internal to the mdp sources (not installed): determinization replanning, the base policy of
// estimated anytime stops (SearchOptions::replan) and of estimate_by_replanning().

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <unordered_set>
#include <vector>

#include "search_core.hpp"

namespace riskplan::mdp::search_impl {

/// Determinization replanning (SearchOptions::replan): a greedy best-first search on a
/// determinization from the current state finds a plan, the run follows it and plans again
/// where an outcome is not the planned one. The search tries the likely-outcome determinization
/// first (SearchOptions::replan_likely_ratio; guided by replan_likely_heuristic) and the
/// all-outcome one where that finds no plan. The plan from a state is a function of
/// that state alone (ties in the open list go to the earlier generated node, successors are
/// generated in the model's action and outcome order), cached per state, so the runs are
/// independent draws of one fixed (plan-following, history-dependent) policy whatever order
/// they run in (a PreferredHeuristic's preferred actions, which fill a second open list, are a
/// function of the state too). Where a search gives up (replan_expansion_limit) the run takes
/// the greedy incumbent's action; where it proves that no outcome sequence reaches the goal,
/// the run ends there as in a dead end.
struct Replanner {
  Search& S;
  ImplicitModel& model;
  std::size_t limit;
  /// A heuristic guiding plan searches, with its per-state values (NaN until computed) and, when
  /// it names them (PreferredHeuristic), its preferred actions.
  struct Guide {
    const Heuristic* h = nullptr;
    PreferredActionsHeuristic* pref = nullptr;
    std::vector<double> hval;
    explicit Guide(const Heuristic& heur) : h(&heur) {
      if (const auto* p = heur.target<PreferredHeuristic>()) pref = p->impl.get();
    }
  };
  Guide all;  ///< the all-outcome phase's guide; dead() reads it
  /// The likely-outcome phase: its outcome ratio (0: no such phase) and guide (&all when it is
  /// the same heuristic, so the values are shared).
  double likely_ratio = 0;
  Guide likely_own;
  Guide* likely = nullptr;
  std::size_t fallbacks = 0;  // plan searches whose likely-outcome phase found no plan
  /// One state per orbit in a plan search (ImplicitModel::canonical_key;
  /// SearchOptions::replan_symmetry), and the successors left out as symmetric to one seen.
  bool symmetry = true;
  std::size_t symmetric_skips = 0;
  std::unordered_set<std::string> orbits;
  std::vector<std::uint64_t> keybuf;
  /// Whether a state symmetric to @p x was seen in this search (records x's orbit otherwise).
  bool orbit_seen(StateId x) {
    if (!symmetry || !model.canonical_key(x, keybuf)) return false;
    return !orbits.emplace(reinterpret_cast<const char*>(keybuf.data()), keybuf.size() * sizeof(std::uint64_t)).second;
  }
  static constexpr std::int32_t kUnknown = -1, kNoPlan = -2, kGaveUp = -3, kTimedOut = -4;
  struct Step {
    StateId s;
    std::uint32_t action;
    StateId next;  ///< the planned outcome
  };
  std::vector<std::vector<Step>> plans;
  std::vector<std::int32_t> plan_of;  // per model state: index into plans, or kUnknown / kNoPlan / kGaveUp
  // Per model state: where it first occurs as a step of a plan found (plan index, step), or
  // (-1, 0). A run that leaves its plan for a state some plan passes through (an outcome that
  // changed nothing, a retry, a detour back onto a known path) follows that plan's rest, which
  // reaches the goal in the determinization, instead of searching again (as FF-Replan does).
  struct Where {
    std::int32_t plan = -1;
    std::uint32_t step = 0;
  };
  std::vector<Where> where;
  std::size_t plan_resumes = 0;  // off-plan steps that continued on a known plan
  std::size_t joins = 0;         // plan searches that ended on a state of a plan found before
  bool on_a_plan(StateId s) const { return s < where.size() && where[s].plan >= 0; }
  std::size_t searches = 0, failed = 0, expansions = 0;
  // A plan search during the runs still going at walk_until (when walk_timed) ends the run
  // (IncumbentTimeUp), uncached.
  bool walk_timed = false;
  std::chrono::steady_clock::time_point walk_until{};
  // The current run: following plans[cur] at step idx (cur < 0: none).
  std::int32_t cur = -1;
  std::size_t idx = 0;
  std::vector<Outcome> buf, succ;  // succ: the plan search's
  // Search scratch.
  std::vector<std::uint32_t> stamp;
  std::uint32_t epoch = 0;

  // The preferred actions of the state hv_preferred() was last called on.
  std::vector<std::uint32_t> prefbuf;

  /// @p h guides the all-outcome phase; the rest comes from @p so: replan_expansion_limit,
  /// replan_symmetry and, with replan_likely_ratio > 0, a likely-outcome phase first, guided by
  /// replan_likely_heuristic (null: h).
  Replanner(Search& s, const Heuristic& h, const SearchOptions& so)
      : S(s),
        model(s.model),
        limit(so.replan_expansion_limit),
        all(h),
        likely_ratio(so.replan_likely_ratio),
        likely_own(so.replan_likely_heuristic ? *so.replan_likely_heuristic : h),
        symmetry(so.replan_symmetry) {
    const Heuristic* hl = so.replan_likely_heuristic;
    if (likely_ratio > 0) likely = hl && hl != &h ? &likely_own : &all;
  }

  /// hv(g, s), and the preferred actions of s in prefbuf (g.pref must be set).
  double hv_preferred(Guide& g, StateId s) {
    S.check_incumbent_time();
    prefbuf.clear();
    const double v = model.is_goal(s) ? 0.0 : g.pref->value(s, prefbuf);
    if (s >= g.hval.size()) g.hval.resize(static_cast<std::size_t>(s) + 1, std::numeric_limits<double>::quiet_NaN());
    g.hval[s] = std::isnan(v) ? kInf : v;
    return g.hval[s];
  }

  double hv(Guide& g, StateId s) {
    if (s >= g.hval.size()) g.hval.resize(static_cast<std::size_t>(s) + 1, std::numeric_limits<double>::quiet_NaN());
    if (std::isnan(g.hval[s])) {
      S.check_incumbent_time();
      const double v = model.is_goal(s) ? 0.0 : (*g.h)(s);
      g.hval[s] = std::isnan(v) ? kInf : v;
    }
    return g.hval[s];
  }

  bool dead(StateId s) { return S.known_dead(s) || model.num_actions(s) == 0 || hv(all, s) == kInf; }

  void begin() { cur = -1; }

  int end_at(StateId s) {
    if (model.is_goal(s)) return 1;
    return dead(s) ? 2 : 0;
  }

  bool seen(StateId s) {
    if (s >= stamp.size()) stamp.resize(static_cast<std::size_t>(s) + 1, 0);
    if (stamp[s] == epoch) return true;
    stamp[s] = epoch;
    return false;
  }

  /// The plan from @p s (index into plans), kNoPlan or kGaveUp; searched on the first call:
  /// first on the likely-outcome determinization (when likely_ratio > 0), then, where that finds
  /// no plan (none exists there, or it gave up), on the all-outcome one. With @p use_deadline, a
  /// search still running at @p until returns kTimedOut and is not cached.
  std::int32_t plan_from(StateId s, bool use_deadline = false, std::chrono::steady_clock::time_point until = {});

  /// One plan search from @p s guided by @p guide: on the determinization whose actions are the
  /// outcomes of each action that change the state with probability at least @p ratio times the
  /// most likely of them (0: every outcome). It ends at a goal or at a state some plan found
  /// before passes through, whose rest it then follows (plan repair: after an unexpected outcome
  /// a few steps usually lead back onto the plan). The plan found is registered (plans, where);
  /// returns its index, kNoPlan, kGaveUp or kTimedOut.
  std::int32_t search(StateId s, Guide& guide, double ratio, bool use_deadline, std::chrono::steady_clock::time_point until);

  /// One step of a run from @p s with the draw @p u (simulate()): follows the current plan, or a
  /// plan some search found through s, or plans again; false when s is a dead end.
  bool step(StateId s, double u, double& cost, StateId& next);
};

/// The replanner's counts in @p est (RolloutEstimate::replans and the figures beside it).
void put_replan_figures(const Replanner& R, RolloutEstimate& est);

/// "; N replanning searches (...), M expansions" for a result's message.
void describe_replans(std::ostream& m, const RolloutEstimate& e);

/// The replanner's nominal execution as the result's chain: its plan from @p s0 along the
/// planned outcomes (planning again where a plan ends off the goal), a policy on those states
/// only (the other states of the chain appear without a choice: undetermined_chain_states).
void replan_nominal_chain(Search& S, Replanner& R, StateId s0, bool timed, std::chrono::steady_clock::time_point until,
                          SearchResult& out);

}  // namespace riskplan::mdp::search_impl
