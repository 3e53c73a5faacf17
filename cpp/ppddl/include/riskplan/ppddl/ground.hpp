#pragma once
/// @file
/// Grounding of a PPDDL task into an implicit MDP (riskplan::mdp::ImplicitModel), with
/// reachability and relevance analysis, exact rational probabilities and packed bit-vector
/// states.
///
/// Semantics (those of mdpsim, the PPDDL 1.0 reference implementation):
/// - all conditions (preconditions, `when` conditions) are evaluated in the state before the
///   action; within one outcome deletes are applied before adds (an atom both added and deleted
///   ends up true);
/// - effects nest freely (`and`, `when`, `forall`, `probabilistic`); independent probabilistic
///   effects in one conjunction multiply (a product distribution); a `probabilistic` block whose
///   probabilities sum to p < 1 leaves the state unchanged with probability 1 − p; a sum above 1
///   is an error;
/// - successors of one action that are equal states *and* have equal costs are merged (their
///   probabilities added); equal states with different costs stay separate outcomes, so that
///   risk-sensitive solvers see the true cost distribution;
/// - goal states are absorbing (no actions); a non-goal state without an applicable action is a
///   dead end;
/// - `exists`, `forall`, `imply`, `or`, `not` and `=` are allowed in preconditions, goals and
///   `when` conditions; quantifiers range over the objects of the variable's type (domain
///   constants and problem objects, following the type hierarchy and `either`);
/// - probabilities are exact (128-bit rationals with gcd reduction; overflow throws
///   std::overflow_error naming the action) and become doubles only in mdp::Outcome.
///
/// Costs (CostModel::FromFile): with `(:metric minimize (total-cost))` the cost of an outcome is
/// the sum of its `(increase (total-cost) x)`; otherwise, if any action changes `reward`, the
/// cost is minus the net reward change of the outcome (`(decrease (reward) c)` costs +c,
/// `(increase (reward) r)` costs −r; conditional or probabilistic reward changes make the cost
/// outcome-dependent, and costs may be negative); otherwise, if some action increases
/// `total-cost`, that is the cost; a change by 0 counts as a change (costs written as 0 are
/// costs of 0); if no reachable action ever changes either, every action costs 1 (plan
/// length, as in the paper) and GroundStats::unit_costs is true. CostModel::Unit makes every
/// action cost 1 regardless of the file. `(:goal-reward r)` is recorded in
/// GroundStats::goal_reward but NOT added to any transition cost: it is paid exactly once by
/// every run that reaches the goal, so it does not change which policy is optimal among those
/// that reach the goal; callers that trade goal probability against cost must account for it
/// themselves.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/mdp/model.hpp"
#include "riskplan/ppddl/ast.hpp"
#include "riskplan/ppddl/heuristics.hpp"

namespace riskplan::ppddl {

struct ParsedTask;  // riskplan/ppddl/parser.hpp

/// How transition costs are derived.
enum class CostModel {
  FromFile,  ///< total-cost or reward changes from the file, unit costs when the file has none
  Unit,      ///< every action costs 1
};

/// Options of ground().
/// Figures of a running ground() (GroundOptions::progress).
struct GroundProgress {
  double elapsed_s = 0;        ///< wall-clock seconds since grounding started
  std::string stage;           ///< e.g. "instantiating the actions"
  std::size_t ground_actions = 0;  ///< ground actions instantiated so far
};

/// The default of GroundOptions::max_ground_actions: half again the largest grounding of the
/// IPPC corpus (ippc2008 rectangle-tireworld p15, 13.1M ground actions, about 2.2 GB).
inline constexpr std::size_t default_max_ground_actions = 20'000'000;

struct GroundOptions {
  std::size_t state_limit = 2'000'000;  ///< for explicit builds (see explicit_state_limit users)
  /// Drop ground atoms that no goal, precondition or effect condition reads, and ground actions
  /// that then cannot change the state (iterated to a fixpoint). Off keeps every reachable atom
  /// and action (for testing that both give the same optimal values).
  bool relevance_analysis = true;
  CostModel costs = CostModel::FromFile;
  /// Wall-clock budget of ground() in seconds (0: none); GroundingBudgetExceeded beyond. The
  /// Planner gives grounding its search budget (SearchOptions::time_limit_s) when this is 0 and
  /// it may search, so that a time limit covers the whole of a solve.
  double time_limit_s = 0.0;
  /// Seconds of time_limit_s already spent before ground() was called (>= 0): the Planner's
  /// reading of the files, so that one limit covers reading and grounding.
  double time_spent_s = 0.0;
  /// Called about every progress_interval_s of wall-clock time while ground() runs (never for a
  /// grounding that ends sooner); null: never. It changes nothing in the model. An exception it
  /// throws aborts grounding and propagates out of ground() (from Python: Ctrl-C).
  std::function<void(const GroundProgress&)> progress;
  double progress_interval_s = 1.0;  ///< must be > 0 when progress is set
  /// Memory budget of ground() in bytes (0: none); GroundingMemoryExceeded beyond. Checked while
  /// the actions are instantiated and while the model is compiled, against a running estimate of
  /// the bytes the ground actions and the compiled model take (their records, arenas and trees,
  /// plus the compiled structure each action will need), not against the process's resident
  /// size: the estimate is deterministic (the same problem fails at the same point on every
  /// machine) and leaves out allocator overhead, vector slack while arrays grow and the parsed
  /// task, so the resident size may exceed it. The default is 0 because a library cannot know how
  /// much memory its caller's machine has or may use, and a default limit would make the same
  /// call succeed on one machine and fail on another; callers that ground untrusted or large
  /// problems should set it (e.g. to half of the physical memory). For scale: ippc2008
  /// rectangle-tireworld p15 (13M ground actions) is estimated at 2.22 GB and peaks at 2.20 GB
  /// resident; GroundStats::estimated_bytes reports the estimate of a grounding that completed.
  /// Values between 1 and 1 MiB are rejected (surely a unit mistake).
  std::size_t memory_limit_bytes = 0;
  /// Largest number of ground actions ground() instantiates (0: none); GroundingSizeExceeded
  /// beyond. Checked before a schema's bindings are enumerated, against the product of its
  /// parameters' domains (after type filtering) where no static precondition can prune them,
  /// and while they are enumerated, against the running count. Unlike memory_limit_bytes this
  /// has a default: a count of actions means the same on every machine, and without one a
  /// 400-byte domain (eight parameters over thirty objects) exhausts any machine's memory.
  std::size_t max_ground_actions = default_max_ground_actions;
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

/// Thrown when ground() exceeds GroundOptions::time_limit_s.
class GroundingBudgetExceeded : public std::runtime_error {
 public:
  GroundingBudgetExceeded(double limit_s, std::size_t ground_actions);
  /// The same, naming the problem (its name and file) and the grounding stage that was running.
  GroundingBudgetExceeded(double limit_s, std::size_t ground_actions, const std::string& problem,
                          const std::string& stage);
  double limit_s;
  std::size_t ground_actions;  ///< ground actions instantiated when it stopped
  std::string problem;         ///< "name (file)" of the problem, or empty

 protected:
  /// For derived budgets: @p message is what() as is.
  GroundingBudgetExceeded(const std::string& message, double limit_s, std::size_t ground_actions,
                          const std::string& problem);
};

/// Thrown when ground() exceeds GroundOptions::memory_limit_bytes. A GroundingBudgetExceeded
/// (with limit_s 0), so that callers handling the time budget handle this one too.
class GroundingMemoryExceeded : public GroundingBudgetExceeded {
 public:
  GroundingMemoryExceeded(std::size_t limit_bytes, std::size_t estimated_bytes, std::size_t ground_actions,
                          const std::string& problem, const std::string& stage);
  std::size_t limit_bytes;
  std::size_t estimated_bytes;  ///< the estimate that went over the limit
  std::string stage;            ///< e.g. "instantiating the actions"
};

/// Thrown when ground() would instantiate more than GroundOptions::max_ground_actions ground
/// actions. A GroundingBudgetExceeded (with limit_s 0), so that callers handling the other
/// budgets handle this one too.
class GroundingSizeExceeded : public GroundingBudgetExceeded {
 public:
  /// @p estimated: the product of the parameter domains of @p action when @p up_front, else the
  /// ground actions counted so far.
  GroundingSizeExceeded(std::size_t limit, std::size_t estimated, bool up_front, const std::string& action,
                        std::size_t ground_actions, const std::string& problem);
  std::size_t limit;      ///< GroundOptions::max_ground_actions
  std::size_t estimated;  ///< the estimate or count that went over it (saturated at SIZE_MAX)
  bool up_front;          ///< refused before enumerating (the estimate), or while enumerating
  std::string action;     ///< the action schema being grounded
};

/// What grounding found.
struct GroundStats {
  std::size_t atoms = 0;             ///< non-constant ground atoms reachable from the initial state
  std::size_t relevant_atoms = 0;    ///< atoms kept in the state vector
  std::size_t static_atoms = 0;      ///< reachable ground atoms whose value never changes (folded)
  std::size_t ground_actions = 0;    ///< ground actions that pass static checks and are reachable
  std::size_t relevant_actions = 0;  ///< ground actions kept in the model
  bool unit_costs = false;           ///< every action costs 1 (CostModel::Unit or no cost in file)
  bool negative_costs = false;       ///< some outcome may have a negative cost (rewards)
  bool reward_costs = false;         ///< costs are minus reward changes
  bool total_cost_costs = false;     ///< costs are total-cost increases
  double goal_reward = 0;            ///< `(:goal-reward r)`, not part of any transition cost
  double grounding_seconds = 0;      ///< wall time of ground()
  /// The final estimate of the memory budget (GroundOptions::memory_limit_bytes): bytes of the
  /// grounding-phase actions and of the compiled model, at the end of compilation.
  std::size_t estimated_bytes = 0;
};

/// A ground PPDDL task as an implicit MDP. States are interned as packed bit vectors over the
/// relevant atoms and numbered in discovery order (the initial state is 0). Action labels look
/// like "(waypoint-following auv initialpoint oilleakagepoint sssonar1 sssonar0)"; state labels
/// list the true (non-constant) atoms.
class GroundModel : public mdp::ImplicitModel {
 public:
  struct Impl;
  explicit GroundModel(std::unique_ptr<Impl> impl);
  ~GroundModel() override;
  GroundModel(const GroundModel&) = delete;
  GroundModel& operator=(const GroundModel&) = delete;

  mdp::StateId initial_state() override;
  bool is_goal(mdp::StateId s) override;
  std::size_t num_actions(mdp::StateId s) override;
  void outcomes(mdp::StateId s, std::size_t a, std::vector<mdp::Outcome>& out) override;
  std::string action_label(mdp::StateId s, std::size_t a) override;
  std::string state_label(mdp::StateId s) override;
  std::size_t num_states() const override;
  /// The orbit key of @p s under permutations of interchangeable objects
  /// (interchangeable_objects()): its atoms that name no such object, and per class the sorted
  /// multiset of its objects' profiles (each object's true atoms with the object written "*").
  /// False (no key) when the task has no interchangeable objects.
  bool canonical_key(mdp::StateId s, std::vector<std::uint64_t>& key) override;
  /// The cheapest outcome cost of any ground action (negative where rewards can exceed costs),
  /// computed on the first call.
  double min_transition_cost() override;
  /// Classes of problem objects that any permutation within a class maps the task onto itself
  /// (see detail::interchangeable_objects: one type, named in neither the domain nor the goal,
  /// the same initial facts), e.g. ippc2008 schedule's packets.
  const std::vector<std::vector<std::string>>& interchangeable_objects() const;
  /// The label of action @p a of @p s where the applicable actions of s are already known (every
  /// state an explicit build or a search expanded): a read only, safe to call from several
  /// threads while nothing else uses the model. @throws std::logic_error where they are not.
  std::string known_action_label(mdp::StateId s, std::size_t a) const;

  const GroundStats& stats() const;
  /// The options the model was grounded with.
  const GroundOptions& options() const;

  /// A heuristic on the all-outcome determinization (see heuristics.hpp). HMax and LmCut are
  /// admissible and throw std::invalid_argument when some cost may be negative; HAdd and FF
  /// are not admissible. Relaxed dead ends evaluate to +infinity (callers map that to their
  /// dead-end penalty); goal states evaluate to 0. The returned function refers to this model,
  /// which must outlive it; it is not thread-safe (one scratch buffer per heuristic object).
  mdp::Heuristic heuristic(HeuristicKind kind);
  /// The same for the exponential-utility criterion with risk parameter @p gamma in (0, 1]: a
  /// lower bound on W(s) / lambda (lambda = -ln gamma), the certainty-equivalent cost to go,
  /// which is tighter than the expected-cost bound where actions repeat (e.g. retries).
  mdp::Heuristic heuristic(HeuristicKind kind, double gamma);
  /// The guide of the replanning base policy (mdp::SearchOptions::replan_heuristic): FF on the
  /// all-outcome determinization with every action costing 1, i.e. the relaxed plan's length.
  /// The plan search is greedy, so its effort depends on plan lengths, not costs: guided by
  /// costs (the self-loop-aware expected costs, zenotravel's flights 25 times a boarding) it
  /// needed 18k expansions for a plan on ippc2006 zenotravel p11 and 1,200 per plan on
  /// blocksworld p13, against 530 and about 100 by length, whose plans were also cheaper on
  /// blocksworld (and up to 30% dearer on some zenotravel problems). Zero-cost actions (reward
  /// models that pay only at the goal) do not leave it blind on plateaus either. Not
  /// admissible, not a bound on anything; +infinity for relaxed dead ends. It is an
  /// mdp::PreferredHeuristic: its preferred actions are FF's helpful actions, the applicable
  /// actions its relaxed plan uses. Same lifetime and threading rules as heuristic().
  /// With @p likely_ratio in (0, 1], the same on the likely-outcome determinization
  /// (mdp::SearchOptions::replan_likely_ratio): each probabilistic effect keeps only the branches
  /// whose probability is at least likely_ratio times its most likely branch's, so the guide of
  /// that phase does not count on the outcomes its search may not use. The implicit no-change
  /// branch of a sum below 1 counts as a branch, except where the probabilistic effect is the
  /// action's whole effect: that is a retry (the search keeps a rare success beside "nothing
  /// happens"), while a rare part of a larger outcome makes that outcome rare. Without the
  /// no-change branches the guide of ippc2006 pitchcatch p15 counted on 12% balls the search
  /// did not see: 24k expansions in 30 s without a plan. @throws std::invalid_argument outside
  /// [0, 1].
  mdp::Heuristic replan_heuristic(double likely_ratio = 0.0);

  /// The true non-constant atoms of @p s, e.g. "(at auv finalpoint)", in atom order.
  std::vector<std::string> true_atoms(mdp::StateId s);
  /// Atoms that are true in every state (static facts and never-deleted initial facts).
  std::vector<std::string> constant_true_atoms() const;
  /// Names of the atoms of the state vector, in bit order.
  const std::vector<std::string>& atom_names() const;
  /// Names of the ground actions kept in the model, in model order.
  std::vector<std::string> action_names() const;
  /// Model-wide index of the @p a-th applicable action of @p s (into action_names()).
  std::size_t action_index(mdp::StateId s, std::size_t a);
  /// True when atom @p atom (bit index) holds in @p s.
  bool holds(mdp::StateId s, std::size_t atom) const;

  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Grounds @p domain / @p problem. Throws riskplan::ppddl::ParseError (with the source location)
/// for models that are wrong at grounding time (unbound variable, unknown object, probability
/// sum above 1, unsupported numeric effect), naming the action; std::overflow_error when an
/// exact probability does not fit 128 bits; std::invalid_argument for bad options;
/// GroundingBudgetExceeded beyond GroundOptions::time_limit_s, GroundingMemoryExceeded beyond
/// GroundOptions::memory_limit_bytes.
std::unique_ptr<GroundModel> ground(const Domain& domain, const Problem& problem,
                                    const GroundOptions& options = {});
/// Same, on the parser's result.
std::unique_ptr<GroundModel> ground(const ParsedTask& task, const GroundOptions& options = {});

}  // namespace riskplan::ppddl
