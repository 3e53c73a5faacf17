// The search's core (see search_core.hpp): generating, expanding and backing up states, ILAO*
// passes and LRTDP trials, dead-end checks, the budgets and progress reports.
#include "search_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

#include "riskplan/mdp/build.hpp"

namespace riskplan::mdp::search_impl {

Search::Search(ImplicitModel& m, const Heuristic& hh, const SolveOptions& o, const SearchOptions& s)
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

void Search::make_dead_end(StateId s) {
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

bool Search::dead_region(StateId s) {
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

void Search::check_time() const {
  interrupt(opt.interrupt);
  if (!stop_checks) {
    check_incumbent_time();
    return;
  }
  if (so.progress) report_progress();
  if (!(so.time_limit_s > 0) || !time_checks) return;
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() <= so.time_limit_s) return;
  throw Stopped{StopReason::TimeLimit};
}

void Search::report_progress() const {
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

double Search::heuristic(StateId s) {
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

void Search::evaluate(StateId s) {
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

void Search::generate(StateId s, bool lazy, double bound, StateId parent, std::uint32_t action) {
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

void Search::expand(StateId s) {
  if (nodes[s].status == 2 || nodes[s].goal) return;
  if (expanded >= so.state_limit)
    throw StateLimitExceeded(so.state_limit, "raise SearchOptions.state_limit or use a more informed heuristic");
  if (stop_checks && so.expansion_limit > 0 && expanded >= so.expansion_limit) throw Stopped{StopReason::ExpansionLimit};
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

std::uint32_t Search::select(StateId s, double& bv) {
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

double Search::backup(StateId s, std::uint32_t& best) {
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

// ------------------------------------------------------------ ILAO*
std::size_t Search::ilao_pass(StateId s0, double& res) {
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
double Search::residual(StateId s) {
  if (terminal(s) || nodes[s].status != 2) return 0;
  double bv = kInf;
  for (auto k = nodes[s].cbeg; k < nodes[s].cend; ++k) bv = std::min(bv, q(k));
  bv = std::max(bv, val[s]);
  return std::isfinite(bv) ? std::abs(bv - val[s]) : 0.0;
}

bool Search::check_solved(StateId s, double eps) {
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

void Search::lrtdp_trial(StateId s0, std::mt19937_64& rng, double eps) {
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

}  // namespace riskplan::mdp::search_impl
