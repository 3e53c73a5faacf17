#include <algorithm>
#include <cmath>
#include <vector>

#include "detail.hpp"
#include "prepared_impl.hpp"
#include "riskplan/mdp/solve.hpp"
#include "solve_steps.hpp"

namespace riskplan::mdp {

namespace {

using detail::kInf;
using detail::kNone;
using solver::check_warm;
using solver::fill_policy_figures;

/// Solves (I - A) x = r in place for a small dense row-major A (n x n, overwritten with I - A by
/// the caller). Gaussian elimination with partial pivoting; false on a zero pivot or non-finite x.
bool small_dense_solve(std::size_t n, std::vector<double>& a, std::vector<double>& r1, std::vector<double>& r2) {
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r * n + c]) > std::abs(a[piv * n + c])) piv = r;
    if (!(std::abs(a[piv * n + c]) > 0)) return false;
    if (piv != c) {
      for (std::size_t j = 0; j < n; ++j) std::swap(a[c * n + j], a[piv * n + j]);
      std::swap(r1[c], r1[piv]);
      std::swap(r2[c], r2[piv]);
    }
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      if (f == 0.0) continue;
      for (std::size_t j = c; j < n; ++j) a[r * n + j] -= f * a[c * n + j];
      r1[r] -= f * r1[c];
      r2[r] -= f * r2[c];
    }
  }
  for (std::size_t c = n; c-- > 0;) {
    for (std::size_t j = c + 1; j < n; ++j) {
      r1[c] -= a[c * n + j] * r1[j];
      r2[c] -= a[c * n + j] * r2[j];
    }
    r1[c] /= a[c * n + c];
    r2[c] /= a[c * n + c];
    if (!std::isfinite(r1[c]) || !std::isfinite(r2[c])) return false;
  }
  return true;
}

/// The warm policy's chain on R for certify_policy: R's states (reach) and their index (local).
struct ChainOnR {
  const ExplicitMdp& m;
  const Policy& policy;
  const std::vector<StateId>& reach;
  const std::vector<std::uint32_t>& local;  // per state: its index in R, or kNone
  const double* lnp;                        // ln p per transition
  bool lg;                                  // gamma < 1 (internal units lambda * CE)
  double lambda, dead;                      // dead: the dead-end value (internal units)
};

/// Exact values V of the policy on R and the steps d (below), component by component of its
/// chain; false where a component is larger than 96 states or a system is singular or not
/// positive (then certify_policy leaves the gamma to the solver).
bool chain_values(const ChainOnR& c, std::vector<double>& val, std::vector<double>& d, std::uint64_t& updates) {
  const ExplicitMdp& m = c.m;
  const std::vector<StateId>& reach = c.reach;
  const std::vector<std::uint32_t>& local = c.local;
  const bool lg = c.lg;
  const double lambda = c.lambda;
  const double* lnp = c.lnp;
  const auto nr = static_cast<std::uint32_t>(reach.size());
  auto chosen = [&](StateId s) { return m.state_begin[s] + static_cast<std::uint64_t>(c.policy[s]); };
  auto fixed_value = [&](StateId s) { return m.is_goal(s) ? 0.0 : c.dead; };
  // Exact values V of the policy on R (SCCs of its chain, successors first) and d > 0, the
  // expected number of steps to leave R in the chain with the risk-weighted probabilities
  // rho = p e^(lambda c + W(t) - W(s)) (p for gamma = 1): the direction of the lower certificate.
  val.assign(nr, 0.0);
  d.assign(nr, 0.0);
  auto value_of = [&](StateId t) { return local[t] != kNone ? val[local[t]] : fixed_value(t); };
  auto weight = [&](std::uint64_t t) { return lg ? lnp[t] + lambda * m.cost[t] : 0.0; };
  const auto comps = detail::tarjan(
      nr, [&](std::uint32_t v) { return m.choice_begin[chosen(reach[v])]; },
      [&](std::uint32_t v) { return m.choice_begin[chosen(reach[v]) + 1]; },
      [&](std::uint64_t t) -> std::int64_t {
        const std::uint32_t x = local[m.target[t]];
        return x == kNone ? std::int64_t{-1} : static_cast<std::int64_t>(x);
      },
      [](std::uint32_t) { return true; });
  std::vector<double> a, r1, r2;
  std::vector<std::uint32_t> pos(nr, kNone);
  for (std::size_t c = 0; c < comps.size(); ++c) {
    const std::size_t b0 = comps.begin[c], b1 = comps.begin[c + 1], sz = b1 - b0;
    if (sz > 96) return false;  // large cycles: leave it to the solver
    for (std::size_t i = b0; i < b1; ++i) pos[comps.nodes[i]] = static_cast<std::uint32_t>(i - b0);
    // Values. Cost: (I - P_CC) V = sum_t p c + sum_{t outside C} p V(t). Log, in U = e^(W - sigma):
    // (I - M_CC) x = sum_{t outside C} p e^(lambda c + W(t) - sigma), M = p e^(lambda c).
    double sigma = -kInf;
    if (lg)
      for (std::size_t i = b0; i < b1; ++i) {
        const auto k = chosen(reach[comps.nodes[i]]);
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
          const StateId x = m.target[t];
          if (local[x] == kNone || comps.comp[local[x]] != c) sigma = std::max(sigma, weight(t) + value_of(x));
        }
      }
    if (lg && !std::isfinite(sigma)) return false;  // no way out of C (or an infinite successor)
    a.assign(sz * sz, 0.0);
    r1.assign(sz, 0.0);
    r2.assign(sz, 0.0);
    for (std::size_t i = 0; i < sz; ++i) {
      a[i * sz + i] = 1.0;
      const StateId s = reach[comps.nodes[b0 + i]];
      const auto k = chosen(s);
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId x = m.target[t];
        const bool inside = local[x] != kNone && comps.comp[local[x]] == c;
        ++updates;
        if (lg) {
          if (inside) a[i * sz + pos[local[x]]] -= std::exp(weight(t));
          else r1[i] += std::exp(weight(t) + value_of(x) - sigma);
        } else {
          r1[i] += m.probability[t] * m.cost[t];
          if (inside) a[i * sz + pos[local[x]]] -= m.probability[t];
          else r1[i] += m.probability[t] * value_of(x);
        }
      }
    }
    if (sz == 1) {
      if (!(a[0] > 0)) return false;
      r1[0] /= a[0];
    } else if (!small_dense_solve(sz, a, r1, r2)) {
      return false;
    }
    for (std::size_t i = 0; i < sz; ++i) {
      const double x = r1[i];
      if (lg ? !(x > 0) || !std::isfinite(x) : !std::isfinite(x)) return false;
      val[comps.nodes[b0 + i]] = lg ? sigma + std::log(x) : x;
    }
    // Steps d in the (risk-weighted) chain: (I - rho_CC) d = 1 + sum_{t in R outside C} rho d(t).
    a.assign(sz * sz, 0.0);
    r1.assign(sz, 1.0);
    r2.assign(sz, 0.0);
    for (std::size_t i = 0; i < sz; ++i) {
      a[i * sz + i] = 1.0;
      const std::uint32_t li = comps.nodes[b0 + i];
      const auto k = chosen(reach[li]);
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId x = m.target[t];
        if (local[x] == kNone) continue;
        const double rho = lg ? std::exp(weight(t) + val[local[x]] - val[li]) : m.probability[t];
        if (comps.comp[local[x]] == c) a[i * sz + pos[local[x]]] -= rho;
        else r1[i] += rho * d[local[x]];
      }
    }
    if (sz == 1) {
      if (!(a[0] > 0)) return false;
      r1[0] /= a[0];
    } else if (!small_dense_solve(sz, a, r1, r2)) {
      return false;
    }
    for (std::size_t i = 0; i < sz; ++i) {
      if (!(r1[i] > 0) || !std::isfinite(r1[i])) return false;
      d[comps.nodes[b0 + i]] = r1[i];
    }
  }
  return true;
}

}  // namespace

bool certify_policy(const PreparedMdp& pm, const SolveOptions& opt, const SolveResult& warm, SolveResult& out) {
  opt.validate();
  const ExplicitMdp& m = pm.model();
  const auto& prep = pm.impl();
  check_warm(m, opt, warm, prep.fp);
  if (opt.dead_ends != DeadEndMode::Penalty || !warm.feasible) return false;
  const bool lg = opt.gamma < 1.0;
  const double lambda = lg ? -std::log(opt.gamma) : 1.0;  // internal units: lambda * CE (Log), E (Cost)
  const double eps_int = lg ? lambda * opt.epsilon : opt.epsilon;
  const double dead = lg ? lambda * opt.dead_end_penalty : opt.dead_end_penalty;
  const std::size_t n = m.num_states();
  const StateId s0 = m.initial;
  auto is_fixed = [&](StateId s) { return m.is_goal(s) || prep.p0[s]; };
  auto fixed_value = [&](StateId s) { return m.is_goal(s) ? 0.0 : dead; };
  auto chosen = [&](StateId s) -> std::uint64_t {
    return m.state_begin[s] + static_cast<std::uint64_t>(warm.policy[s]);
  };
  // R: the non-fixed states the policy reaches from the initial state (local numbering).
  std::vector<std::uint32_t> local(n, kNone);
  std::vector<StateId> reach;
  auto visit = [&](StateId s) {
    if (local[s] != kNone || is_fixed(s)) return true;
    if (warm.policy[s] < 0 || static_cast<std::size_t>(warm.policy[s]) >= m.num_choices(s)) return false;
    local[s] = static_cast<std::uint32_t>(reach.size());
    reach.push_back(s);
    return true;
  };
  if (!visit(s0) || reach.empty()) return false;
  // R starts as the policy's closure from the initial state and grows where a check fails, in
  // rounds. Seeds: when the warm start was itself a certificate (finite values on its R, +inf
  // elsewhere), its R, so that a chain of certified gammas does not grow R afresh each time
  // (the 20states sweep: 5 rounds, R 15 -> 825 states, for every gamma without them). Not after
  // a full solve, whose values are finite everywhere: R would be every non-fixed state (2,578
  // there instead of 825; 8-34% more instructions per sweep on the seed problems).
  constexpr std::size_t kMaxReach = 4096;
  if (warm.value.size() == n) {
    std::size_t known = 0, free = 0;
    for (std::size_t st = 0; st < n; ++st)
      if (!is_fixed(static_cast<StateId>(st))) {
        ++free;
        known += std::isfinite(warm.value[st]);
      }
    if (known < free && known <= kMaxReach)
      for (std::size_t st = 0; st < n; ++st)
        if (std::isfinite(warm.value[st]) && !visit(static_cast<StateId>(st))) return false;
  }
  std::size_t closed = 0;  // reach[0, closed) have their policy successors in R
  auto close = [&]() {
    for (; closed < reach.size(); ++closed) {
      const auto k = chosen(reach[closed]);
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
        if (!visit(m.target[t])) return false;
    }
    return true;
  };
  // R grows where the check fails on a choice into states outside R (there only the warm lower
  // bounds, stale by the change of gamma, are known; tied alternative branches need R's values).
  constexpr int kMaxRounds = 12;
  std::uint64_t updates = 0;
  std::vector<double> val, d, l, low;
  std::uint32_t nr = 0;
  for (int round = 0;; ++round) {
  if (!close() || reach.size() > kMaxReach) return false;
  nr = static_cast<std::uint32_t>(reach.size());
  // Exact values V of the policy on R and d > 0 (chain_values).
  if (!chain_values(ChainOnR{m, warm.policy, reach, local, prep.lnp.data(), lg, lambda, dead}, val, d, updates))
    return false;
  const double* lnp = prep.lnp.data();
  // Lower certificate on R: l = V - tau d on R, the warm lower bounds outside (sound at this
  // gamma: the certainty equivalent does not decrease as gamma does), exact values at fixed
  // states. If T l >= l on R (every choice, checked with a rounding margin), then l <= v*: for
  // an optimal proper policy pi*, l <= T l <= T_pi* l on R, and iterating T_pi* with the values
  // outside R held at their lower bounds converges to at most v*. The upper bound is V itself.
  double dmax = 0;
  for (double x : d) dmax = std::max(dmax, x);
  const double tau = 0.45 * eps_int / dmax;
  l.resize(nr);
  for (std::uint32_t i = 0; i < nr; ++i) l[i] = val[i] - tau * d[i];
  // Lower bounds of every state, dense (one pass over the states costs less than a branchy
  // lookup per checked transition: the 20states sweep checks about 49k choices per call).
  // States added to R during this check keep their warm lower bounds until the next round.
  low.resize(n);
  {
    const double sc = lg ? lambda : 1.0;
    const double* wl = warm.lower_value.data();
    for (std::size_t st = 0; st < n; ++st) low[st] = sc * wl[st];
    for (std::size_t st = 0; st < n; ++st)
      if (is_fixed(static_cast<StateId>(st))) low[st] = fixed_value(static_cast<StateId>(st));
    for (std::uint32_t i = 0; i < nr; ++i) low[reach[i]] = l[i];
  }
  const double* lw = low.data();
  const double* cost = m.cost.data();
  const StateId* target = m.target.data();
  const auto& lists = prep.check_lists();
  const double* prob = m.probability.data();
  constexpr double ulp = 1.2e-16;
  bool failed = false;
  const std::size_t before = reach.size();
  for (std::uint32_t i = 0; i < nr; ++i) {
    const StateId s = reach[i];
    const double li = l[i], base = li + 4.0 * ulp * std::abs(li);
    // One-outcome choices (3 terms in the rounding bound): no exp/log.
    const double e1 = (lg ? 16.0 : 4.0) * 3.0 * ulp;
    const auto j0 = lists.single_begin[s], j1 = lists.single_begin[s + 1];
    updates += j1 - j0;
    for (auto j = j0; j < j1; ++j) {
      const auto t = lists.single_t[j];
      const double q = lg ? lnp[t] + lambda * cost[t] + lw[target[t]] : prob[t] * (cost[t] + lw[target[t]]);
      if (!(q >= base + e1 * (std::abs(q) + 1.0))) {  // (q = +inf holds)
        failed = true;
        if (!visit(target[t])) return false;
      }
    }
    for (auto j = lists.multi_begin[s]; j < lists.multi_begin[s + 1]; ++j) {
      const auto k = lists.multi_k[j];
      const auto t0 = m.choice_begin[k], t1 = m.choice_begin[k + 1];
      updates += t1 - t0;
      const double nterms = static_cast<double>(t1 - t0 + 2);
      double q, err;
      if (lg) {
        double mx = -kInf;
        for (auto t = t0; t < t1; ++t) mx = std::max(mx, lnp[t] + lambda * cost[t] + lw[target[t]]);
        if (!(mx < kInf)) continue;  // an infinite lower bound: the check holds
        if (mx == -kInf) return false;
        double sum = 0;
        for (auto t = t0; t < t1; ++t) sum += std::exp(lnp[t] + lambda * cost[t] + lw[target[t]] - mx);
        q = mx + std::log(sum);
        err = 16.0 * nterms * ulp * (std::abs(q) + 1.0);
      } else {
        q = 0;
        double mag = 0;
        for (auto t = t0; t < t1; ++t) {
          const double x = prob[t] * (cost[t] + lw[target[t]]);
          q += x;
          mag += std::abs(x);
        }
        err = 4.0 * nterms * ulp * (mag + 1.0);
      }
      if (!(q >= base + err)) {
        failed = true;
        for (auto t = t0; t < t1; ++t)
          if (!visit(target[t])) return false;
      }
    }
  }
  if (!failed) break;
  if (reach.size() == before || round + 1 >= kMaxRounds) return false;  // a genuinely better choice
  }
  // Certified: the result (bracket valid on R; elsewhere the policy's warm values and bounds).
  SolveResult r;
  r.solved_gamma = opt.gamma;
  r.solved_dead_ends = opt.dead_ends;
  r.solved_dead_end_penalty = opt.dead_end_penalty;
  r.model_fingerprint = prep.fp;
  r.policy = warm.policy;
  r.lower_value = warm.lower_value;
  r.value.assign(n, kInf);
  for (std::size_t s = 0; s < n; ++s)
    if (is_fixed(static_cast<StateId>(s))) r.value[s] = r.lower_value[s] = fixed_value(static_cast<StateId>(s)) / (lg ? lambda : 1.0);
  for (std::uint32_t i = 0; i < nr; ++i) {
    const double sc = lg ? lambda : 1.0;
    r.value[reach[i]] = val[i] / sc;
    r.lower_value[reach[i]] = std::min(val[i], std::max(l[i], lg ? lambda * warm.lower_value[reach[i]] : warm.lower_value[reach[i]])) / sc;
  }
  r.value_at_initial = r.upper_bound = r.value[s0];
  r.lower_bound = r.lower_value[s0];
  r.transition_updates = updates;
  fill_policy_figures(m, opt, r, &prep.p0);
  out = std::move(r);
  return true;
}

}  // namespace riskplan::mdp
