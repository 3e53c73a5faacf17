#pragma once
/// @file
/// The planning front end: a parsed PPDDL task, grounded once, solved for one risk parameter γ
/// or swept over many γ into distinct candidate plans (Koenig–Simmons exponential utility).
/// This is what onboard software links: `riskplan::ppddl`.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"
#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/heuristics.hpp"
#include "riskplan/ppddl/parser.hpp"

namespace riskplan::ppddl {

/// How a γ is solved.
enum class SolveMethod {
  /// One gamma (solve): heuristic search, or the explicit MDP where search cannot be used (dead
  /// ends in MaxProb mode, negative costs), is exhausted (its state limit) or the explicit MDP is
  /// already built. Several gammas (solve_all, sweep): the explicit MDP when the reachable space
  /// has at most `auto_explicit_limit` states (warm-started solves then cost little), else search.
  Auto,
  Explicit,  ///< always build the explicit MDP (fails with StateLimitExceeded when too large)
  Search,    ///< always heuristic search on the implicit model
};

struct PlannerOptions {
  ParseOptions parse;              ///< reading the files (Planner::from_files)
  GroundOptions ground;            ///< grounding (state limit of the explicit model, cost model)
  mdp::SolveOptions solve;         ///< criterion options; `solve.gamma` is overridden per call
  mdp::SearchOptions search;       ///< used when searching
  SolveMethod method = SolveMethod::Auto;
  HeuristicKind heuristic = HeuristicKind::LmCut;  ///< admissible heuristic for search
  std::size_t max_plan_length = 10'000;            ///< cap on the nominal action sequence
  std::size_t threads = 0;  ///< threads for sweeps on explicit models (0: all cores); results do not depend on it
  /// Auto method: largest reachable space explored explicitly for a sweep before switching to
  /// search (a failed attempt costs about 8 microseconds per state).
  std::size_t auto_explicit_limit = 20'000;
  /// Memory budget of the explicit MDP (approximate bytes; 0: none): a model with many actions per
  /// state outgrows memory long before the state limit. The explicit build also stops at
  /// `search.time_limit_s` when that is set.
  std::size_t explicit_memory_bytes = std::size_t{4} << 30;
  /// Progress reports of the explicit builds (mdp::BuildLimits::progress, every
  /// build_progress_interval_s); null: none. An exception it throws aborts the solve.
  std::function<void(const mdp::BuildProgress&)> build_progress;
  double build_progress_interval_s = 1.0;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Wall-clock seconds spent in each stage.
struct Timings {
  double parse_s = 0.0;
  double ground_s = 0.0;
  double solve_s = 0.0;
};

/// The result of solving one γ: the policy (as the Markov chain it induces from the initial
/// state), its nominal action sequence and its risk figures.
struct PlanResult {
  double gamma = 1.0;
  bool feasible = true;
  /// Solved: certified (a completed search, or an explicit solve whose bracket closed to epsilon).
  /// Bounded: a sound bracket with a gap, the policy figures exact (a search stopped with
  /// SearchOptions::anytime whose incumbent stays in its envelope, or an explicit solve stopped by
  /// SolveOptions::time_limit_s / max_sweeps). Estimated / Unevaluated: an anytime search whose
  /// incumbent is not bounded: upper_bound = +inf, the policy figures NaN, see `estimate`; an
  /// explicit solve stopped before it found a finite-utility policy ("undecided", feasible =
  /// false) is Unevaluated too.
  mdp::SearchStatus status = mdp::SearchStatus::Solved;
  /// The budget that stopped the solve (None: it completed): a search's time or expansion limit,
  /// its envelope verification's or an explicit solve's sweep or time limit (mdp::SolveResult::
  /// stopped_by); for an estimated replanning policy (solve_by_replanning), the budget that
  /// stopped the explicit model's build (state, memory or time limit).
  mdp::StopReason stopped_by = mdp::StopReason::None;
  std::string message;                     ///< why infeasible, what holds for a stopped solve, or empty
  std::optional<double> min_feasible_gamma;///< when infeasible and found
  bool explicit_model = true;              ///< solved on the explicit MDP (else by search)
  std::size_t states = 0;                  ///< explicit: reachable states; search: states generated
  std::size_t actions = 0;                 ///< explicit: state-action pairs; search: states expanded
  std::size_t transitions = 0;             ///< explicit: transitions; search: transition updates
  double goal_probability = 0.0;
  double expected_cost = 0.0;              ///< includes the dead-end penalty in penalty mode
  double cost_variance = 0.0;
  double certainty_equivalent = 0.0;       ///< ln E[γ^-C] / -ln γ; equals expected_cost at γ = 1
  double lower_bound = 0.0;                ///< sound bracket of the optimal objective at the start
  double upper_bound = 0.0;
  mdp::RolloutEstimate estimate;           ///< anytime search stops: Monte Carlo figures (runs = 0: none)
  std::size_t undetermined_chain_states = 0;  ///< see mdp::SearchResult
  std::vector<std::string> plan;           ///< nominal action sequence (most likely outcomes)
  mdp::ExplicitMdp chain;                  ///< the policy's Markov chain (one choice per state)
  std::vector<mdp::StateId> chain_states;  ///< model state id of each chain state
  Timings timings;
};

/// A distinct policy found by a sweep, with the γ values that produced it.
struct CandidatePlan {
  std::string id;                          ///< "P1", "P2", ... in order of expected cost
  std::vector<double> gammas;              ///< sorted ascending
  std::vector<double> certainty_equivalents;  ///< at each of `gammas`
  std::vector<std::string> plan;
  double goal_probability = 0.0;
  double expected_cost = 0.0;
  double cost_variance = 0.0;
  std::size_t policy_states = 0;           ///< states the policy reaches
  std::vector<std::pair<mdp::StateId, std::string>> signature;  ///< (state, action) pairs
  /// The policy's Markov chain (one choice per state; PlanResult::chain of its first gamma), for
  /// exact evaluations such as mdp::cost_distribution without solving again.
  mdp::ExplicitMdp chain;
  bool explicit_model = true;              ///< solved on the explicit MDP (else by search)
};

struct SweepResult {
  std::vector<CandidatePlan> candidates;
  std::vector<double> infeasible_gammas;   ///< γ values with no finite-utility policy
  Timings timings;                         ///< solve_s sums all γ
};

/// `n` values uniform in [lo, hi) from `seed` (SplitMix64; the same on every platform).
std::vector<double> sample_gammas(std::size_t n, double lo, double hi, std::uint64_t seed);

/// Grounds a task once and answers solve/sweep queries on it.
class Planner {
 public:
  /// Grounds @p task. Throws ParseError/std::invalid_argument for bad models.
  Planner(ParsedTask task, PlannerOptions options = {});
  /// Parses and grounds the given files; parse time is recorded in the timings.
  static Planner from_files(const std::vector<std::string>& paths, PlannerOptions options = {});
  ~Planner();
  Planner(Planner&&) noexcept;
  Planner& operator=(Planner&&) noexcept;

  /// Replaces the solve options (the grounding is kept). Throws std::invalid_argument.
  void set_solve_options(const mdp::SolveOptions& options);
  /// Sets PlannerOptions::solve.interrupt (null: none), which solve(), solve_all() and sweep()
  /// call every few milliseconds from the calling thread: what it throws ends them. The other
  /// solve options are kept.
  void set_interrupt(std::function<void()> check);
  /// Chooses explicit solving, heuristic search, or automatic choice.
  void set_method(SolveMethod method);
  /// Replaces the heuristic-search options (algorithm, limits, time budget).
  void set_search_options(const mdp::SearchOptions& options);
  /// PlannerOptions::build_progress (null: none) at @p interval_s (> 0, std::invalid_argument).
  void set_build_progress(std::function<void(const mdp::BuildProgress&)> progress, double interval_s = 1.0);

  /// Solves one γ ∈ (0, 1]. Auto method with negative costs (search does not apply) whose explicit
  /// MDP is too large (state limit, time or memory budget): with SearchOptions::anytime,
  /// rollouts > 0 and replan, the result is an estimated determinization-replanning policy
  /// (mdp::estimate_by_replanning: status Estimated, no bounds) instead of the exception.
  PlanResult solve(double gamma);
  /// Solves each γ of @p gammas (on all cores when the model is explicit); result i is for
  /// gammas[i] and does not depend on the number of threads.
  std::vector<PlanResult> solve_all(const std::vector<double>& gammas);
  /// Solves every γ and groups equal policies (compared on the states each reaches).
  /// `timings.solve_s` is the wall time of all solves. Candidates need complete policies, so
  /// SearchOptions::anytime does not apply here: a search stopped by its budget throws
  /// mdp::SearchBudgetExceeded.
  SweepResult sweep(const std::vector<double>& gammas);

  const ParsedTask& task() const;
  const PlannerOptions& options() const;
  GroundModel& model();
  /// The explicit MDP when the reachable space fits the state limit (built on first use).
  const mdp::ExplicitMdp* explicit_mdp();
  /// Parse and ground time (solve_s is 0).
  const Timings& setup_timings() const;

  struct Impl;  ///< opaque (declared public only so the implementation's helpers can name it)

 private:
  const mdp::ExplicitMdp* model_for_solving(bool several_gammas);
  const mdp::ExplicitMdp* explicit_within(std::size_t limit);
  bool search_applicable() const;
  PlanResult solve_by_search(const mdp::SolveOptions& so);
  /// Auto method, negative costs, no explicit model (@p why, stopped by @p why_by): an estimated
  /// replanning policy.
  PlanResult solve_by_replanning(const mdp::SolveOptions& so, const std::string& why, mdp::StopReason why_by);
  std::unique_ptr<Impl> impl_;
};

}  // namespace riskplan::ppddl
