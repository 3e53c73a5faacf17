#include "riskplan/mdp/evaluate.hpp"

#include <Eigen/SparseCore>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "detail.hpp"
#include "riskplan/mdp/graph.hpp"

namespace riskplan::mdp {

namespace {

using detail::kInf;
using detail::kNone;

/// Solves (I - P) systems of one chain SCC: sparse LU up to a few thousand states, BiCGSTAB
/// (tolerance 1e-15, diagonal preconditioner) above, falling back to LU if it does not converge.
struct LinearSolver {
  using SpMat = Eigen::SparseMatrix<double>;
  const SpMat& a;
  bool ok = true;
  bool iterative;
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
  Eigen::BiCGSTAB<SpMat> it;
  explicit LinearSolver(const SpMat& m) : a(m), iterative(m.rows() > 3000) {
    if (iterative) {
      it.setTolerance(1e-15);
      it.setMaxIterations(10000);
      it.compute(a);
      if (it.info() != Eigen::Success) iterative = false;
    }
    if (!iterative) {
      lu.compute(a);
      ok = lu.info() == Eigen::Success;
    }
  }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) {
    if (iterative) {
      Eigen::VectorXd x = it.solve(b);
      if (it.info() == Eigen::Success || it.error() < 1e-12) return x;
      iterative = false;
      lu.compute(a);
      ok = lu.info() == Eigen::Success;
    }
    if (!ok) throw std::runtime_error("evaluate_policy: singular chain system");
    return lu.solve(b);
  }
};

enum Kind : std::uint8_t { kTransient = 0, kGoal = 1, kDead = 2 };

/// The Markov chain of a policy from the initial state with terminal classification.
struct Chain {
  std::vector<StateId> states;       // reachable, in BFS order
  std::vector<std::uint8_t> kind;    // per global state (valid for reachable ones)
  std::vector<std::uint64_t> choice; // per global state: global choice (transient only)
};

void check_policy(const ExplicitMdp& m, const Policy& policy, const char* who) {
  if (policy.size() != m.num_states())
    throw std::invalid_argument(std::string(who) + ": policy has " + std::to_string(policy.size()) +
                                " entries, the MDP has " + std::to_string(m.num_states()) + " states");
  for (std::size_t s = 0; s < policy.size(); ++s)
    if (policy[s] >= 0 && static_cast<std::size_t>(policy[s]) >= m.num_choices(static_cast<StateId>(s)))
      throw std::invalid_argument(std::string(who) + ": policy[" + std::to_string(s) + "] = " +
                                  std::to_string(policy[s]) + " is not a choice of that state");
}

Chain make_chain(const ExplicitMdp& m, const Policy& policy, const std::vector<std::uint8_t>* p0_in = nullptr) {
  const std::size_t n = m.num_states();
  Chain ch;
  ch.kind.assign(n, kTransient);
  ch.choice.assign(n, 0);
  std::vector<std::uint8_t> p0_own;
  if (!p0_in) p0_own = prob0_max(m);
  const std::vector<std::uint8_t>& p0 = p0_in ? *p0_in : p0_own;
  std::vector<std::uint8_t> seen(n, 0);
  ch.states.push_back(m.initial);
  seen[m.initial] = 1;
  for (std::size_t h = 0; h < ch.states.size(); ++h) {
    const StateId s = ch.states[h];
    if (m.is_goal(s)) { ch.kind[s] = kGoal; continue; }
    if (p0[s] || policy[s] < 0) { ch.kind[s] = kDead; continue; }
    const auto k = m.state_begin[s] + static_cast<std::uint64_t>(policy[s]);
    ch.choice[s] = k;
    for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
      if (!seen[m.target[t]]) {
        seen[m.target[t]] = 1;
        ch.states.push_back(m.target[t]);
      }
  }
  // States that cannot reach a terminal under the policy loop forever: dead ends of the policy.
  std::vector<std::uint32_t> local(n, kNone);
  for (std::uint32_t i = 0; i < ch.states.size(); ++i) local[ch.states[i]] = i;
  const auto nr = static_cast<std::uint32_t>(ch.states.size());
  std::vector<std::uint32_t> rb(nr + 1, 0), radj;
  for (std::uint32_t i = 0; i < nr; ++i) {
    const StateId s = ch.states[i];
    if (ch.kind[s] != kTransient) continue;
    for (auto t = m.choice_begin[ch.choice[s]]; t < m.choice_begin[ch.choice[s] + 1]; ++t) ++rb[local[m.target[t]] + 1];
  }
  for (std::uint32_t i = 0; i < nr; ++i) rb[i + 1] += rb[i];
  radj.resize(rb[nr]);
  std::vector<std::uint32_t> fill(rb.begin(), rb.end() - 1);
  for (std::uint32_t i = 0; i < nr; ++i) {
    const StateId s = ch.states[i];
    if (ch.kind[s] != kTransient) continue;
    for (auto t = m.choice_begin[ch.choice[s]]; t < m.choice_begin[ch.choice[s] + 1]; ++t)
      radj[fill[local[m.target[t]]]++] = i;
  }
  std::vector<std::uint8_t> ok(nr, 0);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t i = 0; i < nr; ++i)
    if (ch.kind[ch.states[i]] != kTransient) { ok[i] = 1; queue.push_back(i); }
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (auto j = rb[queue[h]]; j < rb[queue[h] + 1]; ++j)
      if (!ok[radj[j]]) { ok[radj[j]] = 1; queue.push_back(radj[j]); }
  for (std::uint32_t i = 0; i < nr; ++i)
    if (!ok[i]) ch.kind[ch.states[i]] = kDead;
  return ch;
}

}  // namespace

PolicyEvaluation evaluate_policy(const ExplicitMdp& m, const Policy& policy, double gamma, const SolveOptions& opt) {
  return detail::evaluate_policy_p0(m, policy, gamma, opt, nullptr);
}

PolicyEvaluation detail::evaluate_policy_p0(const ExplicitMdp& m, const Policy& policy, double gamma,
                                            const SolveOptions& opt, const std::vector<std::uint8_t>* p0) {
  opt.validate();
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw std::invalid_argument("evaluate_policy: gamma must be in (0, 1], got " + std::to_string(gamma));
  if (m.num_states() == 0) throw std::invalid_argument("evaluate_policy: the MDP has no states");
  check_policy(m, policy, "evaluate_policy");
  const bool log_mode = gamma < 1.0;
  const double lambda = log_mode ? -std::log(gamma) : 0.0;
  const double dval = opt.dead_ends == DeadEndMode::Penalty ? opt.dead_end_penalty : 0.0;
  const std::size_t n = m.num_states();
  const Chain ch = make_chain(m, policy, p0);

  std::vector<double> x(n, 0.0), m1(n, 0.0), var(n, 0.0), w(n, 0.0);
  for (StateId s : ch.states) {
    if (ch.kind[s] == kGoal) { x[s] = 1; m1[s] = 0; w[s] = 0; }
    if (ch.kind[s] == kDead) { x[s] = 0; m1[s] = dval; w[s] = lambda * dval; }
  }
  // SCCs of the chain (transient states only), successors first.
  std::vector<std::uint32_t> local(n, kNone);
  for (std::uint32_t i = 0; i < ch.states.size(); ++i) local[ch.states[i]] = i;
  const auto nr = static_cast<std::uint32_t>(ch.states.size());
  auto transient = [&](std::uint32_t i) { return ch.kind[ch.states[i]] == kTransient; };
  auto comps = detail::tarjan(
      nr,
      [&](std::uint32_t i) -> std::uint64_t { return transient(i) ? m.choice_begin[ch.choice[ch.states[i]]] : 0; },
      [&](std::uint32_t i) -> std::uint64_t { return transient(i) ? m.choice_begin[ch.choice[ch.states[i]] + 1] : 0; },
      [&](std::uint64_t t) -> std::int64_t {
        const auto j = local[m.target[t]];
        return transient(j) ? static_cast<std::int64_t>(j) : -1;
      },
      transient);
  std::vector<std::uint32_t> pos(nr, kNone);
  for (std::size_t c = 0; c < comps.size(); ++c) {
    const auto b = comps.begin[c], e = comps.begin[c + 1];
    const auto sz = e - b;
    auto in_comp = [&](StateId t) { return local[t] != kNone && comps.comp[local[t]] == c; };
    if (sz == 1) {
      const StateId s = ch.states[comps.nodes[b]];
      const auto k = ch.choice[s];
      double exit = 0, sx = 0, sm = 0, self_c = 0, self_c2 = 0, el = -kInf, self_l = -kInf;
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const double p = m.probability[t], cst = m.cost[t];
        const StateId u = m.target[t];
        if (log_mode) {
          const double base = std::log(p) + lambda * cst;
          if (u == s) self_l = detail::log_add(self_l, base);
          else el = detail::log_add(el, base + w[u]);
        }
        if (u == s) {
          self_c += p * cst;
          self_c2 += p * cst * cst;
        } else {
          exit += p;
          sx += p * x[u];
          sm += p * (cst + m1[u]);
        }
      }
      x[s] = sx / exit;
      m1[s] = (sm + self_c) / exit;
      double sv = self_c2;
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId u = m.target[t];
        if (u == s) continue;
        const double d = m.cost[t] + m1[u] - m1[s];
        sv += m.probability[t] * (d * d + var[u]);
      }
      var[s] = sv / exit;
      if (log_mode) w[s] = self_l >= 0 ? kInf : el - std::log1p(-std::exp(self_l));
      continue;
    }
    for (auto i = b; i < e; ++i) pos[comps.nodes[i]] = i - b;
    using SpMat = Eigen::SparseMatrix<double>;
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::VectorXd rx(sz), rm(sz);
    for (std::uint32_t i = 0; i < sz; ++i) {
      const StateId s = ch.states[comps.nodes[b + i]];
      trip.emplace_back(i, i, 1.0);
      double sx = 0, sm = 0;
      const auto k = ch.choice[s];
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId u = m.target[t];
        const double p = m.probability[t];
        sm += p * m.cost[t];
        if (in_comp(u)) {
          trip.emplace_back(i, pos[local[u]], -p);
        } else {
          sx += p * x[u];
          sm += p * m1[u];
        }
      }
      rx[i] = sx;
      rm[i] = sm;
    }
    SpMat a(sz, sz);
    a.setFromTriplets(trip.begin(), trip.end());
    LinearSolver lu(a);
    const Eigen::VectorXd sx = lu.solve(rx), sm = lu.solve(rm);
    for (std::uint32_t i = 0; i < sz; ++i) {
      const StateId s = ch.states[comps.nodes[b + i]];
      x[s] = sx[i];
      m1[s] = sm[i];
    }
    Eigen::VectorXd rv(sz);
    for (std::uint32_t i = 0; i < sz; ++i) {
      const StateId s = ch.states[comps.nodes[b + i]];
      double acc = 0;
      const auto k = ch.choice[s];
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId u = m.target[t];
        const double d = m.cost[t] + m1[u] - m1[s];
        acc += m.probability[t] * (d * d + (in_comp(u) ? 0.0 : var[u]));
      }
      rv[i] = acc;
    }
    const Eigen::VectorXd sv = lu.solve(rv);
    for (std::uint32_t i = 0; i < sz; ++i) var[ch.states[comps.nodes[b + i]]] = std::max(0.0, sv[i]);
    if (log_mode) {
      // Scaled solve: W = scale + ln y with (I - M') y = b', M'_st = P e^(lambda c + scale_t - scale_s).
      std::vector<double> scale(sz, kInf);
      for (std::uint32_t i = 0; i < sz; ++i) {
        const StateId s = ch.states[comps.nodes[b + i]];
        const auto k = ch.choice[s];
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
          if (!in_comp(m.target[t])) scale[i] = std::min(scale[i], lambda * m.cost[t] + w[m.target[t]]);
      }
      double fallback = kInf;
      for (double v : scale)
        if (std::isfinite(v)) fallback = std::min(fallback, v);
      if (!std::isfinite(fallback)) fallback = 0;
      for (double& v : scale)
        if (!std::isfinite(v)) v = fallback;
      bool finite = true;
      for (int round = 0; round < 4 && finite; ++round) {
        trip.clear();
        Eigen::VectorXd rb(sz);
        for (std::uint32_t i = 0; i < sz; ++i) {
          const StateId s = ch.states[comps.nodes[b + i]];
          trip.emplace_back(i, i, 1.0);
          double ext = -kInf;
          const auto k = ch.choice[s];
          for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
            const StateId u = m.target[t];
            const double base = std::log(m.probability[t]) + lambda * m.cost[t];
            if (in_comp(u)) trip.emplace_back(i, pos[local[u]], -std::exp(base + scale[pos[local[u]]] - scale[i]));
            else ext = detail::log_add(ext, base + w[u]);
          }
          if (ext == kInf) finite = false;
          rb[i] = ext == -kInf ? 0.0 : std::exp(ext - scale[i]);
        }
        if (!finite) break;
        SpMat ml(sz, sz);
        ml.setFromTriplets(trip.begin(), trip.end());
        LinearSolver lul(ml);
        if (!lul.ok) { finite = false; break; }
        const Eigen::VectorXd y = lul.solve(rb);
        double change = 0;
        for (std::uint32_t i = 0; i < sz; ++i) {
          if (!(y[i] > 0) || !std::isfinite(y[i])) { finite = false; break; }
          change = std::max(change, std::abs(std::log(y[i])));
          scale[i] += std::log(y[i]);
        }
        if (change < 1e-13) break;
      }
      for (std::uint32_t i = 0; i < sz; ++i) w[ch.states[comps.nodes[b + i]]] = finite ? scale[i] : kInf;
    }
  }
  PolicyEvaluation ev;
  const StateId s0 = m.initial;
  ev.goal_probability = std::min(1.0, std::max(0.0, x[s0]));
  ev.dead_end_probability = 1.0 - ev.goal_probability;
  ev.expected_cost = m1[s0];
  ev.cost_variance = var[s0];
  ev.certainty_equivalent = log_mode ? w[s0] / lambda : m1[s0];
  ev.reachable_states = ch.states.size();
  return ev;
}

CostDistribution cost_distribution(const ExplicitMdp& m, const Policy& policy, const SolveOptions& opt,
                                   double tail_mass, std::size_t max_steps) {
  opt.validate();
  if (!(tail_mass >= 0.0)) throw std::invalid_argument("cost_distribution: tail_mass must be >= 0");
  if (m.num_states() == 0) throw std::invalid_argument("cost_distribution: the MDP has no states");
  check_policy(m, policy, "cost_distribution");
  const double dval = opt.dead_ends == DeadEndMode::Penalty ? opt.dead_end_penalty : 0.0;
  const Chain ch = make_chain(m, policy);
  struct Entry {
    StateId s;
    double cost, prob;
  };
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); };
  std::vector<std::pair<double, double>> absorbed, at_goal, at_dead_end;  // (cost, prob)
  CostDistribution out;
  auto absorb = [&](StateId s, double c, double p) {
    if (ch.kind[s] == kGoal) {
      absorbed.emplace_back(c, p);
      at_goal.emplace_back(c, p);
    } else {
      absorbed.emplace_back(c + dval, p);
      at_dead_end.emplace_back(c, p);
      out.dead_end_probability += p;
    }
  };
  std::vector<Entry> cur, next;
  if (ch.kind[m.initial] != kTransient) absorb(m.initial, 0.0, 1.0);
  else cur.push_back({m.initial, 0.0, 1.0});
  for (std::size_t step = 0; !cur.empty(); ++step) {
    double mass = 0;
    for (const auto& e : cur) mass += e.prob;
    if (mass <= tail_mass || step >= max_steps) {
      out.truncated_mass = mass;
      break;
    }
    next.clear();
    for (const auto& e : cur) {
      const auto k = ch.choice[e.s];
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId u = m.target[t];
        const double c = e.cost + m.cost[t], p = e.prob * m.probability[t];
        if (ch.kind[u] != kTransient) absorb(u, c, p);
        else next.push_back({u, c, p});
      }
    }
    std::sort(next.begin(), next.end(), [](const Entry& a, const Entry& b) {
      return a.s != b.s ? a.s < b.s : a.cost < b.cost;
    });
    cur.clear();
    for (const auto& e : next) {
      if (!cur.empty() && cur.back().s == e.s && close(cur.back().cost, e.cost)) cur.back().prob += e.prob;
      else cur.push_back(e);
    }
  }
  auto merge = [&](std::vector<std::pair<double, double>>& outcomes, std::vector<double>& values,
                   std::vector<double>& probabilities) {
    std::sort(outcomes.begin(), outcomes.end());
    for (const auto& [c, p] : outcomes) {
      if (!values.empty() && close(values.back(), c)) probabilities.back() += p;
      else {
        values.push_back(c);
        probabilities.push_back(p);
      }
    }
  };
  merge(absorbed, out.values, out.probabilities);
  merge(at_goal, out.goal_values, out.goal_probabilities);
  merge(at_dead_end, out.dead_end_values, out.dead_end_probabilities);
  return out;
}

}  // namespace riskplan::mdp
