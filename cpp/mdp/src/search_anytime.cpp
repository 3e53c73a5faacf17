// The incumbent of an anytime stop (see search_core.hpp): the greedy policy on the values at
// the stop with a one-step lookahead outside the envelope, what is known about it (a sound lower
// bound, an exact evaluation when its closure is decided, Monte Carlo estimates) and the result
// that says so.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "search_core.hpp"
#include "search_replan.hpp"
#include "search_rollouts.hpp"

namespace riskplan::mdp::search_impl {

void Search::freeze() {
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

double Search::pure_h(StateId s) {
  if (s >= hpure.size()) hpure.resize(static_cast<std::size_t>(s) + 1, std::numeric_limits<double>::quiet_NaN());
  if (std::isnan(hpure[s])) {
    check_incumbent_time();
    const double raw = node(s).goal ? 0.0 : h(s);
    note_heuristic(s, raw);
    hpure[s] = std::min(raw, opt.dead_end_penalty);
  }
  return hpure[s];
}

double Search::look_value(StateId t) {
  if (nodes[t].goal) return 0.0;
  if (was_frozen(t)) return vstop[t];  // expanded at the stop: its value then is >= h
  return std::max(look_floor(t), scale() * pure_h(t));
}

double Search::look_floor(StateId t) const {
  if (nodes[t].goal) return 0.0;
  if (was_frozen(t)) return vstop[t];
  double v = scale() * std::min(step_floor, opt.dead_end_penalty);
  if (t < vstop.size() && nodes[t].status != 0) v = std::max(v, vstop[t]);
  if (t < hpure.size() && !std::isnan(hpure[t])) v = std::max(v, scale() * hpure[t]);
  return v;
}

template <class Value>
double Search::look_q(std::uint32_t k, Value value) {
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

std::int32_t Search::decide_by_lookahead(StateId s) {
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

bool Search::closure_decided(StateId s0, bool decide, std::size_t limit,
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

namespace {

using Clock = std::chrono::steady_clock;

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

/// The incumbent's action at @p ms where decided (-1 elsewhere): the policy of its chain.
int incumbent_action(const Search& S, StateId ms) {
  const std::int32_t c = S.chosen_of(ms);
  return c >= 0 ? c : -1;
}

/// Expanded states valued above D not proven to reach the goal: the verification would check
/// them for dead ends (dead_region); the anytime lower bound is then the capped one.
std::size_t count_above_penalty(const Search& S) {
  std::size_t above_penalty = 0;
  for (StateId x = 0; x < S.nodes.size(); ++x) {
    const Node& n = S.nodes[x];
    if (n.status == 2 && !S.terminal(x) && S.val[x] > S.scale() * S.opt.dead_end_penalty * (1 + 1e-12) &&
        !(x < S.reach.size() && S.reach[x] == 1))
      ++above_penalty;
  }
  return above_penalty;
}

/// What is known about the incumbent's value after the stop (bound_incumbent).
struct IncumbentBound {
  bool in_envelope = false;    ///< its closure lies inside the envelope at the stop
  bool bounded = false;        ///< evaluated exactly: the result's upper bound and figures are set
  bool state_limited = false;  ///< the state limit stopped the closure's completion
  std::string why_unbounded;   ///< when not bounded, why (for the message)
};

/// Whether the incumbent's whole closure is decided: inside the envelope at the stop, or
/// completed by the lookahead (within completion_limit states and kCompletionShare of the
/// incumbent time budget). Sets @p b's in_envelope, state_limited and, when not, why_unbounded.
bool complete_closure(Search& S, StateId s0, bool timed, Clock::time_point t_stop, IncumbentBound& b) {
  const SearchOptions& so = S.so;
  b.in_envelope = S.closure_decided(s0, false, 0, t_stop, false);
  bool decided = b.in_envelope;
  bool completion_timed_out = false;
  if (!decided && so.completion_limit > 0) {
    const auto deadline = t_stop + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(kCompletionShare * so.incumbent_time_limit_s));
    try {
      const Search::Stage stage(S, timed, deadline);
      decided = S.closure_decided(s0, true, so.completion_limit, deadline, timed);
      completion_timed_out = !decided && timed && Clock::now() > deadline;
    } catch (const StateLimitExceeded&) {
      b.state_limited = true;
    } catch (const IncumbentTimeUp&) {
      completion_timed_out = true;
    } catch (const StageTimeUp&) {
      completion_timed_out = true;
    }
  }
  if (decided) return true;
  const std::size_t completion_expansions = S.online_expansions;
  b.why_unbounded = "the incumbent reaches states outside the envelope";
  if (so.completion_limit > 0)
    b.why_unbounded += " and the lookahead did not complete its closure (it expanded " +
                       std::to_string(completion_expansions) + " states; " +
                       (b.state_limited          ? "state_limit reached"
                        : completion_timed_out ? "a quarter of incumbent_time_limit_s used up"
                                               : "completion_limit " + std::to_string(so.completion_limit) + " reached") +
                       ")";
  return false;
}

/// The incumbent's decided closure as the result's chain (into @p out), evaluated exactly when
/// it is proper in solve()'s sense (every state from which it cannot reach the goal is proven
/// dead) and its value is finite: then @p b is bounded and out's upper bound and figures are set.
void evaluate_closure(Search& S, SearchResult& out, IncumbentBound& b) {
  const SolveOptions& opt = S.opt;
  fill_chain(S.model, [&S](StateId ms) { return incumbent_action(S, ms); }, S.so.state_limit, out);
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
    b.why_unbounded = "the dead-end checks of the states from which the incumbent cannot reach the goal ran out of "
                      "incumbent_time_limit_s";
    return;
  }
  if (!proper) {
    b.why_unbounded = "the incumbent loops without reaching the goal from a state not proven to be a dead end";
    return;
  }
  Policy p0(ch.num_states(), -1);
  for (StateId i = 0; i < ch.num_states(); ++i)
    if (ch.num_choices(i) > 0) p0[i] = 0;
  const PolicyEvaluation ev = evaluate_policy(ch, p0, opt.gamma, opt);
  const double value = S.log_mode ? ev.certainty_equivalent : ev.expected_cost;
  if (!std::isfinite(value)) {
    b.why_unbounded = "the incumbent's exact certainty equivalent is infinite";
    return;
  }
  b.bounded = true;
  out.upper_bound = out.value_at_initial = value;
  out.goal_probability = ev.goal_probability;
  out.expected_cost = ev.expected_cost;
  out.cost_variance = ev.cost_variance;
  out.certainty_equivalent = ev.certainty_equivalent;
}

/// The policy the runs follow and how it was chosen (estimate_incumbent).
struct RunsPolicy {
  std::unique_ptr<Replanner> replanner;  ///< set when the replanner was tried
  bool use_replan = false;               ///< the runs follow the replanner
  bool replan_too_slow = false;          ///< no replanner run finished in its share: greedy runs instead
};

/// Not bounded: which policy the runs follow is decided without random draws, so the estimate's
/// runs play no part in the choice: the greedy incumbent when its nominal path (most likely
/// outcomes) reaches the goal (within a quarter of the incumbent budget left), else the
/// replanner when it finds a plan from the initial state (within half of what is left then).
void choose_runs_policy(Search& S, StateId s0, bool timed, RolloutEstimate& est, RunsPolicy& rp) {
  const SearchOptions& so = S.so;
  const auto deadline = S.incumbent_deadline;
  try {
    auto share = [&](int divisor) {
      const auto now = Clock::now();
      return timed ? now + (deadline - now) / divisor : now;
    };
    est.greedy_nominal_reaches_goal = greedy_nominal_reaches_goal(S, s0, timed, share(4));
    if (est.greedy_nominal_reaches_goal) return;
    const Heuristic& hr = so.replan_heuristic ? *so.replan_heuristic : S.h;
    rp.replanner = std::make_unique<Replanner>(S, hr, so);
    const auto until = share(2);
    std::int32_t plan0;
    try {
      const Search::Stage stage(S, timed, until);
      plan0 = rp.replanner->plan_from(s0, timed, until);
    } catch (const StageTimeUp&) {  // (not cached)
      plan0 = Replanner::kTimedOut;
    }
    rp.use_replan = plan0 >= 0;
  } catch (const StateLimitExceeded&) {
    est.state_limited = true;
  } catch (const IncumbentTimeUp&) {  // no time left: the runs stop at once
  }
}

/// The replanner's runs: half of the incumbent budget left; when none of them finishes in it (a
/// plan search per deviation can be slow), the greedy incumbent's runs get the rest.
RunTally replanner_runs(Search& S, StateId s0, bool timed, RunsPolicy& rp) {
  const SearchOptions& so = S.so;
  const auto deadline = S.incumbent_deadline;
  Replanner& R = *rp.replanner;
  const auto now = Clock::now();
  R.walk_timed = timed;
  R.walk_until = timed ? now + (deadline - now) / 2 : now;
  RunTally tally;
  {
    const Search::Stage stage(S, timed, R.walk_until);
    tally = simulate(S, R, s0, so.rollouts, [&](std::size_t run) { return run_stream(so.seed, run); }, timed,
                     R.walk_until);
  }
  if (tally.runs() > 0 && tally.runs() < so.rollouts && tally.time_limited && !tally.state_limited) {
    // Runs finish: the rest of the budget for the rest of them (the run cut at the half is
    // run again from its start, the same draws and, plans being cached, the same steps).
    R.walk_until = deadline;
    const std::size_t k = tally.runs();
    const RunTally more = simulate(S, R, s0, so.rollouts - k, [&](std::size_t run) { return run_stream(so.seed, run + k); },
                                   timed, deadline);
    tally.costs.insert(tally.costs.end(), more.costs.begin(), more.costs.end());
    tally.goal += more.goal;
    tally.dead += more.dead;
    tally.truncated += more.truncated;
    tally.left += more.left;
    tally.time_limited = more.time_limited;
    tally.state_limited = more.state_limited;
  }
  if (tally.runs() == 0 && timed) {
    rp.replan_too_slow = true;
    rp.use_replan = false;
    GreedyWalker greedy{S};
    tally = simulate(S, greedy, s0, so.rollouts, [&](std::size_t run) { return run_stream(so.seed, run); }, timed,
                     deadline);
  }
  return tally;
}

/// SearchOptions::rollouts runs (> 0) of the incumbent, or of the replanner where the incumbent
/// is not bounded and its nominal path misses the goal, into out.estimate.
void estimate_incumbent(Search& S, StateId s0, bool bounded, bool timed, RolloutEstimate& est, RunsPolicy& rp) {
  const SearchOptions& so = S.so;
  S.phase = SearchPhase::Rollouts;
  est.requested = so.rollouts;
  est.horizon = so.rollout_horizon;
  est.seed = so.seed;
  est.confidence = 0.95;
  if (!bounded && so.replan) choose_runs_policy(S, s0, timed, est, rp);
  if (rp.use_replan) {
    const RunTally tally = replanner_runs(S, s0, timed, rp);
    if (rp.use_replan) est.policy = "replan";
    summarize(S, tally, est);
  } else {
    GreedyWalker greedy{S};
    summarize(S, simulate(S, greedy, s0, so.rollouts, [&](std::size_t run) { return run_stream(so.seed, run); }, timed,
                          S.incumbent_deadline),
              est);
  }
  if (rp.replanner) put_replan_figures(*rp.replanner, est);
}

/// The greedy incumbent's nominal path (most likely outcomes) decided by the lookahead as well,
/// so that the plan read from the chain goes on past the envelope; the chain into @p out.
void greedy_nominal_chain(Search& S, StateId s0, bool timed, Clock::time_point t_stop, SearchResult& out) {
  const SearchOptions& so = S.so;
  try {
    std::vector<std::uint8_t> on_path;
    StateId s = s0;
    for (std::size_t step = 0; step < std::max<std::size_t>(so.rollout_horizon, 1); ++step) {
      if (timed && std::chrono::duration<double>(Clock::now() - t_stop).count() > so.incumbent_time_limit_s) break;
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
  fill_chain(S.model, [&S](StateId ms) { return incumbent_action(S, ms); }, so.state_limit, out);
  for (StateId i = 0; i < out.chain.num_states(); ++i)
    if (!out.chain.is_goal(i) && out.chain.num_choices(i) == 0 && S.chosen_of(out.chain_states[i]) == kUndetermined &&
        !S.known_dead(out.chain_states[i]))
      ++out.undetermined_chain_states;
}

/// The lower bound of an anytime result and how it was found.
struct StopBound {
  double search_lb = 0;  ///< the search's value at the initial state
  bool capped = false;   ///< values may overstate the optimum: lb is the bound of values capped at D
  double lb = 0;         ///< sound
};

/// What holds, in words: the anytime result's message.
std::string describe_anytime(const Search& S, StopReason by, const StopBound& sb, std::size_t above_penalty,
                             const IncumbentBound& b, const RunsPolicy& rp, const SearchResult& out) {
  const SearchOptions& so = S.so;
  std::ostringstream m;
  if (by == StopReason::TimeLimit) m << "search stopped at its time limit of " << so.time_limit_s << " s";
  else m << "search stopped at its expansion limit of " << so.expansion_limit << " expansions";
  m << " after expanding " << out.states_expanded
    << " states; the incumbent (greedy on the envelope's values, one-step lookahead on the heuristic outside it) is "
       "returned. Certified: the optimum at the initial state is at least "
    << fmt(sb.lb);
  const char* where = b.in_envelope ? "the incumbent stays inside the envelope"
                                    : "the incumbent's closure, completed by the lookahead, is finite";
  if (out.status == SearchStatus::Solved)
    m << "; certified at the stop: " << where << " and its exact value " << fmt(out.upper_bound)
      << " is within epsilon of the lower bound";
  else if (b.bounded)
    m << "; bounded with gap " << fmt(out.upper_bound - sb.lb) << ": " << where << " and was evaluated exactly, value "
      << fmt(out.upper_bound) << ", so the optimum lies in [" << fmt(sb.lb) << ", " << fmt(out.upper_bound) << "]";
  else
    m << "; not bounded: " << b.why_unbounded << " (upper bound unknown, the policy figures are not certified)";
  const RolloutEstimate& e = out.estimate;
  if (e.runs > 0) {
    describe_estimate(m, e, S.log_mode);
    m << ", " << e.runs_leaving_envelope << " left the envelope";
  } else if (so.rollouts == 0) {
    m << "; no rollouts asked for (SearchOptions.rollouts = 0)";
  } else {
    m << "; no rollout finished";
  }
  if (e.policy == "replan")
    m << "; the runs follow the determinization replanner (the greedy incumbent's nominal path does not reach the goal)";
  else if (rp.replan_too_slow)
    m << "; the greedy incumbent's nominal path does not reach the goal, but no run of the determinization replanner "
         "finished in half of the incumbent budget left, so the runs follow the greedy incumbent";
  else if (rp.replanner)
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
  if (sb.capped)
    m << "; so the lower bound is that of values capped at the penalty (a dead state costs exactly D), which holds "
         "whether or not they are dead (" << fmt(sb.search_lb) << " if they all reach the goal)";
  return m.str();
}

}  // namespace

SearchResult anytime_result(Search& S, StateId s0, StopReason by) {
  const SearchOptions& so = S.so;
  const SolveOptions& opt = S.opt;
  const auto t_stop = Clock::now();
  const bool timed = so.incumbent_time_limit_s > 0;
  SearchResult out;
  out.stopped_by = by;
  S.phase = SearchPhase::Completion;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  // The search's value at the stop, unless it may overstate the optimum (states valued above D
  // not checked for dead ends): then the bound of values capped at D (capped_lower_bound), in at
  // most a tenth of the incumbent budget (a timed stop's iterate is sound, only looser).
  StopBound sb;
  sb.search_lb = S.val[s0] / S.scale();
  sb.capped = S.values_may_overstate();
  sb.lb = sb.capped ? std::min(sb.search_lb,
                               S.capped_lower_bound(s0, timed,
                                                    t_stop + std::chrono::duration_cast<Clock::duration>(
                                                                 std::chrono::duration<double>(0.1 * so.incumbent_time_limit_s))))
                    : sb.search_lb;  // as SearchBudgetExceeded::lower_bound
  out.lower_bound = sb.lb;
  out.states_expanded = S.expanded;
  S.stop_checks = false;
  S.incumbent_timed = timed;
  S.incumbent_deadline = t_stop + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(so.incumbent_time_limit_s));
  S.freeze();
  const std::size_t above_penalty = count_above_penalty(S);
  // A sound upper bound needs the incumbent's whole closure decided, proper and of finite value.
  IncumbentBound b;
  if (complete_closure(S, s0, timed, t_stop, b)) evaluate_closure(S, out, b);
  if (b.bounded) {
    // lb is sound either way: the search's value where no state may be an unrecognised dead end,
    // else the capped bound.
    const bool closed = out.upper_bound - sb.lb <= opt.epsilon;
    out.status = closed ? SearchStatus::Solved : SearchStatus::Bounded;
  } else {
    out.status = so.rollouts > 0 ? SearchStatus::Estimated : SearchStatus::Unevaluated;
    out.upper_bound = out.value_at_initial = inf;
    out.goal_probability = out.expected_cost = out.cost_variance = out.certainty_equivalent = nan;
  }
  RunsPolicy rp;
  if (so.rollouts > 0) estimate_incumbent(S, s0, b.bounded, timed, out.estimate, rp);
  out.estimate.state_limited = out.estimate.state_limited || b.state_limited;
  if (!b.bounded && out.estimate.runs == 0) out.status = SearchStatus::Unevaluated;  // no run finished in time
  if (!b.bounded && rp.use_replan) replan_nominal_chain(S, *rp.replanner, s0, timed, S.incumbent_deadline, out);
  else if (!b.bounded) greedy_nominal_chain(S, s0, timed, t_stop, out);
  out.estimate.online_expansions = S.online_expansions;
  out.states_generated = S.generated;
  out.transition_updates = S.updates;
  out.message = describe_anytime(S, by, sb, above_penalty, b, rp, out);
  return out;
}

}  // namespace riskplan::mdp::search_impl
