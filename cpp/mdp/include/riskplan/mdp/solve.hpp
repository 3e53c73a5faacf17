#pragma once
/// @file
/// Optimal policies of explicit MDPs: minimum expected cost (gamma = 1) and minimum exponential
/// utility E[gamma^(-C)] = E[e^(lambda C)], lambda = -ln gamma (gamma < 1, solved in log space),
/// by topological (SCC-ordered) value iteration with a sound error bracket.
///
/// Semantics (see also DESIGN.md section 3):
/// - Costs live on transitions and may be zero or negative. The objective is minimized over
///   *proper* policies: policies that reach a terminal state (goal, or dead state below) with
///   probability 1. Policies that circulate forever (e.g. on a zero-cost self-loop) are excluded,
///   so zero-cost cycles never yield a spuriously low value (zero-cost end components are
///   collapsed before iterating).
/// - DeadEndMode::Penalty: every state whose maximal goal probability is 0 (including non-goal
///   states without choices) is terminal with value D = dead_end_penalty: entering it costs D.
///   Such a state exists under every policy, so every model is solvable at gamma = 1.
/// - DeadEndMode::MaxProb: first the maximal goal probability P* is computed; the criterion is then
///   optimized over the choices that keep P* (sum_s' P(s'|s,a) P*(s') >= P*(s) - 1e-9), among
///   proper policies; states with P* = 0 are terminal with cost 0. Restricting to P*-preserving
///   choices alone would admit P*-preserving loops that never reach the goal; properness (with
///   end-component collapsing) excludes them, and a proper P*-preserving policy attains P*.
/// - Negative costs: solved exactly (policy iteration on the affected SCCs) when an optimum exists.
///   When a cycle of choices gains reward forever (negative expected cost per round, resp. a
///   transformed spectral radius below 1 on a closed loop for gamma < 1) the optimum is unbounded
///   and solve throws std::invalid_argument naming a state and choice on the cycle.
/// - gamma < 1: a policy's utility is finite only if it is proper and the spectral radius of its
///   transformed transient matrix P(s'|s) e^(lambda c) is below 1. States proven infinite (by a
///   Collatz-Wielandt certificate: a set where every policy's radius is >= 1, within a relative
///   rounding allowance of 1e-14, as at the boundary gamma of a retry probability, e.g. 9/10
///   retries at gamma = 0.9) get value +infinity; if the initial
///   state is infinite the result is `feasible = false` and, with find_min_gamma, the smallest
///   feasible gamma is bisected to 1e-6 (gamma = 1 is always feasible).
/// - Error bound: the lower values come from value iteration started at a lower bound (sound when
///   the costs inside an SCC are >= 0); the upper values are the exact values of the returned
///   policy (sparse LU per SCC). Each SCC iterates until upper - lower <= epsilon/2 (cost units)
///   plus the gap its exits inherit, or until its lower iterates stop moving (a fixpoint of the
///   sweep in floating point): then it ends with the tightest bracket its certificates prove at
///   the rounding of their checks (a few hundred ulps of the values, times the expected number of
///   steps inside the SCC), sound but possibly wider than epsilon, and never sweeps on.
/// - Epsilon is absolute: cost units (certainty-equivalent units for gamma < 1). Why absolute:
///   the Planner compares candidate policies' values in these units across gammas, and values
///   near 0 (next to the goal) and values dominated by the dead-end penalty D need the same
///   tolerance in cost; a relative one would tie the precision to D. Where epsilon is below the
///   floating-point resolution of the values (about 1e-16 |value| per term of a Bellman
///   update), the bracket closes at that resolution instead and `message` says so, without a
///   stop reason. The solve counts as closed when upper_bound - lower_bound <= epsilon at the
///   initial state, even if a limit cut value iteration short in a block elsewhere.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/stop.hpp"

namespace riskplan::mdp {

/// How states from which the goal cannot be reached are treated.
enum class DeadEndMode { Penalty, MaxProb };

/// Options of solve() and evaluate_policy().
struct SolveOptions {
  double gamma = 1.0;                 ///< (0,1]; 1 = expected cost
  DeadEndMode dead_ends = DeadEndMode::Penalty;
  double dead_end_penalty = 1000.0;   ///< D, cost of entering a state from which the goal is unreachable
  /// Bound on the absolute error of the reported values (cost units; see the file comment for
  /// why absolute and what happens below the values' floating-point resolution).
  double epsilon = 1e-9;
  std::size_t max_sweeps = 10'000'000;
  /// > 0: value iteration stops after about this many seconds (wall) like at max_sweeps, with
  /// the sound bracket reached so far (or "undecided" when no finite-utility policy was found
  /// yet); 0: no limit. Checked every 8th sweep of a block.
  double time_limit_s = 0;
  bool find_min_gamma = true;         ///< when infeasible, bisect for the smallest feasible gamma
  /// Called from the solving thread about every 5 ms of value iteration (and of a heuristic
  /// search given these options, and between the gammas of a Planner's sweep); an exception it
  /// throws ends the solve and reaches the caller. Python's bindings set one that runs pending
  /// signal handlers, so that Ctrl-C or SIGTERM stops a long solve. Null: none.
  std::function<void()> interrupt;
  /// Throws std::invalid_argument naming the field (gamma, dead_end_penalty, epsilon, max_sweeps,
  /// time_limit_s).
  void validate() const;
};

/// Per state: local choice index (0 .. num_choices(s)-1), -1 for goal/dead end/none.
using Policy = std::vector<std::int32_t>;

/// The result of solve() / max_goal_probability().
struct SolveResult {
  bool feasible = true;
  std::string message;
  /// The budget that stopped value iteration before the bracket at the initial state closed to
  /// epsilon (TimeLimit or SweepLimit; the bracket [lower_bound, upper_bound] is still sound),
  /// else None: a bracket within epsilon counts as closed even if a limit stopped a block whose
  /// values it does not depend on within epsilon, and a bracket left wider than epsilon by the
  /// values' floating-point resolution (see the file comment) is not a stop.
  StopReason stopped_by = StopReason::None;
  Policy policy;
  /// Optimal objective per state (value of the returned policy, within epsilon of the optimum):
  /// expected cost (gamma = 1) or certainty equivalent ln U / lambda (gamma < 1); +inf where
  /// no finite-utility policy exists. For max_goal_probability: the goal probability.
  std::vector<double> value;
  /// A sound lower bound on the optimum per state (same units as value).
  std::vector<double> lower_value;
  double value_at_initial = 0, lower_bound = 0, upper_bound = 0;  ///< sound bracket at the initial state
  /// Of the returned policy from the initial state (evaluate_policy with the solve's gamma).
  double goal_probability = 0, expected_cost = 0, cost_variance = 0, certainty_equivalent = 0;
  std::optional<double> min_feasible_gamma;  ///< when infeasible: smallest feasible gamma found
  std::size_t sweeps = 0;                    ///< value-iteration sweeps over SCCs, summed
  std::uint64_t transition_updates = 0;      ///< transitions processed by Bellman updates
  /// Of transition_updates: those of the value-iteration sweeps, and the (steady-clock) time
  /// spent in them: sweep_updates / sweep_seconds is the throughput of the Bellman-sweep kernel,
  /// apart from block construction, policy checks and certificates.
  std::uint64_t sweep_updates = 0;
  double sweep_seconds = 0;
  /// Provenance, checked by the warm-start overload of solve(): the gamma and dead-end options
  /// this result was solved with and a fingerprint of the model (sizes and a sample of the
  /// transitions). solved_gamma = 0 for results not produced by solve().
  double solved_gamma = 0;
  DeadEndMode solved_dead_ends = DeadEndMode::Penalty;
  double solved_dead_end_penalty = 0;
  std::uint64_t model_fingerprint = 0;
};

/// Solves @p m under @p opt (see the file comment for the semantics).
/// Time: O(sweeps * transitions of the cyclic SCCs + transitions); memory O(transitions).
/// @throws std::invalid_argument for invalid options or model, or an unbounded optimum.
SolveResult solve(const ExplicitMdp& m, const SolveOptions& opt);

/// Warm-started solve for gamma sweeps (descending gamma). Same result as solve(m, opt) (values
/// within epsilon; the policy may differ only between choices within epsilon of each other).
///
/// Precondition (checked, std::invalid_argument otherwise): @p warm is the result of solve() on
/// the same model (same states, choices, transitions; the initial state may differ) with the same
/// dead_ends mode and, in Penalty mode, the same dead_end_penalty, at a gamma >= opt.gamma.
/// Why it is sound: for every policy the certainty equivalent is non-decreasing as gamma
/// decreases (Jensen), and at gamma = 1 it is the expected cost; hence warm->lower_value is a
/// lower bound on the optimum at opt.gamma and value iteration starts from it (in log space,
/// W = lambda * CE). States with warm->lower_value = +inf stay infinite and are not re-solved.
/// @p warm = nullptr is a cold solve.
SolveResult solve(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult* warm);

/// A model prepared for many solves (gamma sweeps): the gamma-independent work of solve() done
/// once: validation, fingerprint, dead-end analysis, SCC decomposition, end-component collapsing
/// and block structure, logarithms of the probabilities; in MaxProb mode also the maximal goal
/// probabilities and the P*-preserving choices. The per-mode parts are built on first use.
///
/// Keeps a reference to @p m, which must outlive it and must not change. Thread-safe: several
/// threads may solve on one PreparedMdp at once. solve(prepared, opt, warm) gives the same
/// result as solve(m, opt, warm) (identical values; transition_updates and sweeps count only
/// the per-solve work).
class PreparedMdp {
 public:
  /// @throws std::invalid_argument if the model is invalid or has no states.
  explicit PreparedMdp(const ExplicitMdp& m);
  ~PreparedMdp();
  PreparedMdp(PreparedMdp&&) noexcept;
  PreparedMdp& operator=(PreparedMdp&&) noexcept;
  const ExplicitMdp& model() const;
  /// The fingerprint stored in SolveResult::model_fingerprint.
  std::uint64_t fingerprint() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }  ///< internal

 private:
  std::unique_ptr<Impl> impl_;
};

/// solve() on a prepared model (see PreparedMdp); @p warm as for solve(m, opt, warm).
SolveResult solve(const PreparedMdp& pm, const SolveOptions& opt, const SolveResult* warm = nullptr);

/// Sweep shortcut: checks, without solving, whether the policy of @p warm (a solve or certified
/// result on the same prepared model at a gamma >= opt.gamma, as for the warm-start solve) is still
/// optimal within opt.epsilon at opt.gamma on the states it reaches from the initial state.
/// It evaluates the policy exactly on those states R (upper bound) and checks a lower certificate
/// there: l = V - tau d with T l >= l at every state of R (all choices, rounding margin), where
/// outside R the warm lower bounds hold (they stay sound as gamma decreases).
/// On success returns true and sets @p out: the warm policy, value/lower_value within epsilon on R
/// (the bracket at the initial state is as sound as solve()'s), lower_value = the warm lower
/// bounds and value = +inf (no upper bound computed) on the other non-terminal states, the policy
/// figures, sweeps = 0. Returns false (out untouched) when the check fails or does not apply
/// (MaxProb mode, infeasible warm start, a cycle of more than 96 states in the policy's chain).
/// Cost O(transitions of R's states' choices). @throws std::invalid_argument as the warm solve.
bool certify_policy(const PreparedMdp& pm, const SolveOptions& opt, const SolveResult& warm, SolveResult& out);

/// Maximal goal probability per state (interval iteration with end-component collapsing, so
/// upper - lower <= epsilon at every state) and a policy attaining it (proper w.r.t. goal and
/// probability-0 states). `value` holds the lower bounds, expected_cost etc. are of the policy
/// with zero penalty.
SolveResult max_goal_probability(const ExplicitMdp& m, double epsilon = 1e-12);

}  // namespace riskplan::mdp
