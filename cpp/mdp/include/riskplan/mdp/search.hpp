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
///
/// Anytime results (SearchOptions::anytime): a search stopped by time_limit_s or expansion_limit
/// returns its incumbent, the greedy policy on the envelope's current (lower-bound) values, with
/// what is known about it, kept apart in the result (SearchResult::status):
/// - the lower bound at the initial state (sound, as for SearchBudgetExceeded);
/// - the incumbent outside the envelope acts greedily on a one-step lookahead (the state is
///   expanded on the fly and each successor valued by the larger of its value at the stop and its
///   heuristic; the choice is memoized, as an online planner would), so it is one fixed
///   stationary policy whatever order its states are visited in;
/// - Bounded: when the incumbent's reachable closure is decided (inside the envelope at the stop,
///   or completed by the lookahead within SearchOptions::completion_limit states), every state of
///   it from which the incumbent cannot reach the goal is proven dead (so it is proper in
///   solve()'s sense) and its value is finite, the incumbent is evaluated exactly (policy_chain +
///   evaluate_policy): a sound upper bound and exact figures. An upper bound within
///   SolveOptions::epsilon of the lower bound makes the result Solved (certified at the stop);
/// - Estimated: otherwise (its closure is too large or infinite, or it loops without reaching
///   the goal) the upper bound is unknown (+inf) and the figures are NaN;
/// - SearchResult::estimate (when SearchOptions::rollouts > 0, for every anytime stop, Bounded
///   ones too): seeded Monte Carlo runs of the incumbent with confidence intervals;
/// - Estimated stops may instead estimate a determinization-replanning policy (SearchOptions::
///   replan) where the greedy incumbent's nominal path does not reach the goal (on lower-bound
///   values it often loops on plateaus). The status stays
///   Estimated; the chain then holds the replanner's nominal execution (its plan from the
///   initial state along the planned outcomes), the states off it without a choice.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/model.hpp"
#include "riskplan/mdp/solve.hpp"
#include "riskplan/mdp/stop.hpp"

namespace riskplan::mdp {

enum class SearchAlgorithm { ILao, Lrtdp };

/// What a running search is doing when it reports (SearchProgress::phase).
enum class SearchPhase {
  Search,      ///< growing and verifying the envelope
  /// After an anytime stop: bounding the optimum and completing the incumbent's closure by the
  /// lookahead (its policy decided state by state), then checking the closure for dead ends.
  Completion,
  /// After an anytime stop, and in estimate_by_replanning: choosing the runs' policy and the
  /// Monte Carlo runs (SearchOptions::rollouts).
  Rollouts,
};

/// Figures of a running search, passed to SearchOptions::progress.
struct SearchProgress {
  SearchPhase phase = SearchPhase::Search;
  double elapsed_s = 0;  ///< wall-clock seconds since the search started
  std::size_t states_expanded = 0, states_generated = 0;
  /// The search's current value at the initial state (objective units, as
  /// SearchResult::lower_bound); it rises as the search goes on. A sound lower bound on the
  /// optimum except where expanded states valued above the dead-end penalty are dead ends the
  /// search has not recognised yet (it would count steps inside a dead region on top of D): the
  /// result's lower_bound, and SearchBudgetExceeded's, cap such values at D and always hold.
  double lower_bound = 0;
  /// States the lookahead has expanded since the stop (0 in the Search phase).
  std::size_t lookahead_expansions = 0;
  /// Rollouts phase: runs finished so far, of runs_requested (SearchOptions::rollouts).
  std::size_t runs_done = 0, runs_requested = 0;
};

struct SearchOptions {
  SearchAlgorithm algorithm = SearchAlgorithm::ILao;
  std::size_t state_limit = 5'000'000;  ///< maximum number of expanded states (StateLimitExceeded beyond)
  /// LRTDP outcome sampling, and the anytime rollouts (run i draws from its own SplitMix64 stream
  /// derived from (seed, i): the same seed gives the same estimate on every platform, and the
  /// first n runs of a larger rollout count are the same n runs).
  std::uint64_t seed = 0;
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
  /// A deterministic budget: the search stops when it is about to expand one state more than
  /// this (0: none), exactly as at time_limit_s (SearchBudgetExceeded, or the incumbent with
  /// anytime). Unlike state_limit (StateLimitExceeded: the search is exhausted, the planner may
  /// fall back to the explicit model) it is a planning budget.
  std::size_t expansion_limit = 0;
  /// At time_limit_s or expansion_limit: false throws SearchBudgetExceeded (the lower bound only);
  /// true returns the incumbent (SearchResult::status Bounded, Estimated or Unevaluated; see the
  /// file comment).
  bool anytime = false;
  /// Anytime stops: Monte Carlo runs of the incumbent from the initial state (0: none).
  std::size_t rollouts = 1000;
  /// Steps of one run; a run that has not ended by then is truncated (it counts as not reaching
  /// the goal, and as entering a dead end there: cost so far + D). Must be > 0 when rollouts > 0.
  std::size_t rollout_horizon = 1000;
  /// Anytime stops: at most this many states the lookahead may decide to complete the
  /// incumbent's closure for an exact evaluation (0: only a closure inside the envelope is
  /// evaluated exactly).
  std::size_t completion_limit = 20'000;
  /// Wall-clock budget (s) of what follows a stop (0: none): the closure completion (at most a
  /// quarter of it), its dead-end checks, the rollouts and the nominal-path lookahead, checked
  /// before every heuristic evaluation and expansion, as is the share of each stage (the
  /// completion's quarter, and the replanner's shares, see replan), so that one lookahead
  /// decision, which evaluates the heuristic on every successor, cannot overrun a share. When it
  /// is hit, the closure counts as not completed and the estimate uses the runs completed (a
  /// prefix of the fixed-seed runs; the estimate and the message say how many), so the result
  /// becomes machine-dependent.
  double incumbent_time_limit_s = 0.0;
  /// Optional, indexed by model StateId: a sound lower bound on the criterion (cost units, as the
  /// heuristic) at this gamma, NaN where none (states past the end have none). A generated state
  /// starts from the larger of it and the heuristic (the heuristic is still evaluated: skipping
  /// it made the paper's 50states sweep slower, as the gamma-specific heuristic is often the
  /// tighter bound at the smaller gamma). Sweeps pass the SearchResult::lower_values of the
  /// searches at larger gammas: the certainty equivalent does not decrease as gamma does, so a
  /// lower bound at gamma' >= gamma is one at gamma. Not owned.
  const std::vector<double>* lower_floor = nullptr;
  /// Anytime stops whose incumbent is not bounded, with rollouts > 0: a second base policy may be
  /// estimated instead, determinization replanning (FF-Replan style): from the current state, a
  /// greedy best-first search on a determinization (outcomes of actions as deterministic
  /// actions: the likely ones first, see replan_likely_ratio, then all of them; guided by
  /// replan_heuristic) finds a plan; the run follows it and plans again from the state an
  /// outcome leads to when it is not the planned one. The choice
  /// uses no random draws (so the estimate's runs play no part in it): the replanner is taken
  /// when the greedy incumbent's nominal path (most likely outcomes) does not reach the goal and
  /// the replanner finds a plan from the initial state (with SearchOptions::incumbent_time_limit_s:
  /// the nominal path gets a quarter of what is left of it, the plan search half of the rest, the
  /// replanner's runs half of what is left then; when none of them finishes in it, the greedy
  /// incumbent's runs get the rest).
  bool replan = true;
  /// Heuristic (cost units, need not be admissible; +infinity: no goal reachable, the run ends
  /// there as in a dead end) that guides the replanner; null: the search's heuristic. Not owned.
  /// A PreferredHeuristic's preferred actions get a second open list (see
  /// PreferredActionsHeuristic).
  const Heuristic* replan_heuristic = nullptr;
  /// States one replanning search may evaluate (its start and each new successor of a (state,
  /// action) pair it takes from its open lists; a state the heuristic does not find dead then
  /// opens its pairs) before it gives up (the run then takes the greedy incumbent's action
  /// there). Must be > 0 when replan is set.
  std::size_t replan_expansion_limit = 5'000;
  /// In [0, 1]. Each replanning search first searches the likely-outcome determinization: of the
  /// outcomes of an action that change the state, those whose probability is at least this times
  /// the most likely one's; only where that finds no plan (none exists, or it gave up), the
  /// all-outcome determinization. 0: all outcomes at once. Why: the all-outcome plans count on
  /// whatever outcome is shortest; on ippc2008 boxworld they drive trucks to the wrong city on
  /// purpose (a 1-in-15 outcome), 9 of the 34 steps of the first plan of p04, so a run spent
  /// 437 steps on average, against 38 with the likely outcomes first (p14: 3,090 against 118).
  /// Outcomes that change nothing (a retry) do not count, so a retry whose success is rare
  /// (zenotravel's flights) is still planned with.
  double replan_likely_ratio = 0.5;
  /// The guide of the likely-outcome phase (same contract as replan_heuristic; ideally a
  /// relaxation of that determinization, e.g. ppddl::GroundModel::replan_heuristic(ratio));
  /// null: replan_heuristic. Not owned.
  const Heuristic* replan_likely_heuristic = nullptr;
  /// A replanning search keeps one state of each orbit (ImplicitModel::canonical_key: states
  /// that a renaming of interchangeable objects maps onto each other have the same
  /// continuations, so a plan exists from one exactly when from the other); the plan is still
  /// made of the model's own states and actions.
  bool replan_symmetry = true;
  /// Called from the searching thread about every progress_interval_s of wall-clock time while
  /// the search grows and verifies its envelope, and after an anytime stop while the lookahead
  /// completes the incumbent's closure and the rollouts run (SearchProgress::phase; never for a
  /// search that ends sooner); null: never. It changes nothing in the search. An exception it
  /// throws aborts the search and propagates out of search() and estimate_by_replanning() (from
  /// Python: a KeyboardInterrupt raised in the callback stops a long search or its runs).
  std::function<void(const SearchProgress&)> progress;
  double progress_interval_s = 1.0;  ///< must be > 0 when progress is set
  /// Seconds of time_limit_s already spent before search() was called (>= 0): a caller's setup,
  /// such as the Planner building the heuristic (3 s on ippc2008 rectangle-tireworld p15), so
  /// that the limit covers the whole solve. Progress reports count from that earlier start.
  double time_spent_s = 0.0;
  /// Throws std::invalid_argument naming the field (epsilon, state_limit, time_limit_s, time_spent_s,
  /// rollout_horizon, incumbent_time_limit_s, replan_expansion_limit, replan_likely_ratio,
  /// progress_interval_s).
  void validate() const;
};

/// How far a SearchResult is established.
enum class SearchStatus {
  /// The search completed: the policy is optimal within the reported bracket (certified).
  Solved,
  /// Stopped at a budget; the incumbent's closure is decided (in the envelope, or completed by
  /// the lookahead) and was evaluated exactly: upper_bound is sound and finite, the policy
  /// figures are exact (gap = upper - lower).
  Bounded,
  /// Stopped at a budget; the incumbent's closure is not decided (or it loops without reaching
  /// the goal, or its exact value is infinite): upper_bound = +inf (unknown), the policy figures
  /// are NaN, and SearchResult::estimate holds Monte Carlo estimates of them.
  Estimated,
  /// Stopped at a budget, not Bounded, and no rollouts were asked for (or none finished within
  /// incumbent_time_limit_s): only the lower bound.
  Unevaluated,
};

/// "solved", "bounded", "estimated", "unevaluated".
std::string to_string(SearchStatus status);

/// A two-sided confidence interval; NaN when undefined (no runs), infinite ends when unbounded.
struct ConfidenceInterval {
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
};

/// Monte Carlo estimate of the incumbent policy of an anytime stop (SearchOptions::rollouts runs
/// of the model from the initial state, same dead-end semantics as evaluate_policy: entering a
/// dead end, i.e. a state without actions, one the search proved dead, or one whose heuristic is
/// +infinity, costs D and ends the run). Intervals are at `confidence`: Wilson score interval for
/// the goal probability, Student's t interval (sample standard deviation, runs - 1 degrees of
/// freedom) for the expected cost, and for gamma < 1 the t interval of the mean of e^(lambda C)
/// mapped through ln(.)/lambda. (Before 2026-12-22 the mean's intervals used the normal quantile
/// 1.96 whatever the run count: with the 3 runs of a long schedule problem, 2.2 times too narrow.)
struct RolloutEstimate {
  std::size_t runs = 0;            ///< completed runs (0: no estimate)
  std::size_t requested = 0;       ///< SearchOptions::rollouts
  std::size_t horizon = 0;         ///< SearchOptions::rollout_horizon
  std::uint64_t seed = 0;          ///< SearchOptions::seed
  double confidence = 0.95;
  std::size_t goal_runs = 0, dead_end_runs = 0, truncated_runs = 0;
  std::size_t runs_leaving_envelope = 0;  ///< runs that visited a state not expanded when the search stopped
  std::size_t online_expansions = 0;      ///< states the lookahead expanded (rollouts and nominal path)
  /// The policy the runs follow: "greedy" (the incumbent: greedy on the envelope's values,
  /// one-step lookahead outside it) or "replan" (determinization replanning, see
  /// SearchOptions::replan; it takes the greedy action where a replanning search gives up).
  std::string policy = "greedy";
  /// Whether the greedy incumbent's nominal path reaches the goal (checked at Estimated stops
  /// with SearchOptions::replan; when it does not, the replanner is tried).
  bool greedy_nominal_reaches_goal = false;
  /// Replanning searches run (each from a distinct state; plans are cached per state), those
  /// that found no plan within SearchOptions::replan_expansion_limit, and their expansions.
  std::size_t replans = 0, replans_failed = 0, replan_expansions = 0;
  /// Steps at which a run was off its plan in a state some plan found earlier passes through, and
  /// followed the rest of that plan instead of searching again (an outcome that changed nothing,
  /// a retry, a detour back onto a known path).
  std::size_t replan_resumes = 0;
  /// Replanning searches that ended on a state of a plan found before (and follow its rest)
  /// rather than at a goal.
  std::size_t replan_joins = 0;
  /// Replanning searches whose likely-outcome phase (SearchOptions::replan_likely_ratio) found no
  /// plan, so that the all-outcome determinization was searched too.
  std::size_t replan_fallbacks = 0;
  /// Successors the replanning searches left out as symmetric to a state they had
  /// (SearchOptions::replan_symmetry).
  std::size_t replan_symmetric_skips = 0;
  bool time_limited = false;       ///< incumbent_time_limit_s stopped the runs early
  bool state_limited = false;      ///< state_limit stopped the on-the-fly expansion (runs so far kept)
  double goal_probability = std::numeric_limits<double>::quiet_NaN();
  ConfidenceInterval goal_probability_ci;
  double expected_cost = std::numeric_limits<double>::quiet_NaN();  ///< includes D for dead-end and truncated runs
  ConfidenceInterval expected_cost_ci;
  double cost_std = std::numeric_limits<double>::quiet_NaN();        ///< sample standard deviation of the run cost
  /// ln mean(e^(lambda C)) / lambda (the expected cost at gamma = 1).
  double certainty_equivalent = std::numeric_limits<double>::quiet_NaN();
  ConfidenceInterval certainty_equivalent_ci;
};

/// Thrown when a search without SearchOptions::anytime exceeds SearchOptions::time_limit_s or
/// expansion_limit. Carries what was established.
class SearchBudgetExceeded : public std::runtime_error {
 public:
  /// @p stopped_by: StopReason::TimeLimit (then @p limit_s is the limit and @p expansion_limit 0)
  /// or StopReason::ExpansionLimit (then @p limit_s is 0); std::invalid_argument otherwise.
  SearchBudgetExceeded(StopReason stopped_by, double limit_s, std::size_t expansion_limit, std::size_t expanded,
                       double lower_bound);
  StopReason stopped_by;            ///< the budget that stopped the search
  double limit_s;                   ///< when stopped by SearchOptions::time_limit_s, else 0
  std::size_t expansion_limit = 0;  ///< when stopped by SearchOptions::expansion_limit, else 0
  std::size_t states_expanded;
  double lower_bound;  ///< a lower bound on the optimum at the initial state (criterion units)
};

struct SearchResult {
  bool feasible = true;
  /// Solved for a completed search; see SearchStatus for the anytime stops.
  SearchStatus status = SearchStatus::Solved;
  /// The budget that stopped the search: None (completed), TimeLimit or ExpansionLimit (an
  /// anytime stop), or the budget that stopped the envelope verification of a search that
  /// completed otherwise (SolveOptions::max_sweeps or time_limit_s: status Bounded, or
  /// Unevaluated and not feasible when no finite-utility policy was found before it).
  StopReason stopped_by = StopReason::None;
  /// What holds: the solver's remarks for a completed search; for an anytime stop which budget
  /// stopped it and "certified at the stop", "bounded with gap g" or "not bounded", and
  /// "estimated by N rollouts ..." with the estimates.
  std::string message;
  /// Objective (expected cost or CE) at s0: lower_bound is a sound lower bound on the optimum;
  /// upper_bound the exact value of the returned policy (Solved, Bounded), +inf when unknown;
  /// value_at_initial = upper_bound.
  double value_at_initial = 0, lower_bound = 0, upper_bound = 0;
  /// Of the returned policy (exact, same dead-end semantics as solve()); NaN when not known
  /// exactly (Estimated, Unevaluated: see estimate).
  double goal_probability = 0, expected_cost = 0, cost_variance = 0, certainty_equivalent = 0;
  /// Anytime stops with SearchOptions::rollouts > 0: Monte Carlo figures of the returned policy
  /// (estimate.runs = 0: none).
  RolloutEstimate estimate;
  /// Chain states (non-goal, without a choice) where the incumbent's action was never determined
  /// (Estimated: states past the explored frontier); 0 when the chain is complete.
  std::size_t undetermined_chain_states = 0;
  /// States expanded by the search (after an anytime stop, the lookahead's expansions are in
  /// estimate.online_expansions, not here) and states generated (the lookahead's included).
  std::size_t states_expanded = 0, states_generated = 0;
  /// The policy's reachable Markov chain (policy_chain). Estimated / Unevaluated: over the states
  /// where the incumbent's action is known (the envelope and what the lookahead expanded); the
  /// others appear without a choice (undetermined_chain_states).
  ExplicitMdp chain;
  std::vector<StateId> chain_states;   ///< model StateId of each chain state
  std::vector<std::string> plan_labels_by_chain_state;  ///< action label per chain state ("" if none)
  std::vector<std::int32_t> policy_by_chain_state;      ///< model action index per chain state (-1 if none)
  std::uint64_t transition_updates = 0;
  /// A completed search's sound lower bounds on the optimum (cost units) at the envelope's
  /// states: (model StateId, bound). Empty after an anytime stop, or when a dead-end check ran
  /// out of its limit (the bounds then assume such states reach the goal).
  std::vector<std::pair<StateId, double>> lower_values;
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
  /// How many values it has computed so far, not counting those it took from a cache (a
  /// diagnostic of its cost).
  virtual std::size_t computed_values() const = 0;
};

/// Wraps a SuccessorBoundHeuristic as a Heuristic; search() recognises it (through
/// std::function::target) and then evaluates the heuristic lazily, only on states it is about to
/// expand, using the successor bounds of their parents until then, and evaluates a state through
/// value_from with the parent that gave its tightest successor bound.
struct BoundedHeuristic {
  std::shared_ptr<SuccessorBoundHeuristic> impl;
  double operator()(StateId s) const { return impl->value(s); }
};

/// A heuristic that also names preferred actions (FF's helpful actions, Hoffmann & Nebel 2001):
/// actions of the state that its relaxed plan uses. The replanner (SearchOptions::replan)
/// recognises it (PreferredHeuristic) and searches with a second open list holding only the
/// successors through preferred actions, as Fast Downward's lazy greedy search does.
class PreferredActionsHeuristic {
 public:
  virtual ~PreferredActionsHeuristic() = default;
  /// The heuristic value of @p s, in the sense of SearchOptions::replan_heuristic (+infinity: no
  /// goal reachable).
  virtual double value(StateId s) = 0;
  /// The same value, and in @p preferred the indices (ascending, into the model's applicable
  /// actions of @p s) of its preferred actions; empty for goals and relaxed dead ends. A
  /// function of @p s alone.
  virtual double value(StateId s, std::vector<std::uint32_t>& preferred) = 0;
};

/// Wraps a PreferredActionsHeuristic as a Heuristic (its value); the replanner recognises it
/// (through std::function::target) and uses the preferred actions.
struct PreferredHeuristic {
  std::shared_ptr<PreferredActionsHeuristic> impl;
  double operator()(StateId s) const { return impl->value(s); }
};

/// Searches @p model from its initial state. @p h must be a lower bound on the cost to go of the
/// criterion, in cost units: the expected cost for gamma = 1, the certainty-equivalent cost
/// W / lambda for gamma < 1 (any lower bound on the expected cost is one, by Jensen's inequality;
/// h = 0 is always admissible when costs are >= 0); the lower bound reported is only sound if it
/// is.
/// @throws std::invalid_argument for MaxProb mode or invalid options
/// @throws StateLimitExceeded when more than SearchOptions::state_limit states are expanded
/// @throws SearchBudgetExceeded at time_limit_s or expansion_limit, unless SearchOptions::anytime
SearchResult search(ImplicitModel& model, const Heuristic& h, const SolveOptions& opt, const SearchOptions& so);

/// Seeded Monte Carlo runs of the determinization-replanning policy (SearchOptions::replan) from
/// the initial state, without a search: for models the search cannot take (negative costs leave
/// no admissible heuristic) and whose explicit MDP is too large, so that they get an estimated
/// policy rather than nothing. @p h guides the replanner (SearchOptions::replan_heuristic is not
/// used; it need not be admissible, +infinity marks states from which no goal is reachable) and
/// is the one-step lookahead where a replanning search gives up. Uses SearchOptions::rollouts
/// (> 0), rollout_horizon, seed, replan_expansion_limit, replan_likely_ratio and
/// replan_likely_heuristic (null: @p h), state_limit and incumbent_time_limit_s
/// (the budget of the runs; 0: none). The result is Estimated (Unevaluated when no run
/// finished): no bound is known (lower_bound = -infinity, upper_bound = +infinity), the policy
/// figures are NaN and `estimate` holds the runs' figures (policy "replan"); the chain is the
/// replanner's nominal execution.
/// @throws std::invalid_argument for MaxProb mode, invalid options or rollouts = 0.
SearchResult estimate_by_replanning(ImplicitModel& model, const Heuristic& h, const SolveOptions& opt,
                                    const SearchOptions& so);

}  // namespace riskplan::mdp
