#include "riskplan/mdp/search.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "detail.hpp"
#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/evaluate.hpp"

namespace riskplan::mdp {

namespace {

using detail::kInf;

/// Why a search stopped at a budget (thrown inside the search, caught by search()).
struct Stopped {
  const char* by;
};
/// SearchOptions::incumbent_time_limit_s ran out (thrown after a stop, caught in anytime_result).
struct IncumbentTimeUp {};
/// The share of the incumbent budget of one stage after a stop (the closure completion, the
/// nominal-path check, the first plan search, the replanner's first runs) ran out; thrown
/// inside the stage (Search::Stage), caught where the stage ends.
struct StageTimeUp {};
constexpr const char* kByTime = "time limit";
/// Share of SearchOptions::incumbent_time_limit_s the closure completion may use. On the IPPC
/// corpus (2 s budget, 1 s after the stop) the completions that succeed take at most 0.13 s;
/// the others used to spend half the budget, which the replanner and its runs need.
constexpr double kCompletionShare = 0.25;
constexpr const char* kByExpansions = "expansion limit";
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

  Search(ImplicitModel& m, const Heuristic& hh, const SolveOptions& o, const SearchOptions& s)
      : model(m), h(hh), opt(o), so(s), log_mode(o.gamma < 1.0), lambda(o.gamma < 1.0 ? -std::log(o.gamma) : 1.0) {
    step_floor = std::max(0.0, m.min_transition_cost());
    if (const auto* b = hh.target<BoundedHeuristic>()) bounded = b->impl.get();
    // The per-state arrays are indexed by model StateId, and a model searched before (a sweep's
    // earlier gammas) numbers its states far beyond what one search generates: without a
    // reservation they regrow (and copy) a dozen times per search. Capped: reserving does not
    // touch the memory, but a huge model must not reserve gigabytes.
    const std::size_t known = std::min<std::size_t>(m.num_states(), std::size_t{1} << 20);
    nodes.reserve(known);
    val.reserve(known);
    dirty.reserve(known);
    in_head.reserve(known);
  }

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
  void make_dead_end(StateId s) {
    Node& n = node(s);
    if (n.status == 0) {
      n.status = 1;
      ++generated;
    }
    n.evaluated = true;
    n.status = 2;
    n.cbeg = n.cend = static_cast<std::uint32_t>(tbeg.size() - 1);
    n.h = opt.dead_end_penalty;
    set_val(s, scale() * opt.dead_end_penalty);
  }

  /// Whether no goal is reachable from @p s (then every state explored is marked dead).
  bool dead_region(StateId s) {
    std::uint8_t& r0 = reach_of(s);
    if (r0 == 1 || r0 == 3) return false;
    if (r0 == 2) return true;
    std::vector<StateId> queue{s};
    std::vector<std::uint8_t> seen;
    auto mark = [&](StateId x) {
      if (x >= seen.size()) seen.resize(static_cast<std::size_t>(x) + 1, 0);
      if (seen[x]) return false;
      seen[x] = 1;
      return true;
    };
    mark(s);
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const StateId x = queue[i];
      if (model.is_goal(x) || reach_of(x) == 1) {
        reach_of(s) = 1;
        return false;
      }
      if (reach_of(x) == 2) continue;
      if (queue.size() > std::min<std::size_t>(so.state_limit, kDeadRegionLimit)) {
        inconclusive = true;
        reach_of(s) = 3;
        return false;
      }
      if ((i & 1023) == 0) check_time();
      const std::size_t na = model.num_actions(x);
      for (std::size_t a = 0; a < na; ++a) {
        model.outcomes(x, a, rbuf);
        for (const auto& o : rbuf)
          if (o.probability > 0 && mark(o.target)) queue.push_back(o.target);
      }
    }
    for (const StateId x : queue) reach_of(x) = 2;
    return true;
  }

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
  void check_time() const {
    if (!stop_checks) {
      check_incumbent_time();
      return;
    }
    if (so.progress) report_progress();
    if (!(so.time_limit_s > 0) || !time_checks) return;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() <= so.time_limit_s) return;
    throw Stopped{kByTime};
  }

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
  void report_progress() const {
    const auto now = std::chrono::steady_clock::now();
    if (now < next_progress) return;
    next_progress = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(so.progress_interval_s));
    SearchProgress p;
    p.elapsed_s = std::chrono::duration<double>(now - started).count();
    p.states_expanded = expanded;
    p.states_generated = generated;
    p.lower_bound = root < val.size() ? val[root] / scale() : 0.0;
    p.phase = phase;
    p.lookahead_expansions = online_expansions;
    if (phase == SearchPhase::Rollouts) {
      p.runs_done = runs_done;
      p.runs_requested = so.rollouts;
    }
    so.progress(p);
  }
  /// The state the search started from (SearchProgress::lower_bound), and the time of the next report.
  StateId root = 0;
  mutable std::chrono::steady_clock::time_point next_progress{};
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
  double heuristic(StateId s) {
    try {
      check_time();
    } catch (...) {  // Stopped or IncumbentTimeUp
      nodes[s].evaluated = false;  // its h was not computed: the anytime lookahead computes it
      throw;
    }
    const double raw = h(s);
    note_heuristic(s, raw);
    if (!stop_checks) keep_pure_h(s, std::min(raw, opt.dead_end_penalty));  // for the lookahead (pure_h)
    return std::min(raw, opt.dead_end_penalty);
  }

  /// Sets the true heuristic of a state generated with a placeholder bound.
  void evaluate(StateId s) {
    Node& n = nodes[s];
    if (n.evaluated) return;
    check_time();
    n.evaluated = true;
    double hv;
    // After the stop, by value (which may take a symmetric state's value): no expansion then
    // needs the landmarks value_from would inherit (see expand).
    if (bounded && n.parent != Node::kNoParent && stop_checks) {
      const double raw = bounded->value_from(s, n.parent, n.parent_action);
      note_heuristic(s, raw);
      hv = std::min(raw, opt.dead_end_penalty);
    } else {
      hv = heuristic(s);
    }
    n.h = std::max(n.h, hv);
    set_val(s, std::max(val[s], scale() * n.h));
  }

  /// Generates @p s. With @p lazy, the heuristic is not computed: the state gets the lower bound
  /// @p bound (cost units) until it is about to be expanded; @p parent / @p action say where
  /// the bound comes from (for value_from).
  void generate(StateId s, bool lazy = false, double bound = 0, StateId parent = Node::kNoParent,
                std::uint32_t action = 0) {
    Node& n = node(s);
    if (n.status != 0) {
      if (n.status == 1 && !n.evaluated && lazy && bound > n.h) {  // a tighter placeholder
        n.h = std::min(bound, opt.dead_end_penalty);
        set_val(s, std::max(val[s], scale() * n.h));
        n.parent = parent;
        n.parent_action = action;
      }
      if (n.status == 1 && !n.evaluated && !lazy) evaluate(s);
      return;
    }
    n.status = 1;
    ++generated;
    n.goal = model.is_goal(s);
    n.parent = parent;
    n.parent_action = action;
    const double fl = n.goal || !so.lower_floor || s >= so.lower_floor->size() ? std::numeric_limits<double>::quiet_NaN()
                                                                               : (*so.lower_floor)[s];
    n.evaluated = n.goal || !lazy;
    n.h = n.goal ? 0.0 : lazy ? std::min(step_floor > 0 ? std::max(bound, step_floor) : bound, opt.dead_end_penalty) : heuristic(s);
    if (!std::isnan(fl)) n.h = std::max(n.h, std::min(fl, opt.dead_end_penalty));
    set_val(s, scale() * n.h);
    if (!n.goal && s < reach.size() && reach[s] == 2) make_dead_end(s);
  }

  void expand(StateId s) {
    if (nodes[s].status == 2 || nodes[s].goal) return;
    if (expanded >= so.state_limit)
      throw StateLimitExceeded(so.state_limit, "raise SearchOptions.state_limit or use a more informed heuristic");
    if (stop_checks && so.expansion_limit > 0 && expanded >= so.expansion_limit) throw Stopped{kByExpansions};
    // Every expansion: on large tasks one expansion (its successors' heuristic) can take a
    // good fraction of a second, so a sparser check would overrun the budget by far.
    check_time();
    evaluate(s);
    ++expanded;
    const std::size_t na = model.num_actions(s);
    const auto cb = static_cast<std::uint32_t>(tbeg.size() - 1);
    for (std::size_t a = 0; a < na; ++a) {
      model.outcomes(s, a, buf);
      for (const auto& o : buf) {
        if (!(o.probability > 0)) continue;
        tt.push_back(o.target);
        tp.push_back(o.probability);
        tw.push_back(log_mode ? std::log(o.probability) + lambda * o.cost : 0.0);
        tc.push_back(o.cost);
        tsrc.push_back(s);
        if (o.target >= in_head.size()) in_head.resize(static_cast<std::size_t>(o.target) + 1, kNoEdge);
        in_next.push_back(in_head[o.target]);
        in_head[o.target] = tt.size() - 1;
      }
      tbeg.push_back(tt.size());
    }
    // Successors through a choice whose only outcome other than s itself is t get the
    // placeholder h(s) - E[c]/(1 - q) (q: probability of staying in s): V(s) <= Q(s, a) =
    // E[c] + q V(s) + (1 - q) V(t) gives V(t) >= V(s) - E[c]/(1 - q) >= h(s) - E[c]/(1 - q), and
    // W >= lambda E[C] for gamma < 1. Their heuristic is computed only when they are about to be
    // expanded. Other successors get their heuristic now.
    const double hs = nodes[s].h;
    // After the stop (the lookahead of the runs and of the closure completion) no placeholder
    // is read: the lookahead values successors by their heuristic (look_value), so landmark
    // bounds, which need an LM-cut of s itself where its value came from a symmetric state's,
    // would be computed for nothing. The placeholders are then 0 (and the bounds below).
    if (bounded && stop_checks) bounded->successor_bounds(s, sbound);
    else if (bounded) sbound.assign(na, 0.0);
    for (auto k = cb; k < tbeg.size() - 1; ++k) {
      if (bounded) {  // every successor lazily, with the larger of both bounds
        const double lb = sbound[k - cb];
        for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) {
          if (tt[t] == s) continue;
          double b = lb;
          if (tbeg[k + 1] - tbeg[k] == 1) b = std::max(b, hs - tc[t]);
          generate(tt[t], true, b, s, k - cb);
        }
        continue;
      }
      StateId other = s;
      bool single = true;
      double stay = 0, ec = 0, a_stay = 0, b_other = 0;
      for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) {
        ec += tp[t] * tc[t];
        const double w = log_mode ? tp[t] * std::exp(lambda * tc[t]) : 0.0;
        if (tt[t] == s) {
          stay += tp[t];
          a_stay += w;
        } else {
          b_other += w;
          if (other == s) other = tt[t];
          else if (tt[t] != other) single = false;
        }
      }
      if (other == s) continue;  // a pure self-loop
      // gamma < 1: W(s) <= log(A e^W(s) + B e^W(t)) with A, B the e^{lambda c}-weighted masses
      // of staying and of reaching t, so W(t) >= W(s) + log((1 - A) / B) (when A < 1).
      if (single && stay < 1 && (!log_mode || a_stay < 1)) {
        generate(other, true, log_mode ? hs + std::log((1 - a_stay) / b_other) / lambda : hs - ec / (1 - stay));
      } else {
        for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t)
          if (tt[t] != s) generate(tt[t]);
      }
    }
    Node& n = nodes[s];  // generate() may have reallocated
    n.status = 2;
    n.cbeg = cb;
    n.cend = static_cast<std::uint32_t>(tbeg.size() - 1);
    if (n.cbeg == n.cend) set_val(s, scale() * opt.dead_end_penalty);  // dead end (its predecessors see it)
    dirty[s] = 1;  // new choices
  }

  bool terminal(StateId s) const {
    const Node& n = nodes[s];
    return n.goal || (n.status == 2 && n.cbeg == n.cend);
  }

  double q(std::uint32_t k) {
    updates += tbeg[k + 1] - tbeg[k];
    return q_over(val.data(), k);
  }
  /// Q of choice @p k with the successors valued by @p v (internal units).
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
  /// Whether the search's values may overstate the optimum: an expanded state valued above D
  /// that is not proven to reach the goal may be a dead end the search has not recognised (its
  /// value then counts the steps taken inside the dead region on top of D, while under the
  /// penalty semantics such a state is terminal at exactly D), or a dead-end check ran out.
  bool values_may_overstate() const {
    if (inconclusive) return true;
    const double cap = scale() * opt.dead_end_penalty * (1 + 1e-12);
    for (StateId x = 0; x < nodes.size(); ++x) {
      const Node& n = nodes[x];
      if (n.status == 2 && !terminal(x) && val[x] > cap && !(x < reach.size() && reach[x] == 1)) return true;
    }
    return false;
  }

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
  double capped_lower_bound(StateId s0, bool timed = false,
                            std::chrono::steady_clock::time_point deadline = {}) const {
    const double cap = scale() * opt.dead_end_penalty;
    std::vector<double> lv(nodes.size(), 0.0);
    std::vector<StateId> order;
    for (StateId x = 0; x < nodes.size(); ++x) {
      const Node& n = nodes[x];
      if (n.status == 0 || n.goal) continue;
      if (terminal(x)) {
        lv[x] = val[x];  // a dead end: exactly D
        continue;
      }
      lv[x] = scale() * n.h;
      if (n.status == 2) order.push_back(x);
    }
    std::reverse(order.begin(), order.end());
    std::uint64_t used = 0;
    for (std::size_t sweep = 0; sweep < kCappedSweeps && used < kCappedUpdates; ++sweep) {
      if (timed && std::chrono::steady_clock::now() > deadline) break;
      double change = 0;
      for (const StateId x : order) {
        const Node& n = nodes[x];
        double best = kInf;
        for (auto k = n.cbeg; k < n.cend; ++k) best = std::min(best, q_over(lv.data(), k));
        used += tbeg[n.cend] - tbeg[n.cbeg];
        const bool live = x < reach.size() && reach[x] == 1;  // proven to reach the goal: not dead
        const double v = live ? best : std::min(cap, best);
        if (v > lv[x]) {
          change = std::max(change, v - lv[x]);
          lv[x] = v;
        }
      }
      if (change <= 1e-12 * std::max(1.0, std::abs(lv[s0]))) break;
    }
    return lv[s0] / scale();
  }

  /// Greedy choice of expanded non-terminal @p s and its Q value. Ties within a relative 1e-9
  /// keep the previous choice (then the lowest index): floating-point noise in equal Q values
  /// must not make the greedy graph wander across equivalent branches.
  std::uint32_t select(StateId s, double& bv) {
    Node& n = nodes[s];
    bv = kInf;
    std::uint32_t best = n.cbeg;
    double prev = kInf;
    const std::uint32_t cb = n.cbeg, ce = n.cend, nb = n.best;
    qbuf.resize(ce - cb);
    // q() inlined for the common cases (same arithmetic, so the same values): a choice with one
    // transition in log mode, and every choice in cost mode; q() does the log-sum-exp ones.
    const std::uint64_t* tb = tbeg.data();
    const StateId* tgt = tt.data();
    const double* vp = val.data();
    const double* wp = tw.data();
    const double* pp = tp.data();
    const double* cp = tc.data();
    double* qs = qbuf.data();
    std::uint64_t upd = 0;
    for (auto k = cb; k < ce; ++k) {
      const auto b = tb[k], e = tb[k + 1];
      double x;
      if (!log_mode) {
        upd += e - b;
        x = 0;
        for (auto t = b; t < e; ++t) x += pp[t] * (cp[t] + vp[tgt[t]]);
      } else if (e - b == 1) {
        upd += 1;
        x = wp[b] + vp[tgt[b]];
      } else {
        x = q(k);
      }
      qs[k - cb] = x;
      if (k == nb) prev = x;
      if (x < bv) {
        bv = x;
        best = k;
      }
    }
    updates += upd;
    if (std::isfinite(bv)) {
      const double tol = 1e-9 * std::max(1.0, std::abs(bv));
      if (n.best >= n.cbeg && n.best < n.cend && prev <= bv + tol) {
        best = n.best;
      } else {
        for (auto k = n.cbeg; k < best; ++k)
          if (qbuf[k - n.cbeg] <= bv + tol) { best = k; break; }
      }
    }
    n.best = best;
    return best;
  }

  /// Bellman backup; returns the residual and sets best (global choice index).
  double backup(StateId s, std::uint32_t& best) {
    Node& n = nodes[s];
    best = n.cbeg;
    if (terminal(s) || n.status != 2) return 0;
    // Nothing a backup of s reads (its value and choices, its successors' values) changed since
    // its last backup: that backup left s at its fixed point (select() keeps its own choice on
    // the same Q values, max(bv, v) = v), so this one would change nothing, with residual 0.
    // ILAO* passes back up every state of the greedy graph on the way down and again on the
    // way up, most of them with nothing changed in between.
    if (!dirty[s]) {
      best = n.best;
      return 0;
    }
    double bv;
    best = select(s, bv);
    // Monotone lower bounds: never decrease (the envelope solve may have raised values).
    const double nv = std::max(bv, val[s]);
    const double res = std::isfinite(nv) ? std::abs(nv - val[s]) : (val[s] == kInf ? 0 : kInf);
    const bool changed = std::memcmp(&nv, &val[s], sizeof nv) != 0;
    if (changed) val[s] = nv;
    if (!std::isnan(nv)) dirty[s] = 0;
    if (changed) mark_predecessors(s);  // after the reset: a self-loop makes s dirty again
    return res;
  }

  std::uint32_t greedy(StateId s) {
    double bv;
    return select(s, bv);
  }

  // ------------------------------------------------------------ ILAO*
  /// One depth-first pass over the greedy graph; returns expansions; max residual in res.
  std::size_t ilao_pass(StateId s0, double& res) {
    ++pass;
    std::size_t exp = 0;
    res = 0;
    struct Frame {
      StateId s;
      std::uint32_t k;
      std::uint64_t t;
    };
    std::vector<Frame> stack;
    auto enter = [&](StateId s) {
      nodes[s].mark = pass;
      if (nodes[s].goal) return;
      if (nodes[s].status != 2) {
        ++exp;
        if (!nodes[s].evaluated) {
          // A placeholder tip: compute its heuristic; expand it only if that does not raise its
          // value (otherwise the greedy graph may well move away from it).
          const double before = val[s];
          evaluate(s);
          if (val[s] > before + 1e-9 * std::max(1.0, std::abs(before))) return;
        }
        const double v_before = val[s];
        expand(s);
        std::uint32_t b;
        res = std::max(res, backup(s, b));
        // SearchOptions::deep_passes: while the backup does not raise the new state's value,
        // go on into its greedy successors in this pass.
        if (so.deep_passes && !terminal(s) && val[s] <= v_before + 1e-9 * std::max(1.0, std::abs(v_before)))
          stack.push_back({s, b, tbeg[b]});
        return;
      }
      if (terminal(s)) return;
      std::uint32_t b;
      res = std::max(res, backup(s, b));
      stack.push_back({s, b, tbeg[b]});
    };
    enter(s0);
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.t < tbeg[f.k + 1]) {
        const StateId x = tt[f.t++];
        if (nodes[x].mark != pass) enter(x);
        continue;
      }
      const StateId s = f.s;
      stack.pop_back();
      std::uint32_t b;
      res = std::max(res, backup(s, b));
    }
    return exp;
  }

  // ------------------------------------------------------------ LRTDP
  double residual(StateId s) {
    if (terminal(s) || nodes[s].status != 2) return 0;
    double bv = kInf;
    for (auto k = nodes[s].cbeg; k < nodes[s].cend; ++k) bv = std::min(bv, q(k));
    bv = std::max(bv, val[s]);
    return std::isfinite(bv) ? std::abs(bv - val[s]) : 0.0;
  }

  bool check_solved(StateId s, double eps) {
    bool rv = true;
    std::vector<StateId> open, closed;
    ++pass;
    if (!nodes[s].solved) { open.push_back(s); nodes[s].mark = pass; }
    while (!open.empty()) {
      const StateId x = open.back();
      open.pop_back();
      closed.push_back(x);
      if (nodes[x].goal || terminal(x)) continue;
      if (nodes[x].status != 2) { expand(x); rv = false; continue; }
      if (residual(x) > eps) { rv = false; continue; }
      const auto k = greedy(x);
      for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) {
        const StateId y = tt[t];
        if (!nodes[y].solved && nodes[y].mark != pass) {
          nodes[y].mark = pass;
          open.push_back(y);
        }
      }
    }
    if (rv) {
      for (StateId x : closed) nodes[x].solved = true;
    } else {
      for (auto it = closed.rbegin(); it != closed.rend(); ++it) {
        std::uint32_t b;
        backup(*it, b);
      }
    }
    return rv;
  }

  void lrtdp_trial(StateId s0, std::mt19937_64& rng, double eps) {
    std::vector<StateId> visited;
    StateId s = s0;
    const std::size_t max_depth = 100000;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    while (!nodes[s].solved && visited.size() < max_depth) {
      visited.push_back(s);
      if (nodes[s].goal) break;
      if (nodes[s].status != 2) expand(s);
      if (terminal(s)) break;
      std::uint32_t b;
      backup(s, b);
      const auto k = greedy(s);
      double r = u(rng), acc = 0;
      StateId next = tt[tbeg[k + 1] - 1];
      for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) {
        acc += tp[t];
        if (r < acc) { next = tt[t]; break; }
      }
      s = next;
    }
    while (!visited.empty()) {
      const StateId x = visited.back();
      visited.pop_back();
      if (!check_solved(x, eps)) break;
    }
  }

  // ------------------------------------------------------------ anytime: the incumbent
  // After a stop the search's values are frozen, and the incumbent is one stationary policy that
  // does not depend on the order in which states are visited afterwards: on the states expanded
  // at the stop, the greedy choice on the values then; elsewhere, decided on the first visit by
  // a one-step lookahead (expand, then the greedy choice on Q with each successor valued by
  // max(its value at the stop, h)), memoized. Both value sources are per-state facts (the lazy
  // placeholders of states generated later would depend on which parent came first, so they are
  // not used).
  std::vector<std::int32_t> chosen;  // per model state: action index, -1 none, kUndetermined
  std::vector<std::uint8_t> frozen;  // expanded (or a goal) when the search stopped
  std::vector<double> vstop;         // value (internal units) at the stop, of the states then generated
  std::vector<double> hpure;         // h(s) clamped to D (cost units), NaN until computed
  std::size_t online_expansions = 0;

  std::int32_t chosen_of(StateId s) const { return s < chosen.size() ? chosen[s] : kUndetermined; }
  bool was_frozen(StateId s) const { return s < frozen.size() && frozen[s]; }

  void freeze() {
    chosen.assign(nodes.size(), kUndetermined);
    frozen.assign(nodes.size(), 0);
    vstop.resize(nodes.size());
    for (StateId s = 0; s < nodes.size(); ++s) {
      vstop[s] = nodes[s].status != 0 ? val[s] : 0.0;
      if (nodes[s].goal) {
        chosen[s] = -1;
        frozen[s] = 1;
      } else if (nodes[s].status == 2) {
        frozen[s] = 1;
        chosen[s] = terminal(s) ? -1 : static_cast<std::int32_t>(greedy(s) - nodes[s].cbeg);
      }
    }
  }

  void keep_pure_h(StateId s, double v) {
    if (s >= hpure.size()) hpure.resize(static_cast<std::size_t>(s) + 1, std::numeric_limits<double>::quiet_NaN());
    hpure[s] = v;
  }

  /// h(s) clamped to D, computed once per state (marks relaxed dead ends).
  double pure_h(StateId s) {
    if (s >= hpure.size()) hpure.resize(static_cast<std::size_t>(s) + 1, std::numeric_limits<double>::quiet_NaN());
    if (std::isnan(hpure[s])) {
      check_incumbent_time();
      const double raw = node(s).goal ? 0.0 : h(s);
      note_heuristic(s, raw);
      hpure[s] = std::min(raw, opt.dead_end_penalty);
    }
    return hpure[s];
  }

  /// The lookahead's value of successor @p t (internal units): its value at the stop where it
  /// was expanded then, else the largest of its value at the stop (generated then), h and the
  /// cheapest step (step_floor).
  double look_value(StateId t) {
    if (nodes[t].goal) return 0.0;
    if (was_frozen(t)) return vstop[t];  // expanded at the stop: its value then is >= h
    return std::max(look_floor(t), scale() * pure_h(t));
  }
  /// A lower bound on look_value(t) that computes no heuristic: the same terms without h
  /// (h itself where it is known already).
  double look_floor(StateId t) const {
    if (nodes[t].goal) return 0.0;
    if (was_frozen(t)) return vstop[t];
    double v = scale() * std::min(step_floor, opt.dead_end_penalty);
    if (t < vstop.size() && nodes[t].status != 0) v = std::max(v, vstop[t]);
    if (t < hpure.size() && !std::isnan(hpure[t])) v = std::max(v, scale() * hpure[t]);
    return v;
  }
  /// Q of choice @p k valued by @p value (look_value or look_floor), internal units.
  template <class Value>
  double look_q(std::uint32_t k, Value value) {
    if (!log_mode) {
      double x = 0;
      for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) x += tp[t] * (tc[t] + value(tt[t]));
      return x;
    }
    double mx = -kInf;
    for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) mx = std::max(mx, tw[t] + value(tt[t]));
    if (!(mx < kInf)) return kInf;
    double sum = 0;
    for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) sum += std::exp(tw[t] + value(tt[t]) - mx);
    return mx + std::log(sum);
  }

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
    if (c != kUndetermined) return c;
    std::int32_t a = -1;
    if (!nodes[s].goal) {
      if (nodes[s].status != 2) {
        expand(s);
        ++online_expansions;
      }
      if (!terminal(s)) {
        // Greedy on Q with look_value; ties (relative 1e-9) go to the lowest action index.
        // Branch and bound: the choices in the order of their Q on look_floor (a lower bound
        // that evaluates no heuristic), and none whose bound exceeds the best Q found (plus the
        // tie tolerance) is valued, as it cannot be chosen: the choice is the one a valuation of
        // every choice makes, with fewer heuristic evaluations where some successor is a goal or
        // valued already (ippc2008 rectangle-tireworld p15: 3,600 teleports, one into the goal).
        const auto cb = nodes[s].cbeg, ce = nodes[s].cend;
        const std::size_t nc = ce - cb;
        std::vector<double> lbq(nc), qs(nc, kInf);
        std::vector<std::uint32_t> order(nc);
        for (std::uint32_t i = 0; i < nc; ++i) {
          lbq[i] = look_q(cb + i, [this](StateId t) { return look_floor(t); });
          order[i] = i;
        }
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return lbq[x] < lbq[y]; });
        auto tol_of = [](double b) { return 1e-9 * std::max(1.0, std::abs(b)); };
        double best = kInf;
        for (const std::uint32_t i : order) {
          if (std::isfinite(best) && lbq[i] > best + tol_of(best)) break;  // and so are the rest
          qs[i] = look_q(cb + i, [this](StateId t) { return look_value(t); });
          best = std::min(best, qs[i]);
        }
        a = 0;
        if (std::isfinite(best)) {
          const double tol = tol_of(best);
          while (!(qs[static_cast<std::size_t>(a)] <= best + tol)) ++a;
        }
      }
    }
    if (s >= chosen.size()) chosen.resize(static_cast<std::size_t>(s) + 1, kUndetermined);
    chosen[s] = a;
    return a;
  }

  /// Breadth-first over the incumbent's reachable states from @p s0. With @p decide, undecided
  /// states are decided by lookahead (at most @p limit of them, and not past @p deadline when it
  /// is set); returns whether every reached state is decided (or ends the run).
  bool closure_decided(StateId s0, bool decide, std::size_t limit,
                       std::chrono::steady_clock::time_point deadline, bool use_deadline) {
    std::vector<std::uint8_t> seen(nodes.size(), 0);
    std::vector<StateId> q{s0};
    seen[s0] = 1;
    std::size_t decided = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const StateId x = q[i];
      if (nodes[x].goal || known_dead(x)) continue;
      if (chosen_of(x) == kUndetermined) {
        if (!decide || decided >= limit || (use_deadline && std::chrono::steady_clock::now() > deadline)) return false;
        if (ends_dead(x)) continue;
        policy_at(x);
        ++decided;
      }
      const std::int32_t c = chosen_of(x);
      if (c < 0) continue;
      const auto k = nodes[x].cbeg + static_cast<std::uint32_t>(c);
      for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) {
        const StateId y = tt[t];
        if (y >= seen.size()) seen.resize(static_cast<std::size_t>(y) + 1, 0);
        if (!seen[y]) {
          seen[y] = 1;
          q.push_back(y);
        }
      }
    }
    return true;
  }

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
  struct Envelope {
    ExplicitMdp mdp;
    std::vector<StateId> model_of;      // env id -> model id (last entry: pseudo goal)
    std::vector<std::uint32_t> env_of;  // model id -> env id
    std::vector<std::uint32_t> first_choice;  // model-level choice offset per env state
  };

  Envelope envelope() {
    Envelope e;
    e.env_of.assign(nodes.size(), detail::kNone);
    std::size_t n_choices = 0, n_transitions = 0;
    for (StateId s = 0; s < nodes.size(); ++s) {
      const Node& n = nodes[s];
      if (n.status == 0) continue;
      e.env_of[s] = static_cast<std::uint32_t>(e.model_of.size());
      e.model_of.push_back(s);
      if (n.goal) continue;
      if (n.status == 1) {
        ++n_choices;
        ++n_transitions;
      } else {
        n_choices += n.cend - n.cbeg;
        n_transitions += tbeg[n.cend] - tbeg[n.cbeg];
      }
    }
    const auto pseudo = static_cast<StateId>(e.model_of.size());
    // The arrays add_state / add_choice would build (tips: one choice to the pseudo goal at cost
    // h), written directly at their final sizes: the envelope is rebuilt at every verification.
    ExplicitMdp& m = e.mdp;
    m.goal.reserve(e.model_of.size() + 1);
    m.state_begin.reserve(e.model_of.size() + 2);
    m.choice_begin.reserve(n_choices + 1);
    m.target.reserve(n_transitions);
    m.probability.reserve(n_transitions);
    m.cost.reserve(n_transitions);
    for (std::size_t i = 0; i < e.model_of.size(); ++i) {
      const StateId s = e.model_of[i];
      const Node& n = nodes[s];
      m.goal.push_back(n.goal ? 1 : 0);
      if (n.goal) {
        // absorbing, no choices
      } else if (n.status == 1) {  // tip: terminal at cost h
        m.target.push_back(pseudo);
        m.probability.push_back(1.0);
        m.cost.push_back(n.h);
        m.choice_begin.push_back(m.target.size());
      } else {
        for (auto k = n.cbeg; k < n.cend; ++k) {
          for (auto t = tbeg[k]; t < tbeg[k + 1]; ++t) {
            m.target.push_back(e.env_of[tt[t]]);
            m.probability.push_back(tp[t]);
            m.cost.push_back(tc[t]);
          }
          m.choice_begin.push_back(m.target.size());
        }
      }
      m.state_begin.push_back(m.choice_begin.size() - 1);
    }
    m.goal.push_back(1);  // the pseudo goal
    m.state_begin.push_back(m.choice_begin.size() - 1);
    e.model_of.push_back(pseudo);
    e.mdp.initial = e.env_of[model.initial_state()];
    return e;
  }
};

}  // namespace

namespace {
std::string budget_message(double limit_s, std::size_t expansion_limit, std::size_t expanded, double lower_bound) {
  std::ostringstream os;
  os << "search stopped at its ";
  if (expansion_limit > 0) os << "expansion limit of " << expansion_limit << " states";
  else os << "time limit of " << limit_s << " s after expanding " << expanded << " states";
  os << " without a certified policy; the optimum at the initial state is at least " << lower_bound
     << "; raise the " << (expansion_limit > 0 ? "expansion" : "time") << " limit or use a more informed heuristic";
  return os.str();
}

/// SplitMix64 (Steele, Lea, Flood 2014): small, portable, the same numbers on every platform.
struct SplitMix64 {
  std::uint64_t x;
  std::uint64_t next() {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

/// The stream of rollout @p run: derived from (seed, run) only, apart from LRTDP's mt19937_64(seed).
SplitMix64 run_stream(std::uint64_t seed, std::uint64_t run) {
  SplitMix64 base{seed ^ 0x616e7974696d6521ULL};  // "anytime!"
  SplitMix64 mixed{base.next() ^ (run * 0xD1B54A32D192ED03ULL)};
  return SplitMix64{mixed.next()};
}

constexpr double kZ95 = 1.959963984540054;  // two-sided 95% normal quantile

/// The two-sided 95% quantile of Student's t with @p df >= 1 degrees of freedom (the 0.975
/// quantile): exact to the digits given up to 30, then the Cornish-Fisher expansion in 1/df
/// around kZ95 (relative error below 2e-8 from 31 on).
double student_t95(std::size_t df) {
  static constexpr double kTable[31] = {
      0,                 12.706204736174694, 4.302652729749462, 3.1824463052837078, 2.7764451051977934,
      2.5705818356363146, 2.4469118511449786, 2.364624251592784,  2.306004135204166,  2.262157162798205,
      2.228138851986274,  2.200985160091639,  2.1788128296672284, 2.1603686564627913, 2.144786687917804,
      2.131449545559776,  2.1199052992212546, 2.1098155778333156, 2.1009220402410382, 2.0930240544083087,
      2.085963447265864,  2.0796138447276795, 2.0738730679040254, 2.0686576104190486, 2.0638985616280245,
      2.0595385527532972, 2.0555294386428735, 2.0518305164802846, 2.0484071417952454, 2.045229642132703,
      2.0422724563012378};
  if (df <= 30) return kTable[df];
  const double z = kZ95, z2 = z * z, d = static_cast<double>(df);
  const double g1 = (z2 + 1) * z / 4;
  const double g2 = ((5 * z2 + 16) * z2 + 3) * z / 96;
  const double g3 = (((3 * z2 + 19) * z2 + 17) * z2 - 15) * z / 384;
  const double g4 = ((((79 * z2 + 776) * z2 + 1482) * z2 - 1920) * z2 - 945) * z / 92160;
  return z + (g1 + (g2 + (g3 + g4 / d) / d) / d) / d;
}

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}

std::string fmt(const ConfidenceInterval& ci) { return "[" + fmt(ci.low) + ", " + fmt(ci.high) + "]"; }

/// Fills the policy fields of @p out from the Markov chain of @p pol (model action per state).
void fill_chain(ImplicitModel& model, const std::function<int(StateId)>& pol, std::size_t state_limit,
                SearchResult& out) {
  out.chain = policy_chain(model, pol, state_limit, &out.chain_states);
  out.plan_labels_by_chain_state.assign(out.chain.num_states(), std::string());
  out.policy_by_chain_state.assign(out.chain.num_states(), -1);
  for (StateId i = 0; i < out.chain.num_states(); ++i) {
    if (out.chain.num_choices(i) > 0) {
      out.policy_by_chain_state[i] = pol(out.chain_states[i]);
      if (!out.chain.choice_labels.empty()) out.plan_labels_by_chain_state[i] = out.chain.choice_labels[out.chain.state_begin[i]];
    }
  }
}

/// Index of the outcome of @p outs drawn by the uniform draw @p u in [0, 1) (outcomes with
/// probability 0 are never drawn).
std::size_t sample_outcome(const std::vector<Outcome>& outs, double u) {
  double acc = 0;
  std::size_t last = 0;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    if (!(outs[i].probability > 0)) continue;
    last = i;
    acc += outs[i].probability;
    if (u < acc) return i;
  }
  return last;
}

/// What a batch of runs found.
struct RunTally {
  std::vector<double> costs;  ///< per completed run (D added for runs that did not reach the goal)
  std::size_t goal = 0, dead = 0, truncated = 0, left = 0;
  bool time_limited = false, state_limited = false;
  std::size_t runs() const { return costs.size(); }
};

/// The greedy incumbent as a walker for simulate(): greedy on the values at the stop, one-step
/// lookahead outside the envelope (Search::policy_at).
struct GreedyWalker {
  Search& S;
  void begin() {}
  /// 1: the goal, 2: a dead end (cost D), 0: go on.
  int end_at(StateId s) {
    if (S.nodes[s].goal) return 1;
    return S.ends_dead(s) ? 2 : 0;
  }
  /// One step from @p s with the draw @p u: false when there is no action (a dead end).
  bool step(StateId s, double u, double& cost, StateId& next) {
    const std::int32_t a = S.policy_at(s);
    if (a < 0) return false;
    const auto t = S.sample(S.nodes[s].cbeg + static_cast<std::uint32_t>(a), u);
    cost = S.tc[t];
    next = S.tt[t];
    return true;
  }
};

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
  std::int32_t plan_from(StateId s, bool use_deadline = false, std::chrono::steady_clock::time_point until = {}) {
    if (s < plan_of.size() && plan_of[s] != kUnknown) return plan_of[s];
    ++searches;
    std::int32_t result = kNoPlan;
    if (likely) {
      result = search(s, *likely, likely_ratio, use_deadline, until);
      if (result == kTimedOut) return result;
      if (result < 0) ++fallbacks;
    }
    if (result < 0) {
      result = search(s, all, 0.0, use_deadline, until);
      if (result == kTimedOut) return result;
      if (result == kGaveUp) ++failed;
    }
    if (s >= plan_of.size()) plan_of.resize(static_cast<std::size_t>(s) + 1, kUnknown);
    plan_of[s] = result;
    return result;
  }

  /// One plan search from @p s guided by @p guide: on the determinization whose actions are the
  /// outcomes of each action that change the state with probability at least @p ratio times the
  /// most likely of them (0: every outcome). It ends at a goal or at a state some plan found
  /// before passes through, whose rest it then follows (plan repair: after an unexpected outcome
  /// a few steps usually lead back onto the plan). The plan found is registered (plans, where);
  /// returns its index, kNoPlan, kGaveUp or kTimedOut.
  std::int32_t search(StateId s, Guide& guide, double ratio, bool use_deadline,
                      std::chrono::steady_clock::time_point until) {
    PreferredActionsHeuristic* const pref = guide.pref;
    if (++epoch == 0) {  // wrapped: clear the stamps
      std::fill(stamp.begin(), stamp.end(), 0);
      epoch = 1;
    }
    struct GNode {
      StateId s;
      std::uint32_t parent;
      std::uint32_t action;
    };
    std::vector<GNode> g{{s, ~std::uint32_t{0}, 0}};
    orbits.clear();
    orbit_seen(s);
    // Lazy search (as Fast Downward's): the open lists hold (node, action) pairs with the node's
    // heuristic value; a pair's successors are computed only when it is taken out, and each new
    // successor is evaluated then (one heuristic evaluation per state generated, and no successor
    // state is made for the many pairs never taken out: boxworld's states have 3,600 actions).
    struct Pair {
      std::uint32_t node, action;
    };
    std::vector<Pair> pairs;
    using Entry = std::pair<double, std::uint32_t>;  // (node's h, pair index): FIFO among equal h
    using Open = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;
    // With preferred actions (PreferredActionsHeuristic), Fast Downward's alternation: open[1]
    // holds only the pairs of preferred actions (they are in open[0] too); each step takes from
    // the non-empty list of least priority (ties: open[0]), whose priority then rises by one, and
    // a state better than every one evaluated before (a lower h) lowers open[1]'s priority by
    // kBoost. A pair taken from both lists is used once.
    Open open[2];
    long long priority[2] = {0, 0};
    constexpr long long kBoost = 1000;
    std::vector<std::uint8_t> used_pair;  // per pair, with preferred actions only
    double best_h = kInf;
    std::int32_t result = kNoPlan;
    std::uint32_t goal_node = ~std::uint32_t{0};
    std::size_t exp = 0;
    struct Count {  // the expansions count also when the incumbent budget ends the search
      std::size_t& total;
      std::size_t& n;
      ~Count() { total += n; }
    } count{expansions, exp};
    // Evaluates node j (counted as an expansion) and opens its pairs; false when out of budget.
    auto expand = [&](std::uint32_t j) {
      if (exp >= limit) {
        result = kGaveUp;
        return false;
      }
      ++exp;
      S.check_incumbent_time();
      const StateId x = g[j].s;
      const double hx = pref ? hv_preferred(guide, x) : hv(guide, x);
      if (hx == kInf || S.known_dead(x)) return true;  // no goal from there
      if (pref && hx < best_h) {
        if (best_h < kInf) priority[1] -= kBoost;  // progress (not the first state): favour preferred
        best_h = hx;
      }
      const std::size_t na = model.num_actions(x);
      std::size_t next_pref = 0;
      for (std::size_t a = 0; a < na; ++a) {
        const auto k = static_cast<std::uint32_t>(pairs.size());
        pairs.push_back({j, static_cast<std::uint32_t>(a)});
        open[0].push({hx, k});
        if (pref) {
          while (next_pref < prefbuf.size() && prefbuf[next_pref] < a) ++next_pref;
          if (next_pref < prefbuf.size() && prefbuf[next_pref] == a) open[1].push({hx, k});
        }
      }
      return true;
    };
    seen(s);
    std::size_t pops = 0;
    bool budget_left = expand(0);
    while (budget_left && goal_node == ~std::uint32_t{0}) {
      int l = open[0].empty() ? 1 : 0;
      if (pref && !open[0].empty() && !open[1].empty() && priority[1] < priority[0]) l = 1;
      if (open[l].empty()) break;
      const std::uint32_t k = open[l].top().second;
      open[l].pop();
      if (pref) {
        if (k >= used_pair.size()) used_pair.resize(pairs.size(), 0);
        if (used_pair[k]) continue;  // taken from the other list already
        used_pair[k] = 1;
      }
      ++priority[l];
      if (use_deadline && (++pops & 15) == 0 && std::chrono::steady_clock::now() > until) return kTimedOut;
      const Pair pr = pairs[k];
      const StateId from = g[pr.node].s;
      model.outcomes(from, pr.action, succ);
      double pmax = 0;  // of the outcomes that change the state
      if (ratio > 0)
        for (const auto& o : succ)
          if (o.target != from) pmax = std::max(pmax, o.probability);
      for (const auto& o : succ) {
        if (!(o.probability > 0) || o.probability < ratio * pmax || seen(o.target)) continue;
        const bool ends = model.is_goal(o.target) || on_a_plan(o.target);  // a goal, or a plan's rest to one
        if (!ends && orbit_seen(o.target)) {  // symmetric to a state this search has: the same continuations
          ++symmetric_skips;
          continue;
        }
        g.push_back({o.target, pr.node, pr.action});
        const auto j = static_cast<std::uint32_t>(g.size() - 1);
        if (ends) {
          goal_node = j;
          break;
        }
        if (!(budget_left = expand(j))) break;
      }
    }
    if (goal_node != ~std::uint32_t{0}) {
      std::vector<Step> plan;
      for (std::uint32_t j = goal_node; g[j].parent != ~std::uint32_t{0}; j = g[j].parent)
        plan.push_back({g[g[j].parent].s, g[j].action, g[j].s});
      std::reverse(plan.begin(), plan.end());
      const StateId end = g[goal_node].s;
      if (!model.is_goal(end)) {  // joined a plan found before: its rest follows
        const Where w = where[end];
        const std::vector<Step> rest(plans[static_cast<std::size_t>(w.plan)].begin() + w.step,
                                     plans[static_cast<std::size_t>(w.plan)].end());
        plan.insert(plan.end(), rest.begin(), rest.end());
        ++joins;
      }
      result = static_cast<std::int32_t>(plans.size());
      for (std::size_t k = 0; k < plan.size(); ++k) {
        const StateId x = plan[k].s;
        if (x >= where.size()) where.resize(static_cast<std::size_t>(x) + 1);
        if (where[x].plan < 0) where[x] = {result, static_cast<std::uint32_t>(k)};
      }
      plans.push_back(std::move(plan));
    }
    return result;
  }

  bool step(StateId s, double u, double& cost, StateId& next) {
    std::int32_t a = -1;
    StateId planned = 0;
    bool on_plan = false;
    if (cur >= 0 && idx < plans[static_cast<std::size_t>(cur)].size() && plans[static_cast<std::size_t>(cur)][idx].s == s) {
      on_plan = true;
    } else if (on_a_plan(s)) {
      cur = where[s].plan;
      idx = where[s].step;
      on_plan = true;
      ++plan_resumes;
    } else {
      const std::int32_t p = plan_from(s, walk_timed, walk_until);
      if (p == kTimedOut) throw IncumbentTimeUp{};
      if (p == kNoPlan) return false;  // no outcome sequence reaches the goal: dead
      if (p >= 0) {
        cur = p;
        idx = 0;
        on_plan = true;
      } else {  // the search gave up: the greedy incumbent's action
        cur = -1;
        if (S.node(s).status == 0) S.generate(s);
        a = S.policy_at(s);
        if (a < 0) return false;
      }
    }
    if (on_plan) {
      const Step& st = plans[static_cast<std::size_t>(cur)][idx];
      a = static_cast<std::int32_t>(st.action);
      planned = st.next;
    }
    model.outcomes(s, static_cast<std::size_t>(a), buf);
    if (buf.empty()) return false;
    const Outcome& o = buf[sample_outcome(buf, u)];
    cost = o.cost;
    next = o.target;
    if (on_plan && next == planned) ++idx;
    else cur = -1;  // plan again from where the outcome led
    return true;
  }
};

/// The replanner's counts in @p est (RolloutEstimate::replans and the figures beside it).
void put_replan_figures(const Replanner& R, RolloutEstimate& est) {
  est.replans = R.searches;
  est.replans_failed = R.failed;
  est.replan_expansions = R.expansions;
  est.replan_resumes = R.plan_resumes;
  est.replan_joins = R.joins;
  est.replan_fallbacks = R.fallbacks;
  est.replan_symmetric_skips = R.symmetric_skips;
}

/// "; N replanning searches (...), M expansions" for a result's message.
void describe_replans(std::ostream& m, const RolloutEstimate& e) {
  m << "; " << e.replans << " replanning searches (" << e.replans_failed << " gave up, " << e.replan_joins
    << " joined a plan found before, " << e.replan_fallbacks << " searched all outcomes; " << e.replan_resumes
    << " off-plan steps resumed a known plan), " << e.replan_expansions << " expansions";
}

/// Runs of @p walker from @p s0: run i draws from stream(i) (SearchOptions::rollout_horizon steps
/// at most), until @p runs are done, the incumbent budget is spent (IncumbentTimeUp, or the
/// deadline @p until when @p timed) or the state limit stops the lookahead; the runs done are a
/// prefix of the fixed-seed runs.
template <class Walker, class Stream>
RunTally simulate(Search& S, Walker& walker, StateId s0, std::size_t runs, Stream stream, bool timed,
                  std::chrono::steady_clock::time_point until) {
  const SearchOptions& so = S.so;
  const double D = S.opt.dead_end_penalty;
  RunTally tally;
  tally.costs.reserve(runs);
  for (std::size_t run = 0; run < runs; ++run) {
    S.runs_done = run;
    SplitMix64 rng = stream(run);
    walker.begin();
    StateId s = s0;
    double cost = 0;
    bool left = false, aborted = false;
    int end = 0;  // 1 goal, 2 dead end, 3 truncated
    try {
      for (std::size_t step = 0;; ++step) {
        if ((end = walker.end_at(s)) != 0) break;
        if (step == so.rollout_horizon) { end = 3; break; }
        if (timed && std::chrono::steady_clock::now() > until) {
          aborted = true;
          tally.time_limited = true;
          break;
        }
        if (so.progress) S.report_progress();
        if (!S.was_frozen(s)) left = true;
        double c = 0;
        StateId next = s;
        if (!walker.step(s, rng.uniform(), c, next)) { end = 2; break; }  // no action: a dead end
        cost += c;
        s = next;
      }
    } catch (const StateLimitExceeded&) {
      aborted = true;
      tally.state_limited = true;
    } catch (const IncumbentTimeUp&) {
      aborted = true;
      tally.time_limited = true;
    } catch (const StageTimeUp&) {
      aborted = true;
      tally.time_limited = true;
    }
    if (aborted) break;  // the runs so far stay a prefix of the fixed-seed runs
    if (end != 1) cost += D;
    tally.goal += end == 1;
    tally.dead += end == 2;
    tally.truncated += end == 3;
    tally.left += left;
    tally.costs.push_back(cost);
  }
  return tally;
}

/// Fills @p est from the runs of @p tally (intervals: see RolloutEstimate).
void summarize(const Search& S, const RunTally& tally, RolloutEstimate& est) {
  const std::vector<double>& costs = tally.costs;
  est.goal_runs = tally.goal;
  est.dead_end_runs = tally.dead;
  est.truncated_runs = tally.truncated;
  est.runs_leaving_envelope = tally.left;
  est.time_limited = est.time_limited || tally.time_limited;
  est.state_limited = est.state_limited || tally.state_limited;
  const std::size_t n = costs.size();
  est.runs = n;
  if (n == 0) return;
  const double nd = static_cast<double>(n), z = kZ95;
  // Goal probability: Wilson score interval (sound near 0 and 1, unlike the normal one).
  const double ph = static_cast<double>(est.goal_runs) / nd;
  const double den = 1 + z * z / nd;
  const double centre = (ph + z * z / (2 * nd)) / den;
  const double half = z / den * std::sqrt(ph * (1 - ph) / nd + z * z / (4 * nd * nd));
  est.goal_probability = ph;
  // At 0 and n goal runs the interval ends exactly at 0 resp. 1 (rounding would leave 1 - 1e-16).
  est.goal_probability_ci = {est.goal_runs == 0 ? 0.0 : std::max(0.0, centre - half),
                             est.goal_runs == n ? 1.0 : std::min(1.0, centre + half)};
  double mean = 0, m2 = 0;  // Welford
  for (std::size_t i = 0; i < n; ++i) {
    const double d = costs[i] - mean;
    mean += d / static_cast<double>(i + 1);
    m2 += d * (costs[i] - mean);
  }
  est.expected_cost = mean;
  const double inf = std::numeric_limits<double>::infinity();
  if (n >= 2) {
    est.cost_std = std::sqrt(m2 / (nd - 1));
    const double hw = student_t95(n - 1) * est.cost_std / std::sqrt(nd);
    est.expected_cost_ci = {mean - hw, mean + hw};
  } else {
    est.cost_std = std::numeric_limits<double>::quiet_NaN();
    est.expected_cost_ci = {-inf, inf};
  }
  if (!S.log_mode) {
    est.certainty_equivalent = est.expected_cost;
    est.certainty_equivalent_ci = est.expected_cost_ci;
    return;
  }
  // gamma < 1: Y = e^(lambda (C - max C)) keeps the exponentials in range.
  const double lam = S.lambda;
  const double cmax = *std::max_element(costs.begin(), costs.end());
  double ym = 0, y2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double y = std::exp(lam * (costs[i] - cmax));
    const double d = y - ym;
    ym += d / static_cast<double>(i + 1);
    y2 += d * (y - ym);
  }
  est.certainty_equivalent = cmax + std::log(ym) / lam;
  if (n >= 2) {
    const double hw = student_t95(n - 1) * std::sqrt(y2 / (nd - 1)) / std::sqrt(nd);
    est.certainty_equivalent_ci = {ym - hw > 0 ? cmax + std::log(ym - hw) / lam : -inf, cmax + std::log(ym + hw) / lam};
  } else {
    est.certainty_equivalent_ci = {-inf, inf};
  }
}

/// Whether the greedy incumbent's nominal path (the most likely outcome at each step, as in the
/// plan shown) reaches the goal within the horizon without coming back to a state it visited.
/// With @p timed, a walk still going at @p until counts as not reaching it (a Stage: also one
/// interrupted inside a lookahead decision).
bool greedy_nominal_reaches_goal(Search& S, StateId s0, bool timed, std::chrono::steady_clock::time_point until) {
  const Search::Stage stage(S, timed, until);
  std::vector<std::uint8_t> on_path;
  StateId s = s0;
  try {
    for (std::size_t step = 0; step <= S.so.rollout_horizon; ++step) {
      if (S.nodes[s].goal) return true;
      if (timed && std::chrono::steady_clock::now() > until) return false;
      if (s >= on_path.size()) on_path.resize(static_cast<std::size_t>(s) + 1, 0);
      if (on_path[s] || S.ends_dead(s)) return false;
      on_path[s] = 1;
      const std::int32_t a = S.policy_at(s);
      if (a < 0) return false;
      s = S.most_likely_successor(s, a);
    }
  } catch (const StageTimeUp&) {
    return false;
  }
  return false;
}

/// The replanner's nominal execution as the result's chain: its plan from @p s0 along the
/// planned outcomes (planning again where a plan ends off the goal), a policy on those states
/// only (the other states of the chain appear without a choice: undetermined_chain_states).
void replan_nominal_chain(Search& S, Replanner& R, StateId s0, bool timed, std::chrono::steady_clock::time_point until,
                          SearchResult& out) {
  const SearchOptions& so = S.so;
  std::unordered_map<StateId, int> nominal;
  try {
    StateId s = s0;
    for (std::size_t step = 0; step < std::max<std::size_t>(so.rollout_horizon, 1); ++step) {
      if (nominal.count(s) || R.end_at(s) != 0) break;
      const std::int32_t p = R.plan_from(s, timed, until);  // cached plans need no time
      if (p < 0) break;
      for (const auto& st : R.plans[static_cast<std::size_t>(p)]) {
        if (nominal.count(st.s)) break;
        nominal.emplace(st.s, static_cast<int>(st.action));
        s = st.next;
      }
    }
  } catch (const StateLimitExceeded&) {
    out.estimate.state_limited = true;
  } catch (const IncumbentTimeUp&) {  // the nominal path ends where the replanner stopped
  }
  auto rpol = [&](StateId ms) -> int {
    const auto it = nominal.find(ms);
    return it == nominal.end() ? -1 : it->second;
  };
  fill_chain(S.model, rpol, so.state_limit, out);
  out.undetermined_chain_states = 0;
  for (StateId i = 0; i < out.chain.num_states(); ++i)
    if (!out.chain.is_goal(i) && out.chain.num_choices(i) == 0 && !S.known_dead(out.chain_states[i]))
      ++out.undetermined_chain_states;
}

/// The result of a search stopped by @p by with SearchOptions::anytime (see search.hpp).
SearchResult anytime_result(Search& S, StateId s0, const char* by) {
  const SearchOptions& so = S.so;
  const SolveOptions& opt = S.opt;
  using Clock = std::chrono::steady_clock;
  const auto t_stop = Clock::now();
  const bool timed = so.incumbent_time_limit_s > 0;
  auto since_stop = [&] { return std::chrono::duration<double>(Clock::now() - t_stop).count(); };
  SearchResult out;
  out.stopped_by = by;
  S.phase = SearchPhase::Completion;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // The search's value at the stop, unless it may overstate the optimum (states valued above D
  // not checked for dead ends): then the bound of values capped at D (capped_lower_bound).
  const double search_lb = S.val[s0] / S.scale();
  const bool capped = S.values_may_overstate();
  // At most a tenth of the incumbent budget (a timed stop's iterate is sound, only looser).
  const double lb = capped ? std::min(search_lb, S.capped_lower_bound(
                                                     s0, timed, t_stop + std::chrono::duration_cast<Clock::duration>(
                                                                             std::chrono::duration<double>(
                                                                                 0.1 * so.incumbent_time_limit_s))))
                           : search_lb;  // as SearchBudgetExceeded::lower_bound
  out.lower_bound = lb;
  out.states_expanded = S.expanded;
  S.stop_checks = false;
  S.incumbent_timed = timed;
  S.incumbent_deadline = t_stop + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(so.incumbent_time_limit_s));
  S.freeze();
  // Expanded states valued above D not proven to reach the goal: the verification would check
  // them for dead ends (dead_region); here the lower bound is the capped one (above).
  std::size_t above_penalty = 0;
  for (StateId x = 0; x < S.nodes.size(); ++x) {
    const Node& n = S.nodes[x];
    if (n.status == 2 && !S.terminal(x) && S.val[x] > S.scale() * opt.dead_end_penalty * (1 + 1e-12) &&
        !(x < S.reach.size() && S.reach[x] == 1))
      ++above_penalty;
  }
  auto pol = [&](StateId ms) -> int {
    const std::int32_t c = S.chosen_of(ms);
    return c >= 0 ? c : -1;
  };
  // A sound upper bound needs the incumbent's whole closure decided: inside the envelope at the
  // stop, or completed by the lookahead (within completion_limit states and half the incumbent
  // time budget). Then it is evaluated exactly if it is proper in solve()'s sense (every state
  // from which it cannot reach the goal is proven dead) and its value is finite.
  const bool in_envelope = S.closure_decided(s0, false, 0, t_stop, false);
  bool decided = in_envelope;
  std::string why_unbounded;
  bool state_limited = false, completion_timed_out = false;
  if (!decided && so.completion_limit > 0) {
    const auto deadline = t_stop + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(kCompletionShare * so.incumbent_time_limit_s));
    try {
      const Search::Stage stage(S, timed, deadline);
      decided = S.closure_decided(s0, true, so.completion_limit, deadline, timed);
      completion_timed_out = !decided && timed && Clock::now() > deadline;
    } catch (const StateLimitExceeded&) {
      state_limited = true;
    } catch (const IncumbentTimeUp&) {
      completion_timed_out = true;
    } catch (const StageTimeUp&) {
      completion_timed_out = true;
    }
  }
  const std::size_t completion_expansions = S.online_expansions;
  bool bounded = false;
  if (!decided) {
    why_unbounded = "the incumbent reaches states outside the envelope";
    if (so.completion_limit > 0)
      why_unbounded += " and the lookahead did not complete its closure (it expanded " +
                       std::to_string(completion_expansions) + " states; " +
                       (state_limited ? "state_limit reached"
                        : completion_timed_out ? "a quarter of incumbent_time_limit_s used up"
                                               : "completion_limit " + std::to_string(so.completion_limit) + " reached") +
                       ")";
  } else {
    fill_chain(S.model, pol, so.state_limit, out);
    const ExplicitMdp& ch = out.chain;
    std::vector<std::uint8_t> live(ch.num_states(), 0);
    std::vector<std::vector<StateId>> pred(ch.num_states());
    std::vector<StateId> q;
    for (StateId i = 0; i < ch.num_states(); ++i) {
      if (ch.is_goal(i)) {
        live[i] = 1;
        q.push_back(i);
      }
      for (auto k = ch.state_begin[i]; k < ch.state_begin[i + 1]; ++k)
        for (auto t = ch.choice_begin[k]; t < ch.choice_begin[k + 1]; ++t) pred[ch.target[t]].push_back(i);
    }
    for (std::size_t i = 0; i < q.size(); ++i)
      for (const StateId p : pred[q[i]])
        if (!live[p]) {
          live[p] = 1;
          q.push_back(p);
        }
    bool proper = true, checks_timed_out = false;
    try {
      for (StateId i = 0; i < ch.num_states() && proper; ++i) {
        if (live[i] || ch.num_choices(i) == 0) continue;
        const StateId ms = out.chain_states[i];
        proper = S.known_dead(ms) || S.dead_region(ms);
      }
    } catch (const IncumbentTimeUp&) {
      proper = false;
      checks_timed_out = true;
    }
    if (checks_timed_out) {
      why_unbounded = "the dead-end checks of the states from which the incumbent cannot reach the goal ran out of "
                      "incumbent_time_limit_s";
    } else if (!proper) {
      why_unbounded = "the incumbent loops without reaching the goal from a state not proven to be a dead end";
    } else {
      Policy p0(ch.num_states(), -1);
      for (StateId i = 0; i < ch.num_states(); ++i)
        if (ch.num_choices(i) > 0) p0[i] = 0;
      const PolicyEvaluation ev = evaluate_policy(ch, p0, opt.gamma, opt);
      const double value = S.log_mode ? ev.certainty_equivalent : ev.expected_cost;
      if (!std::isfinite(value)) {
        why_unbounded = "the incumbent's exact certainty equivalent is infinite";
      } else {
        bounded = true;
        out.upper_bound = out.value_at_initial = value;
        out.goal_probability = ev.goal_probability;
        out.expected_cost = ev.expected_cost;
        out.cost_variance = ev.cost_variance;
        out.certainty_equivalent = ev.certainty_equivalent;
      }
    }
  }
  if (bounded) {
    // lb is sound either way: the search's value where no state may be an unrecognised dead end,
    // else the capped bound.
    const bool closed = out.upper_bound - lb <= opt.epsilon;
    out.status = closed ? SearchStatus::Solved : SearchStatus::Bounded;
  } else {
    out.status = so.rollouts > 0 ? SearchStatus::Estimated : SearchStatus::Unevaluated;
    out.upper_bound = out.value_at_initial = inf;
    out.goal_probability = out.expected_cost = out.cost_variance = out.certainty_equivalent = nan;
  }
  RolloutEstimate& est = out.estimate;
  std::unique_ptr<Replanner> replanner;
  bool use_replan = false, replan_too_slow = false;
  if (so.rollouts > 0) {
    S.phase = SearchPhase::Rollouts;
    est.requested = so.rollouts;
    est.horizon = so.rollout_horizon;
    est.seed = so.seed;
    est.confidence = 0.95;
    const auto deadline = S.incumbent_deadline;
    auto main_stream = [&](std::size_t run) { return run_stream(so.seed, run); };
    GreedyWalker greedy{S};
    // Not bounded: which policy the runs follow is decided without random draws, so the
    // estimate's runs play no part in the choice: the greedy incumbent when its nominal path
    // (most likely outcomes) reaches the goal (within a quarter of the incumbent budget left),
    // else the replanner when it finds a plan from the initial state (within half of what is
    // left then).
    if (!bounded && so.replan) {
      try {
        auto share = [&](int divisor) {
          const auto now = Clock::now();
          return timed ? now + (deadline - now) / divisor : now;
        };
        est.greedy_nominal_reaches_goal = greedy_nominal_reaches_goal(S, s0, timed, share(4));
        if (!est.greedy_nominal_reaches_goal) {
          const Heuristic& hr = so.replan_heuristic ? *so.replan_heuristic : S.h;
          replanner = std::make_unique<Replanner>(S, hr, so);
          const auto until = share(2);
          std::int32_t plan0;
          try {
            const Search::Stage stage(S, timed, until);
            plan0 = replanner->plan_from(s0, timed, until);
          } catch (const StageTimeUp&) {  // (not cached)
            plan0 = Replanner::kTimedOut;
          }
          use_replan = plan0 >= 0;
        }
      } catch (const StateLimitExceeded&) {
        est.state_limited = true;
      } catch (const IncumbentTimeUp&) {  // no time left: the runs below stop at once
      }
    }
    if (use_replan) {
      // The replanner's runs get half of the budget left; when none of them finishes in it (a
      // plan search per deviation can be slow), the greedy incumbent's runs get the rest.
      const auto now = Clock::now();
      replanner->walk_timed = timed;
      replanner->walk_until = timed ? now + (deadline - now) / 2 : now;
      RunTally tally;
      {
        const Search::Stage stage(S, timed, replanner->walk_until);
        tally = simulate(S, *replanner, s0, so.rollouts, main_stream, timed, replanner->walk_until);
      }
      if (tally.runs() > 0 && tally.runs() < so.rollouts && tally.time_limited && !tally.state_limited) {
        // Runs finish: the rest of the budget for the rest of them (the run cut at the half is
        // run again from its start, the same draws and, plans being cached, the same steps).
        replanner->walk_until = deadline;
        const std::size_t k = tally.runs();
        const RunTally more = simulate(S, *replanner, s0, so.rollouts - k,
                                       [&](std::size_t run) { return run_stream(so.seed, run + k); }, timed, deadline);
        tally.costs.insert(tally.costs.end(), more.costs.begin(), more.costs.end());
        tally.goal += more.goal;
        tally.dead += more.dead;
        tally.truncated += more.truncated;
        tally.left += more.left;
        tally.time_limited = more.time_limited;
        tally.state_limited = more.state_limited;
      }
      if (tally.runs() == 0 && timed) {
        replan_too_slow = true;
        use_replan = false;
        tally = simulate(S, greedy, s0, so.rollouts, main_stream, timed, deadline);
      } else {
        est.policy = "replan";
      }
      summarize(S, tally, est);
    } else {
      summarize(S, simulate(S, greedy, s0, so.rollouts, main_stream, timed, deadline), est);
    }
    if (replanner) {
      put_replan_figures(*replanner, est);
    }
  }
  out.estimate.state_limited = out.estimate.state_limited || state_limited;
  if (!bounded && out.estimate.runs == 0) out.status = SearchStatus::Unevaluated;  // no run finished in time
  if (!bounded && use_replan) {
    replan_nominal_chain(S, *replanner, s0, timed, S.incumbent_deadline, out);
  } else if (!bounded) {
    // The nominal path (most likely outcomes) decided by the lookahead as well, so that the plan
    // read from the chain goes on past the envelope.
    try {
      std::vector<std::uint8_t> on_path;
      StateId s = s0;
      for (std::size_t step = 0; step < std::max<std::size_t>(so.rollout_horizon, 1); ++step) {
        if (timed && since_stop() > so.incumbent_time_limit_s) break;
        if (s >= on_path.size()) on_path.resize(static_cast<std::size_t>(s) + 1, 0);
        if (on_path[s] || S.nodes[s].goal || S.ends_dead(s)) break;
        on_path[s] = 1;
        const std::int32_t a = S.policy_at(s);
        if (a < 0) break;
        s = S.most_likely_successor(s, a);
      }
    } catch (const StateLimitExceeded&) {
      out.estimate.state_limited = true;
    } catch (const IncumbentTimeUp&) {  // the nominal path ends where the lookahead stopped
    }
    fill_chain(S.model, pol, so.state_limit, out);
    for (StateId i = 0; i < out.chain.num_states(); ++i)
      if (!out.chain.is_goal(i) && out.chain.num_choices(i) == 0 && S.chosen_of(out.chain_states[i]) == kUndetermined &&
          !S.known_dead(out.chain_states[i]))
        ++out.undetermined_chain_states;
  }
  out.estimate.online_expansions = S.online_expansions;
  out.states_generated = S.generated;
  out.transition_updates = S.updates;
  // What holds, in words.
  std::ostringstream m;
  m << "search stopped at its " << by;
  if (std::string(by) == kByTime) m << " of " << so.time_limit_s << " s";
  else m << " of " << so.expansion_limit << " expansions";
  m << " after expanding " << out.states_expanded
    << " states; the incumbent (greedy on the envelope's values, one-step lookahead on the heuristic outside it) is "
       "returned. Certified: the optimum at the initial state is at least "
    << fmt(lb);
  const char* where = in_envelope ? "the incumbent stays inside the envelope"
                                  : "the incumbent's closure, completed by the lookahead, is finite";
  if (out.status == SearchStatus::Solved)
    m << "; certified at the stop: " << where << " and its exact value " << fmt(out.upper_bound)
      << " is within epsilon of the lower bound";
  else if (bounded)
    m << "; bounded with gap " << fmt(out.upper_bound - lb) << ": " << where << " and was evaluated exactly, value "
      << fmt(out.upper_bound) << ", so the optimum lies in [" << fmt(lb) << ", " << fmt(out.upper_bound) << "]";
  else
    m << "; not bounded: " << why_unbounded << " (upper bound unknown, the policy figures are not certified)";
  const RolloutEstimate& e = out.estimate;
  if (e.runs > 0) {
    m << "; estimated by " << e.runs << " rollouts (horizon " << e.horizon << ", seed " << e.seed
      << ", 95% intervals): P(goal) " << fmt(e.goal_probability) << " " << fmt(e.goal_probability_ci) << ", E[cost] "
      << fmt(e.expected_cost) << " " << fmt(e.expected_cost_ci);
    if (S.log_mode) m << ", CE " << fmt(e.certainty_equivalent) << " " << fmt(e.certainty_equivalent_ci);
    m << "; " << e.truncated_runs << " runs truncated at the horizon (counted as dead ends), " << e.runs_leaving_envelope
      << " left the envelope";
  } else if (so.rollouts == 0) {
    m << "; no rollouts asked for (SearchOptions.rollouts = 0)";
  } else {
    m << "; no rollout finished";
  }
  if (e.policy == "replan")
    m << "; the runs follow the determinization replanner (the greedy incumbent's nominal path does not reach the goal)";
  else if (replan_too_slow)
    m << "; the greedy incumbent's nominal path does not reach the goal, but no run of the determinization replanner "
         "finished in half of the incumbent budget left, so the runs follow the greedy incumbent";
  else if (replanner)
    m << "; the greedy incumbent's nominal path does not reach the goal and the replanner found no plan from the "
         "initial state in time, so the runs follow the greedy incumbent";
  if (e.replans > 0) describe_replans(m, e);
  if (e.online_expansions > 0) m << "; the lookahead expanded " << e.online_expansions << " states";
  if (e.time_limited) m << "; the incumbent time limit stopped the rollouts after " << e.runs << " of " << e.requested << " runs";
  if (e.state_limited) m << "; the state limit stopped the lookahead";
  if (above_penalty > 0)
    m << "; " << above_penalty << " expanded states are valued above the dead-end penalty and were not checked for dead "
      << "ends";
  if (S.inconclusive) m << "; a dead-end check ran out of its state limit";
  if (capped)
    m << "; so the lower bound is that of values capped at the penalty (a dead state costs exactly D), which holds "
         "whether or not they are dead (" << fmt(search_lb) << " if they all reach the goal)";
  out.message = m.str();
  return out;
}
}  // namespace

SearchBudgetExceeded::SearchBudgetExceeded(double limit, std::size_t expanded, double lb)
    : std::runtime_error(budget_message(limit, 0, expanded, lb)), limit_s(limit), states_expanded(expanded), lower_bound(lb) {}

SearchBudgetExceeded::SearchBudgetExceeded(double limit, std::size_t expansion_lim, std::size_t expanded, double lb)
    : std::runtime_error(budget_message(limit, expansion_lim, expanded, lb)),
      limit_s(limit),
      expansion_limit(expansion_lim),
      states_expanded(expanded),
      lower_bound(lb) {}

std::string to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::Solved: return "solved";
    case SearchStatus::Bounded: return "bounded";
    case SearchStatus::Estimated: return "estimated";
    case SearchStatus::Unevaluated: return "unevaluated";
  }
  return "unknown";
}

void SearchOptions::validate() const {
  if (!(epsilon > 0)) throw std::invalid_argument("SearchOptions.epsilon must be > 0");
  if (state_limit == 0) throw std::invalid_argument("SearchOptions.state_limit must be > 0");
  if (!(time_limit_s >= 0)) throw std::invalid_argument("SearchOptions.time_limit_s must be >= 0");
  if (!(time_spent_s >= 0)) throw std::invalid_argument("SearchOptions.time_spent_s must be >= 0");
  if (rollouts > 0 && rollout_horizon == 0)
    throw std::invalid_argument("SearchOptions.rollout_horizon must be > 0 when SearchOptions.rollouts > 0");
  if (!(incumbent_time_limit_s >= 0)) throw std::invalid_argument("SearchOptions.incumbent_time_limit_s must be >= 0");
  if (replan && replan_expansion_limit == 0)
    throw std::invalid_argument("SearchOptions.replan_expansion_limit must be > 0 when SearchOptions.replan is set");
  if (!(replan_likely_ratio >= 0 && replan_likely_ratio <= 1))
    throw std::invalid_argument("SearchOptions.replan_likely_ratio must lie in [0, 1], got " +
                                std::to_string(replan_likely_ratio));
  if (progress && !(progress_interval_s > 0))
    throw std::invalid_argument("SearchOptions.progress_interval_s must be > 0 when SearchOptions.progress is set");
}

SearchResult search(ImplicitModel& model, const Heuristic& h, const SolveOptions& opt_in, const SearchOptions& so) {
  opt_in.validate();
  if (opt_in.dead_ends == DeadEndMode::MaxProb)
    throw std::invalid_argument(
        "search: SolveOptions.dead_ends = MaxProb needs the maximal goal probability of every state, which "
        "requires an explicit model; use build_explicit() and solve(), or Penalty mode");
  so.validate();
  if (!h) throw std::invalid_argument("search: heuristic is empty");
  SolveOptions opt = opt_in;
  opt.find_min_gamma = false;
  Search S(model, h, opt, so);
  // The caller's setup counts against time_limit_s (SearchOptions::time_spent_s).
  S.started -= std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(so.time_spent_s));
  const StateId s0 = model.initial_state();
  S.root = s0;
  S.next_progress = S.started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(so.progress_interval_s));
  S.time_checks = false;
  S.generate(s0);
  S.time_checks = true;
  const double eps = so.epsilon * S.scale();
  std::mt19937_64 rng(so.seed);
  SearchResult out;
  SolveResult sol;
  Search::Envelope env;
  std::size_t budget = 64;
  std::size_t verify_sweeps = 20'000;
  try {
    for (;;) {
      // Search phase: grow the envelope along the greedy policy.
      if (so.algorithm == SearchAlgorithm::ILao) {
        for (std::size_t it = 0; it < budget; ++it) {
          double res;
          const auto e = S.ilao_pass(s0, res);
          // No tip left on the greedy graph: the verification below solves the envelope exactly
          // (also when its values diverge, i.e. at an infeasible gamma).
          if (e == 0) break;
        }
      } else {
        for (std::size_t it = 0; it < budget && !S.nodes[s0].solved; ++it) S.lrtdp_trial(s0, rng, eps);
      }
      budget = std::min<std::size_t>(budget * 2, 1u << 20);
      // Verification: solve the envelope exactly with tips as terminals of cost h.
      env = S.envelope();
      // The verification is capped in sweeps (raised 4x each time it is hit): a time budget is
      // checked between attempts, and an envelope that converges slowly (e.g. a long cycle at
      // gamma < 1, blocksworld p02 at 0.9) gets its policy's tips expanded first, which usually
      // leads to an envelope that converges fast. A capped solve that did not finish is not
      // trusted for feasibility or convergence, only for its sound lower bounds.
      SolveOptions vo = opt;
      vo.max_sweeps = std::min(opt.max_sweeps, verify_sweeps);
      if (so.time_limit_s > 0) {
        // The verification gets what is left of the search's time (it used to run on past it:
        // ippc2008 boxworld p06 sat minutes in it after a 2 s budget); stopped, the search ends
        // with SearchBudgetExceeded below.
        const double left = so.time_limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - S.started).count();
        vo.time_limit_s = std::max(left, 1e-3);
      }
      sol = solve(env.mdp, vo);
      S.updates += sol.transition_updates;
      if (sol.stopped_by == StopReason::TimeLimit) {
        S.check_time();  // throws once the search's budget is spent
      }
      const bool unfinished = vo.max_sweeps < opt.max_sweeps && sol.stopped_by == StopReason::SweepLimit;
      if (unfinished) {
        S.check_time();
        verify_sweeps *= 4;
        if (!sol.feasible) continue;
      }
      if (!sol.feasible) {
        out.feasible = false;
        out.message = "infeasible: even the relaxed envelope (unexpanded states valued by the heuristic) has no "
                      "finite-utility policy at gamma = " + std::to_string(opt.gamma);
        out.lower_bound = out.upper_bound = out.value_at_initial = kInf;
        break;
      }
      // Expanded states whose lower bound exceeds D may be dead ends the heuristic cannot see
      // (see dead_region): check them; when some are dead, the values built on them are reset to
      // the heuristic's (sound) bounds and the envelope is verified again.
      {
        bool found = false;
        const double dlim = opt.dead_end_penalty * (1 + 1e-12);
        for (std::size_t i = 0; i + 1 < env.model_of.size(); ++i) {
          const StateId ms = env.model_of[i];
          if (S.nodes[ms].status != 2 || S.terminal(ms) || !(sol.lower_value[i] > dlim)) continue;
          if (S.dead_region(ms)) found = true;
        }
        if (found) {
          for (StateId x = 0; x < S.nodes.size(); ++x) {
            Node& n = S.nodes[x];
            if (n.status == 0 || n.goal) continue;
            if (x < S.reach.size() && S.reach[x] == 2) {
              if (!S.terminal(x)) S.make_dead_end(x);
              continue;
            }
            if (!S.terminal(x)) S.set_val(x, S.scale() * n.h);
            n.solved = false;
          }
          continue;
        }
      }
      // Tips reached by the envelope policy.
      std::vector<StateId> tips;
      {
        std::vector<std::uint8_t> seen(env.mdp.num_states(), 0);
        std::vector<StateId> q{env.mdp.initial};
        seen[env.mdp.initial] = 1;
        for (std::size_t i = 0; i < q.size(); ++i) {
          const StateId x = q[i];
          if (x + 1 == env.mdp.num_states() || sol.policy[x] < 0) continue;
          const StateId ms = env.model_of[x];
          if (S.nodes[ms].status == 1 && !S.nodes[ms].goal) { tips.push_back(ms); continue; }
          const auto k = env.mdp.state_begin[x] + static_cast<std::uint64_t>(sol.policy[x]);
          for (auto t = env.mdp.choice_begin[k]; t < env.mdp.choice_begin[k + 1]; ++t)
            if (!seen[env.mdp.target[t]]) { seen[env.mdp.target[t]] = 1; q.push_back(env.mdp.target[t]); }
        }
      }
      if (tips.empty()) {
        if (unfinished) continue;  // verify again with more sweeps
        break;
      }
      // Raise the search values to the envelope's lower bounds, then expand the reached tips.
      for (std::size_t i = 0; i + 1 < env.model_of.size(); ++i) {
        const StateId ms = env.model_of[i];
        if (S.nodes[ms].status == 2) S.set_val(ms, std::max(S.val[ms], S.scale() * sol.lower_value[i]));
        S.nodes[ms].solved = false;
      }
      for (StateId t : tips) {
        if (!S.nodes[t].evaluated) {
          const double before = S.val[t];
          S.evaluate(t);
          if (S.val[t] > before + 1e-9 * std::max(1.0, std::abs(before))) continue;
        }
        S.expand(t);
      }
    }
  } catch (const Stopped& stop) {
    if (so.anytime) return anytime_result(S, s0, stop.by);
    const double lb = S.values_may_overstate() ? std::min(S.val[s0] / S.scale(), S.capped_lower_bound(s0)) : S.val[s0] / S.scale();
    if (std::string(stop.by) == kByExpansions) throw SearchBudgetExceeded(0.0, so.expansion_limit, S.expanded, lb);
    throw SearchBudgetExceeded(so.time_limit_s, S.expanded, lb);
  }
  out.states_expanded = S.expanded;
  out.states_generated = S.generated;
  out.transition_updates = S.updates;
  if (!out.feasible) return out;
  out.lower_bound = sol.lower_bound;
  out.upper_bound = sol.upper_bound;
  out.value_at_initial = sol.upper_bound;
  out.goal_probability = sol.goal_probability;
  out.expected_cost = sol.expected_cost;
  out.cost_variance = sol.cost_variance;
  out.certainty_equivalent = sol.certainty_equivalent;
  out.message = sol.message;
  if (S.inconclusive) {
    // The envelope's lower bound may overstate the optimum: the bound of values capped at D.
    const double capped = std::min(out.lower_bound, S.capped_lower_bound(s0));
    out.message += std::string(out.message.empty() ? "" : "; ") +
                   "a dead-end check ran out of its state limit: states valued above the dead-end penalty were "
                   "not all proven to reach the goal, so the lower bound is that of values capped at the penalty, " +
                   fmt(capped) + " (" + fmt(out.lower_bound) + " if they all reach the goal)";
    out.lower_bound = capped;
    if (out.upper_bound - out.lower_bound > opt.epsilon) out.status = SearchStatus::Bounded;
  } else
    for (std::size_t i = 0; i + 1 < env.model_of.size(); ++i)
      if (std::isfinite(sol.lower_value[i])) out.lower_values.emplace_back(env.model_of[i], sol.lower_value[i]);
  // The policy's Markov chain in model terms.
  auto pol = [&](StateId ms) -> int {
    if (ms >= env.env_of.size() || env.env_of[ms] == detail::kNone) return -1;
    return sol.policy[env.env_of[ms]];
  };
  fill_chain(model, pol, so.state_limit, out);
  return out;
}

SearchResult estimate_by_replanning(ImplicitModel& model, const Heuristic& h, const SolveOptions& opt_in,
                                    const SearchOptions& so) {
  opt_in.validate();
  if (opt_in.dead_ends == DeadEndMode::MaxProb)
    throw std::invalid_argument("estimate_by_replanning: SolveOptions.dead_ends = MaxProb is not supported (the runs use "
                                "Penalty semantics)");
  so.validate();
  if (!h) throw std::invalid_argument("estimate_by_replanning: heuristic is empty");
  if (so.rollouts == 0) throw std::invalid_argument("estimate_by_replanning: SearchOptions.rollouts must be > 0");
  if (so.replan_expansion_limit == 0)
    throw std::invalid_argument("estimate_by_replanning: SearchOptions.replan_expansion_limit must be > 0");
  SolveOptions opt = opt_in;
  opt.find_min_gamma = false;
  using Clock = std::chrono::steady_clock;
  Search S(model, h, opt, so);
  const StateId s0 = model.initial_state();
  const auto t0 = Clock::now();
  S.root = s0;
  S.phase = SearchPhase::Rollouts;
  S.next_progress = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(so.progress_interval_s));
  S.stop_checks = false;  // no search: only the runs' own budget applies
  S.incumbent_timed = so.incumbent_time_limit_s > 0;
  S.incumbent_deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(so.incumbent_time_limit_s));
  S.freeze();
  SearchResult out;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  out.lower_bound = -inf;
  out.upper_bound = out.value_at_initial = inf;
  out.goal_probability = out.expected_cost = out.cost_variance = out.certainty_equivalent = nan;
  RolloutEstimate& est = out.estimate;
  est.requested = so.rollouts;
  est.horizon = so.rollout_horizon;
  est.seed = so.seed;
  est.confidence = 0.95;
  est.policy = "replan";
  Replanner R(S, h, so);
  summarize(S, simulate(S, R, s0, so.rollouts, [&](std::size_t run) { return run_stream(so.seed, run); },
                        S.incumbent_timed, S.incumbent_deadline),
            est);
  put_replan_figures(R, est);
  est.online_expansions = S.online_expansions;
  out.status = est.runs > 0 ? SearchStatus::Estimated : SearchStatus::Unevaluated;
  replan_nominal_chain(S, R, s0, S.incumbent_timed, S.incumbent_deadline, out);
  out.states_expanded = 0;
  out.states_generated = model.num_states();
  std::ostringstream m;
  m << "no search (no admissible heuristic or explicit model): the policy is determinization replanning, not bounded "
       "(no bound on the optimum is known)";
  if (est.runs > 0) {
    m << "; estimated by " << est.runs << " rollouts (horizon " << est.horizon << ", seed " << est.seed
      << ", 95% intervals): P(goal) " << fmt(est.goal_probability) << " " << fmt(est.goal_probability_ci) << ", E[cost] "
      << fmt(est.expected_cost) << " " << fmt(est.expected_cost_ci);
    if (S.log_mode) m << ", CE " << fmt(est.certainty_equivalent) << " " << fmt(est.certainty_equivalent_ci);
    m << "; " << est.truncated_runs << " runs truncated at the horizon (counted as dead ends)";
  } else {
    m << "; no rollout finished";
  }
  describe_replans(m, est);
  if (est.time_limited) m << "; the time limit stopped the rollouts after " << est.runs << " of " << est.requested << " runs";
  if (est.state_limited) m << "; the state limit stopped the lookahead";
  out.message = m.str();
  return out;
}

}  // namespace riskplan::mdp
