#pragma once
// Internal to the mdp sources (not installed): the state of one heuristic search (search()) and
// of what follows an anytime stop, shared by the search sources:
//   search_core.cpp     generating, expanding and backing up states; ILAO* passes, LRTDP trials,
//                       dead-end checks, budgets and progress reports
//   search_verify.cpp   the envelope verification and the sound lower bounds
//   search_anytime.cpp  the incumbent after a stop (one-step lookahead) and the anytime result
//   search_rollouts.*   the Monte Carlo runs and their estimate
//   search_replan.*     the determinization replanner and estimate_by_replanning()
//   search.cpp          the public entry points

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "detail.hpp"
#include "interrupt.hpp"
#include "riskplan/mdp/explicit_mdp.hpp"
#include "riskplan/mdp/model.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"
#include "riskplan/mdp/stop.hpp"

namespace riskplan::mdp::search_impl {

using detail::kInf;

/// Why a search stopped at a budget (thrown inside the search, caught by search()):
/// StopReason::TimeLimit or StopReason::ExpansionLimit.
struct Stopped {
  StopReason by;
};
/// SearchOptions::incumbent_time_limit_s ran out (thrown after a stop, caught in anytime_result).
struct IncumbentTimeUp {};
/// The share of the incumbent budget of one stage after a stop (the closure completion, the
/// nominal-path check, the first plan search, the replanner's first runs) ran out; thrown
/// inside the stage (Search::Stage), caught where the stage ends.
struct StageTimeUp {};
/// Share of SearchOptions::incumbent_time_limit_s the closure completion may use. On the IPPC
/// corpus (2 s budget, 1 s after the stop) the completions that succeed take at most 0.13 s;
/// the others used to spend half the budget, which the replanner and its runs need.
constexpr double kCompletionShare = 0.25;
/// The incumbent's action at a state not decided yet (outside the envelope at the stop).
constexpr std::int32_t kUndetermined = -2;

struct Node {
  std::uint8_t status = 0;  // 0 unseen, 1 generated, 2 expanded
  bool goal = false;
  bool solved = false;
  bool evaluated = false;   // h is the heuristic's value (else a placeholder lower bound)
  double h = 0;             // heuristic (cost units), clamped to the dead-end penalty
  std::uint32_t cbeg = 0, cend = 0;
  std::uint32_t mark = 0;
  std::uint32_t best = ~std::uint32_t{0};  // current greedy choice (global index)
  // With a SuccessorBoundHeuristic: the parent (and its action index) whose successor bound is
  // the lazy lower bound, for value_from; kNoParent when none.
  StateId parent = kNoParent;
  std::uint32_t parent_action = 0;
  static constexpr StateId kNoParent = ~StateId{0};
};

struct Search {
  ImplicitModel& model;
  const Heuristic& h;
  SolveOptions opt;
  SearchOptions so;
  bool log_mode;
  double lambda;
  std::vector<Node> nodes;
  /// Per model state (as nodes): the value, internal units (cost or W). Apart from nodes so that
  /// backups, which read it once per transition, stream through a dense array.
  std::vector<double> val;
  /// Per state: something a backup of it reads (its value, its choices, a successor's value)
  /// changed since its last backup; a backup of a clean state would change nothing (backup()).
  std::vector<std::uint8_t> dirty;
  /// Reverse transitions, to mark the predecessors of a state whose value changed: per state the
  /// last transition into it (kNoEdge: none), per transition its source and the previous
  /// transition into the same target.
  static constexpr std::uint64_t kNoEdge = ~std::uint64_t{0};
  std::vector<std::uint64_t> in_head, in_next;
  std::vector<StateId> tsrc;

  void mark_predecessors(StateId x) {
    if (x >= in_head.size()) return;
    for (auto e = in_head[x]; e != kNoEdge; e = in_next[e]) dirty[tsrc[e]] = 1;
  }
  void set_val(StateId s, double x) {
    val[s] = x;
    dirty[s] = 1;
    mark_predecessors(s);
  }
  std::vector<std::uint64_t> tbeg{0};  // per choice: into transitions
  std::vector<StateId> tt;
  std::vector<double> tp, tw, tc;  // probability, ln p + lambda c (log mode), cost
  std::vector<double> qbuf;         // select(): Q of each choice
  std::size_t expanded = 0, generated = 0;
  std::uint64_t updates = 0;
  std::uint32_t pass = 0;
  std::vector<Outcome> buf;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  SuccessorBoundHeuristic* bounded = nullptr;  // when h wraps one (BoundedHeuristic)
  std::vector<double> sbound;
  /// The budgets (time_limit_s, expansion_limit) apply; off once the search stopped (rollouts).
  bool stop_checks = true;
  /// Off while the initial state is generated (outside search()'s handler of Stopped): that
  /// expansion always completes, even when time_spent_s has used up the limit already.
  bool time_checks = true;
  /// After a stop: the end of SearchOptions::incumbent_time_limit_s, when it is set.
  bool incumbent_timed = false;
  std::chrono::steady_clock::time_point incumbent_deadline{};
  /// Per model state: the heuristic was +infinity (even the relaxation cannot reach the goal, so
  /// the state is dead), recorded for the anytime rollouts.
  std::vector<std::uint8_t> relaxed_dead;

  /// A lower bound on the cost-to-go of every non-goal state (cost units): the model's cheapest
  /// transition (ImplicitModel::min_transition_cost), where positive. A placeholder is never
  /// below it, so that a choice into a goal is not tied with choices into states whose heuristic
  /// is not computed yet (ippc2008 rectangle-tireworld p15: the 3,600 teleports of its dead
  /// state, each successor one LM-cut evaluation on 13M actions before the one into the goal
  /// was tried).
  double step_floor = 0;

  Search(ImplicitModel& m, const Heuristic& hh, const SolveOptions& o, const SearchOptions& s);

  double scale() const { return log_mode ? lambda : 1.0; }

  // ------------------------------------------------------------ dead ends with actions
  // The explicit solver's penalty semantics: every state from which the goal is unreachable is
  // terminal with value D. The heuristic sees such a state only when even the relaxation cannot
  // reach the goal; otherwise the search expands it and its value becomes D plus the cost of
  // the steps it can still take (ippc2006 ex-blocksworld p04: lower bound 410.8 above the
  // optimum 408). So states whose envelope lower bound exceeds D are checked by a breadth-first
  // search of the model from them: when no goal is reachable, the whole region explored is dead.
  std::vector<std::uint8_t> reach;  // per model state: 0 unknown, 1 reaches the goal, 2 dead, 3 undecided
  /// States one dead-end check may explore before it gives up (undecided: flagged in the result's
  /// message). A task whose goal is unreachable from a huge region would otherwise spend the
  /// whole search budget in one check (ippc2006 ex-blocksworld p10).
  static constexpr std::size_t kDeadRegionLimit = 50'000;
  std::vector<Outcome> rbuf;
  bool inconclusive = false;        // a check ran out of its budget

  std::uint8_t& reach_of(StateId s) {
    if (s >= reach.size()) reach.resize(static_cast<std::size_t>(s) + 1, 0);
    return reach[s];
  }

  /// Terminal with value D (drops an expanded state's choices).
  void make_dead_end(StateId s);
  /// Whether no goal is reachable from @p s (then every state explored is marked dead).
  bool dead_region(StateId s);

  Node& node(StateId s) {
    if (s >= nodes.size()) {
      nodes.resize(static_cast<std::size_t>(s) + 1);
      val.resize(nodes.size(), 0.0);
      dirty.resize(nodes.size(), 1);
    }
    return nodes[s];
  }

  /// Throws Stopped once the wall-clock budget is used up (search() turns it into
  /// SearchBudgetExceeded or the anytime result).
  void check_time() const;

  /// The most likely outcome of choice @p a of expanded state @p s (the first of equally likely
  /// ones): the next state of the nominal path.
  StateId most_likely_successor(StateId s, std::int32_t a) const {
    const auto k = nodes[s].cbeg + static_cast<std::uint32_t>(a);
    auto best = tbeg[k];
    for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t)
      if (tp[t] > tp[best]) best = t;
    return tt[best];
  }

  /// SearchOptions::progress, once progress_interval_s has passed since the last report.
  void report_progress() const;
  /// The state the search started from (SearchProgress::lower_bound), and the time of the next report.
  StateId root = 0;
  mutable std::chrono::steady_clock::time_point next_progress{};
  /// SolveOptions::interrupt, polled wherever the budgets are checked (check_time).
  mutable detail::InterruptPoll interrupt;
  /// What the search is doing, and the runs finished in the Rollouts phase (SearchProgress).
  SearchPhase phase = SearchPhase::Search;
  std::size_t runs_done = 0;

  /// After a stop: throws IncumbentTimeUp once incumbent_time_limit_s is used up. Checked before
  /// every heuristic evaluation and expansion, since one lookahead step can take seconds on a
  /// large task (ippc2008 rectangle-tireworld p15: seconds per LM-cut evaluation).
  /// Inside a Stage, also throws StageTimeUp once the stage's share is used up: one lookahead
  /// decision evaluates the heuristic on every successor, which can take the whole budget
  /// (ippc2006 zenotravel p11: one decision, over a second), so a stage checks its share there.
  void check_incumbent_time() const {
    interrupt(opt.interrupt);
    if (so.progress) report_progress();
    if (!incumbent_timed) return;
    const auto now = std::chrono::steady_clock::now();
    if (now > incumbent_deadline) throw IncumbentTimeUp{};
    if (stage_timed && now > stage_deadline) throw StageTimeUp{};
  }
  bool stage_timed = false;
  std::chrono::steady_clock::time_point stage_deadline{};
  /// A stage of what follows a stop, ending at @p until (when @p timed): check_incumbent_time()
  /// throws StageTimeUp past it. What a stage interrupted leaves is consistent: a state's
  /// heuristic value and lookahead decision are recorded only once computed, and an
  /// interrupted expansion leaves the state unexpanded: a later stage expands it again in full
  /// (the partial transitions stay unused; only the backup flags of the search see them).
  struct Stage {
    Search& S;
    Stage(Search& s, bool timed, std::chrono::steady_clock::time_point until) : S(s) {
      S.stage_timed = timed;
      S.stage_deadline = until;
    }
    ~Stage() { S.stage_timed = false; }
    Stage(const Stage&) = delete;
    Stage& operator=(const Stage&) = delete;
  };

  void note_heuristic(StateId s, double raw) {
    if (raw != kInf) return;
    if (s >= relaxed_dead.size()) relaxed_dead.resize(static_cast<std::size_t>(s) + 1, 0);
    relaxed_dead[s] = 1;
  }

  /// Heuristic value of @p s clamped to the dead-end penalty: min(h, D) is a lower bound in
  /// Penalty mode (a run either reaches the goal, costing >= h, or enters a dead end, costing
  /// >= D); h = +inf (relaxed dead end) becomes exactly D.
  double heuristic(StateId s);
  /// Sets the true heuristic of a state generated with a placeholder bound.
  void evaluate(StateId s);
  /// Generates @p s. With @p lazy, the heuristic is not computed: the state gets the lower bound
  /// @p bound (cost units) until it is about to be expanded; @p parent / @p action say where
  /// the bound comes from (for value_from).
  void generate(StateId s, bool lazy = false, double bound = 0, StateId parent = Node::kNoParent,
                std::uint32_t action = 0);
  void expand(StateId s);

  bool terminal(StateId s) const {
    const Node& n = nodes[s];
    return n.goal || (n.status == 2 && n.cbeg == n.cend);
  }

  double q(std::uint32_t k) {
    updates += tbeg[k + 1] - tbeg[k];
    return q_over(val.data(), k);
  }
  /// Q of choice @p k with the successors valued by @p v (internal units). In the header: the
  /// capped lower bound's sweeps (search_verify.cpp) call it once per choice.
  double q_over(const double* v, std::uint32_t k) const {
    const auto b = tbeg[k], e = tbeg[k + 1];
    if (!log_mode) {
      double acc = 0;
      for (auto t = b; t < e; ++t) acc += tp[t] * (tc[t] + v[tt[t]]);
      return acc;
    }
    // tw = ln p + lambda c, precomputed per transition
    if (e - b == 1) return tw[b] + v[tt[b]];  // ln(e^x) = x: no exp/log round trip
    double mx = -kInf;
    for (auto t = b; t < e; ++t) mx = std::max(mx, tw[t] + v[tt[t]]);
    if (!(mx < kInf)) return kInf;
    double sum = 0;
    for (auto t = b; t < e; ++t) sum += std::exp(tw[t] + v[tt[t]] - mx);
    return mx + std::log(sum);
  }

  // ------------------------------------------------------------ a lower bound capped at D
  // (search_verify.cpp)
  /// Whether the search's values may overstate the optimum: an expanded state valued above D
  /// that is not proven to reach the goal may be a dead end the search has not recognised (its
  /// value then counts the steps taken inside the dead region on top of D, while under the
  /// penalty semantics such a state is terminal at exactly D), or a dead-end check ran out.
  bool values_may_overstate() const;

  /// Budget of capped_lower_bound(): sweeps and transitions backed up (deterministic; every
  /// iterate is a sound bound, so stopping early only loosens it).
  static constexpr std::size_t kCappedSweeps = 10'000;
  static constexpr std::uint64_t kCappedUpdates = 200'000'000;

  /// A lower bound on the optimum at @p s0 (criterion units) that holds whether or not the
  /// states the search values above D are dead: value iteration of the capped operator
  /// min(D, T) over the expanded states, from their heuristic bounds (unexpanded states at
  /// theirs, terminals exact), latest expanded first; states proven to reach the goal are not
  /// capped. The optimum V* satisfies min(D, T V*) <= V* (a dead state is terminal at D;
  /// elsewhere V* = T V*), so iterates from bounds below V* stay below it, and the iteration may
  /// stop at any sweep: after kCappedSweeps sweeps, kCappedUpdates transitions, or at
  /// @p deadline when @p timed.
  double capped_lower_bound(StateId s0, bool timed = false, std::chrono::steady_clock::time_point deadline = {}) const;

  /// Greedy choice of expanded non-terminal @p s and its Q value. Ties within a relative 1e-9
  /// keep the previous choice (then the lowest index): floating-point noise in equal Q values
  /// must not make the greedy graph wander across equivalent branches.
  std::uint32_t select(StateId s, double& bv);
  /// Bellman backup; returns the residual and sets best (global choice index).
  double backup(StateId s, std::uint32_t& best);
  std::uint32_t greedy(StateId s) {
    double bv;
    return select(s, bv);
  }

  // ------------------------------------------------------------ ILAO*
  /// One depth-first pass over the greedy graph; returns expansions; max residual in res.
  std::size_t ilao_pass(StateId s0, double& res);

  // ------------------------------------------------------------ LRTDP
  double residual(StateId s);
  bool check_solved(StateId s, double eps);
  void lrtdp_trial(StateId s0, std::mt19937_64& rng, double eps);

  // ------------------------------------------------------------ anytime: the incumbent
  // (search_anytime.cpp) After a stop the search's values are frozen, and the incumbent is one
  // stationary policy that does not depend on the order in which states are visited afterwards:
  // on the states expanded at the stop, the greedy choice on the values then; elsewhere, decided
  // on the first visit by a one-step lookahead (expand, then the greedy choice on Q with each
  // successor valued by max(its value at the stop, h)), memoized. Both value sources are
  // per-state facts (the lazy placeholders of states generated later would depend on which
  // parent came first, so they are not used).
  std::vector<std::int32_t> chosen;  // per model state: action index, -1 none, kUndetermined
  std::vector<std::uint8_t> frozen;  // expanded (or a goal) when the search stopped
  std::vector<double> vstop;         // value (internal units) at the stop, of the states then generated
  std::vector<double> hpure;         // h(s) clamped to D (cost units), NaN until computed
  std::size_t online_expansions = 0;

  std::int32_t chosen_of(StateId s) const { return s < chosen.size() ? chosen[s] : kUndetermined; }
  bool was_frozen(StateId s) const { return s < frozen.size() && frozen[s]; }

  void freeze();
  void keep_pure_h(StateId s, double v) {
    if (s >= hpure.size()) hpure.resize(static_cast<std::size_t>(s) + 1, std::numeric_limits<double>::quiet_NaN());
    hpure[s] = v;
  }
  /// h(s) clamped to D, computed once per state (marks relaxed dead ends).
  double pure_h(StateId s);
  /// The lookahead's value of successor @p t (internal units): its value at the stop where it
  /// was expanded then, else the largest of its value at the stop (generated then), h and the
  /// cheapest step (step_floor).
  double look_value(StateId t);
  /// A lower bound on look_value(t) that computes no heuristic: the same terms without h
  /// (h itself where it is known already).
  double look_floor(StateId t) const;
  /// Q of choice @p k valued by @p value (look_value or look_floor), internal units.
  template <class Value>
  double look_q(std::uint32_t k, Value value);

  /// A state a run ends in at cost D: no actions, proven dead, or +infinite heuristic.
  bool known_dead(StateId s) const {
    if (s < reach.size() && reach[s] == 2) return true;
    if (s < relaxed_dead.size() && relaxed_dead[s]) return true;
    return s < nodes.size() && !nodes[s].goal && nodes[s].status == 2 && nodes[s].cbeg == nodes[s].cend;
  }

  /// Whether a run entering @p s ends there at cost D (computes h of states decided online
  /// first, so that a relaxed dead end is recognised on the first visit as on later ones).
  bool ends_dead(StateId s) {
    if (!was_frozen(s) && !nodes[s].goal) pure_h(s);
    return known_dead(s);
  }

  /// The incumbent's action at @p s (a generated state), deciding it by lookahead if needed.
  /// @throws StateLimitExceeded when the lookahead would pass SearchOptions::state_limit.
  std::int32_t policy_at(StateId s) {
    const std::int32_t c = chosen_of(s);
    return c != kUndetermined ? c : decide_by_lookahead(s);
  }
  /// policy_at() of a state not decided yet: expands it, chooses, memoizes.
  std::int32_t decide_by_lookahead(StateId s);

  /// Breadth-first over the incumbent's reachable states from @p s0. With @p decide, undecided
  /// states are decided by lookahead (at most @p limit of them, and not past @p deadline when it
  /// is set); returns whether every reached state is decided (or ends the run).
  bool closure_decided(StateId s0, bool decide, std::size_t limit, std::chrono::steady_clock::time_point deadline,
                       bool use_deadline);

  /// Samples the outcome of choice @p k with the uniform draw @p u in [0, 1).
  std::uint64_t sample(std::uint32_t k, double u) const {
    double acc = 0;
    for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) {
      acc += tp[t];
      if (u < acc) return t;
    }
    return tbeg[k + 1] - 1;
  }

  // ------------------------------------------------------------ envelope verification
  // (search_verify.cpp)
  struct Envelope {
    ExplicitMdp mdp;
    std::vector<StateId> model_of;      // env id -> model id (last entry: pseudo goal)
    std::vector<std::uint32_t> env_of;  // model id -> env id
    std::vector<std::uint32_t> first_choice;  // model-level choice offset per env state
  };
  /// The envelope as an explicit MDP: expanded states with their choices, tips terminal at cost
  /// h (one choice into a pseudo goal).
  Envelope envelope();
};

/// x with 6 significant digits, and an interval as "[low, high]" (result messages).
std::string fmt(double x);
std::string fmt(const ConfidenceInterval& ci);

/// Fills the policy fields of @p out from the Markov chain of @p pol (model action per state).
void fill_chain(ImplicitModel& model, const std::function<int(StateId)>& pol, std::size_t state_limit,
                SearchResult& out);

/// What one envelope verification decided (search_verify.cpp).
enum class Verdict {
  Certified,   ///< the envelope's policy reaches no tip: sol holds the certified result
  Infeasible,  ///< even the relaxed envelope has no finite-utility policy
  Continue,    ///< the search goes on (tips expanded, dead regions reset, or more sweeps needed)
};

/// One verification of the envelope of @p S: solves it exactly (into @p env, @p sol) with at most
/// @p verify_sweeps sweeps (raised when hit), checks states valued above the dead-end penalty
/// for dead regions, and expands the tips the envelope's policy reaches.
/// @throws Stopped when the search's time budget runs out.
Verdict verify_envelope(Search& S, std::size_t& verify_sweeps, Search::Envelope& env, SolveResult& sol);

/// The result of a search stopped by @p by with SearchOptions::anytime (search_anytime.cpp).
SearchResult anytime_result(Search& S, StateId s0, StopReason by);

}  // namespace riskplan::mdp::search_impl
