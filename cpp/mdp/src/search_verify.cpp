// Sound bounds and the envelope verification of a search (see search_core.hpp): the envelope
// solved exactly with its tips terminal at their heuristic, dead regions the heuristic cannot
// see, and the lower bound of values capped at the dead-end penalty.
#include <algorithm>
#include <cmath>

#include "search_core.hpp"

namespace riskplan::mdp::search_impl {

bool Search::values_may_overstate() const {
  if (inconclusive) return true;
  const double cap = scale() * opt.dead_end_penalty * (1 + 1e-12);
  for (StateId x = 0; x < nodes.size(); ++x) {
    const Node& n = nodes[x];
    if (n.status == 2 && !terminal(x) && val[x] > cap && !(x < reach.size() && reach[x] == 1)) return true;
  }
  return false;
}

double Search::capped_lower_bound(StateId s0, bool timed, std::chrono::steady_clock::time_point deadline) const {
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

Search::Envelope Search::envelope() {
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

namespace {

/// Expanded states whose lower bound exceeds D may be dead ends the heuristic cannot see (see
/// dead_region): checks them; when some are dead, the values built on them are reset to the
/// heuristic's (sound) bounds (and the dead ones made terminal). Returns whether any was dead.
bool reset_dead_regions(Search& S, const Search::Envelope& env, const SolveResult& sol) {
  bool found = false;
  const double dlim = S.opt.dead_end_penalty * (1 + 1e-12);
  for (std::size_t i = 0; i + 1 < env.model_of.size(); ++i) {
    const StateId ms = env.model_of[i];
    if (S.nodes[ms].status != 2 || S.terminal(ms) || !(sol.lower_value[i] > dlim)) continue;
    if (S.dead_region(ms)) found = true;
  }
  if (!found) return false;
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
  return true;
}

/// The tips (generated, unexpanded, non-goal states) the envelope's policy reaches.
std::vector<StateId> reached_tips(const Search& S, const Search::Envelope& env, const SolveResult& sol) {
  std::vector<StateId> tips;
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
  return tips;
}

/// Raises the search values to the envelope's lower bounds, then expands @p tips (a placeholder
/// tip whose heuristic raises its value is only evaluated).
void expand_tips(Search& S, const Search::Envelope& env, const SolveResult& sol, const std::vector<StateId>& tips) {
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

}  // namespace

Verdict verify_envelope(Search& S, std::size_t& verify_sweeps, Search::Envelope& env, SolveResult& sol) {
  const SolveOptions& opt = S.opt;
  const SearchOptions& so = S.so;
  // Solve the envelope exactly with tips as terminals of cost h.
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
    if (!sol.feasible) return Verdict::Continue;
  }
  if (!sol.feasible) return Verdict::Infeasible;
  if (reset_dead_regions(S, env, sol)) return Verdict::Continue;  // verify again
  const std::vector<StateId> tips = reached_tips(S, env, sol);
  if (tips.empty()) return unfinished ? Verdict::Continue : Verdict::Certified;  // unfinished: more sweeps
  expand_tips(S, env, sol, tips);
  return Verdict::Continue;
}

}  // namespace riskplan::mdp::search_impl
