// Determinization replanning (see search_replan.hpp) and estimate_by_replanning().
#include "search_replan.hpp"

#include <algorithm>
#include <functional>
#include <queue>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "riskplan/mdp/build.hpp"
#include "search_rollouts.hpp"

namespace riskplan::mdp::search_impl {

namespace {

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

}  // namespace

std::int32_t Replanner::plan_from(StateId s, bool use_deadline, std::chrono::steady_clock::time_point until) {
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

std::int32_t Replanner::search(StateId s, Guide& guide, double ratio, bool use_deadline,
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

bool Replanner::step(StateId s, double u, double& cost, StateId& next) {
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

}  // namespace riskplan::mdp::search_impl

namespace riskplan::mdp {

using namespace search_impl;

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
    describe_estimate(m, est, S.log_mode);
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
