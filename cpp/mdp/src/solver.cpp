#include "solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace riskplan::mdp::solver {

std::string choice_name(const ExplicitMdp& m, StateId s, std::uint64_t k) {
  std::string out = "state " + std::to_string(s);
  if (!m.state_labels.empty() && !m.state_labels[s].empty()) out += " (" + m.state_labels[s] + ")";
  out += ", choice " + std::to_string(k - m.state_begin[s]);
  if (!m.choice_labels.empty() && !m.choice_labels[k].empty()) out += " (" + m.choice_labels[k] + ")";
  return out;
}

void Naming::throw_unbounded(StateId s, std::uint64_t k) const {
  if (names) {  // renumbered model: name the original state and choice
    const StateId o = old_of[s];
    k = names->state_begin[o] + (k - m.state_begin[s]);
    s = o;
  }
  throw std::invalid_argument(
      "solve: the optimum is unbounded below: a reward-gaining cycle through " + choice_name(names ? *names : m, s, k) +
      " can be repeated forever (negative expected cost per round" +
      std::string(mode == Mode::Log ? ", transformed spectral radius below 1" : "") + ")");
}

Solver::Solver(const ExplicitMdp& model, Mode md, double lambda, const std::vector<std::uint8_t>* allowed_choices,
               const double* lnp)
    : m(model),
      mode(md),
      allowed(allowed_choices),
      fixed(model.num_states(), 0),
      lo(model.num_states(), 0.0),
      hi(model.num_states(), 0.0),
      policy(model.num_states(), -1),
      naming{model, md},
      builder(model, md, allowed_choices, lnp),
      kernel(md, lambda, lo, hi),
      blocks(kernel, naming, lo, warm) {}

void Solver::fix_terminals(const std::vector<std::uint8_t>& p0, double dead_value, const std::vector<double>* warm_lower) {
  const std::size_t n = m.num_states();
  const double unit = mode == Mode::Log ? kernel.lambda : 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (m.is_goal(static_cast<StateId>(i))) {
      fixed[i] = 1;
    } else if (p0[i]) {
      fixed[i] = 1;
      lo[i] = hi[i] = unit * dead_value;
    }
  }
  if (!warm_lower) return;
  warm.assign(n, -kInf);
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed[i]) continue;
    const double w = (*warm_lower)[i];
    if (w == kInf) {
      fixed[i] = 1;
      lo[i] = hi[i] = kInf;
      for (auto k = m.state_begin[i]; k < m.state_begin[i + 1]; ++k)
        if (ok(k)) { policy[i] = static_cast<std::int32_t>(k - m.state_begin[i]); break; }
    } else if (w > -kInf) {
      warm[i] = unit * w;
    }
  }
}

void Solver::solve_singleton(StateId s) {
  double best_lo = maximize() ? -kInf : kInf, best_hi = best_lo;
  std::int32_t best = -1, first = -1;
  for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
    if (!ok(k)) continue;
    if (first < 0) first = static_cast<std::int32_t>(k - m.state_begin[s]);
    const auto tb = m.choice_begin[k], te = m.choice_begin[k + 1];
    singleton_updates += te - tb;
    double qlo, qhi;
    if (mode == Mode::Log && te == tb + 1 && m.target[tb] != s) {
      // One outcome (a deterministic action): no exp/log; bitwise the general formula's value.
      const double base = builder.log_p(tb) + kernel.lambda * m.cost[tb];
      qlo = base + lo[m.target[tb]];
      qhi = base + hi[m.target[tb]];
    } else if (mode == Mode::Log) {
      // Max-shifted sums: one exp per term (two where the lower and upper exit values differ).
      double mlo = -kInf, mhi = -kInf, mself = -kInf;
      bool exits = false, same = true;
      for (auto t = tb; t < te; ++t) {
        const StateId x = m.target[t];
        const double base = builder.log_p(t) + kernel.lambda * m.cost[t];
        if (x == s) {
          mself = std::max(mself, base);
        } else {
          exits = true;
          mlo = std::max(mlo, base + lo[x]);
          mhi = std::max(mhi, base + hi[x]);
          same = same && lo[x] == hi[x];
        }
      }
      double slo = 0, shi = 0, sself = 0;
      const bool flo = mlo < kInf, fhi = mhi < kInf && !same;
      for (auto t = tb; t < te; ++t) {
        const StateId x = m.target[t];
        const double base = builder.log_p(t) + kernel.lambda * m.cost[t];
        if (x == s) {
          sself += std::exp(base - mself);
        } else {
          if (flo) slo += std::exp(base + lo[x] - mlo);
          if (fhi) shi += std::exp(base + hi[x] - mhi);
        }
      }
      const double self = mself == -kInf ? -kInf : mself + std::log(sself);
      const double elo = !flo || mlo == -kInf ? mlo : mlo + std::log(slo);
      const double ehi = same ? elo : (!(mhi < kInf) || mhi == -kInf ? mhi : mhi + std::log(shi));
      if (!exits) {
        if (self < 0) naming.throw_unbounded(s, k);
        continue;  // a closed loop that never terminates: not proper
      }
      if (self >= 0) {
        qlo = qhi = kInf;  // p e^(lambda c) >= 1: the retry loop diverges
      } else {
        const double shrink = -std::log1p(-std::exp(self));
        qlo = elo + shrink;
        qhi = ehi + shrink;
      }
    } else {
      double elo = 0, ehi = 0, exit_mass = 0, self_cost = 0;
      for (auto t = tb; t < te; ++t) {
        const double p = m.probability[t];
        if (m.target[t] == s) {
          self_cost += p * m.cost[t];
        } else {
          exit_mass += p;
          if (mode == Mode::Prob) {
            elo += p * lo[m.target[t]];
            ehi += p * hi[m.target[t]];
          } else {
            elo += p * (m.cost[t] + lo[m.target[t]]);
            ehi += p * (m.cost[t] + hi[m.target[t]]);
          }
        }
      }
      if (exit_mass <= 0) {
        if (mode == Mode::Cost && self_cost < 0) naming.throw_unbounded(s, k);
        continue;
      }
      if (mode == Mode::Prob) {
        qlo = elo / exit_mass;
        qhi = ehi / exit_mass;
      } else {
        qlo = (elo + self_cost) / exit_mass;
        qhi = (ehi + self_cost) / exit_mass;
      }
    }
    const auto idx = static_cast<std::int32_t>(k - m.state_begin[s]);
    if (maximize()) {
      // The policy maximizes the lower value, which is then a sound value of the policy.
      if (qlo > best_lo || best < 0) { best_lo = qlo; best = idx; }
      best_hi = std::max(best_hi, qhi);
    } else {
      best_lo = std::min(best_lo, qlo);
      if (qhi < best_hi || best < 0) { best_hi = qhi; best = idx; }
    }
  }
  if (best < 0) {  // no proper choice
    lo[s] = hi[s] = maximize() ? 0.0 : kInf;
    policy[s] = first;
    return;
  }
  lo[s] = std::min(best_lo, best_hi);
  hi[s] = std::max(best_hi, lo[s]);
  if (!warm.empty()) lo[s] = std::min(std::max(lo[s], warm[s]), hi[s]);
  policy[s] = best;
}

void Solver::commit(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& vlo,
            const std::vector<double>& vhi) {
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) {
      const StateId s = b.members[b.super_members[j]];
      lo[s] = std::min(vlo[u], vhi[u]);
      hi[s] = vhi[u];
      if (maximize()) {
        lo[s] = vlo[u];
        hi[s] = std::max(vlo[u], vhi[u]);
      }
      policy[s] = -1;
    }
    if (pol.empty() || pol[u] == kNone) {
      for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) {
        const StateId s = b.members[b.super_members[j]];
        for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k)
          if (ok(k)) { policy[s] = static_cast<std::int32_t>(k - m.state_begin[s]); break; }
      }
      continue;
    }
    const auto k = pol[u];
    const StateId owner = b.members[b.owner[k]];
    policy[owner] = static_cast<std::int32_t>(b.gch[k] - m.state_begin[owner]);
    if (!b.is_mec[u]) continue;
    // Inside the end component: move towards the owner through internal zero-cost choices
    // (backward layering; O(members * choices) per layer).
    std::vector<std::uint8_t> assigned(b.members.size(), 0);
    assigned[b.owner[k]] = 1;
    for (bool progress = true; progress;) {
      progress = false;
      for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) {
        const std::uint32_t i = b.super_members[j];
        if (assigned[i]) continue;
        const StateId s = b.members[i];
        for (auto kk = m.state_begin[s]; kk < m.state_begin[s + 1]; ++kk) {
          if (!ok(kk) || !builder.internal_to(b, kk, u)) continue;
          bool hits = false;
          for (auto t = m.choice_begin[kk]; t < m.choice_begin[kk + 1] && !hits; ++t) hits = assigned[builder.local(m.target[t])];
          if (hits) {
            policy[s] = static_cast<std::int32_t>(kk - m.state_begin[s]);
            assigned[i] = 1;
            progress = true;
            break;
          }
        }
      }
    }
  }
}

void Solver::solve_members(std::vector<StateId>& members, const Block* tmpl) {
  while (!members.empty()) {
    if (members.size() == 1 && !tmpl) {
      solve_singleton(members[0]);
      return;
    }
    // The cached structure is used in place (read-only; the numbers live in num).
    if (tmpl) {
      builder.place(*tmpl);
    } else {
      builder.build(members, scratch);
    }
    const Block& b = tmpl ? *tmpl : scratch;
    tmpl = nullptr;
    std::vector<StateId> gone;
    try {
      BlockSolver::Values out;
      gone = blocks.solve(b, out);
      if (gone.empty()) commit(b, out.pol, out.vlo, out.vhi);
    } catch (...) {
      builder.release(b);
      throw;
    }
    builder.release(b);
    if (gone.empty()) return;
    for (StateId s : gone) {
      lo[s] = hi[s] = kInf;
      fixed[s] = 1;
      for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k)
        if (ok(k)) { policy[s] = static_cast<std::int32_t>(k - m.state_begin[s]); break; }
    }
    std::vector<StateId> rest;
    for (StateId s : members)
      if (!fixed[s]) rest.push_back(s);
    members.swap(rest);
  }
}

void Solver::run(const PreparedMode* pm, const SccDecomposition* given) {
  SccDecomposition own;
  if (!pm && !given) own = strongly_connected_components(m, allowed, &fixed);
  const SccDecomposition& scc = pm ? pm->scc : given ? *given : own;
  std::vector<StateId> members;
  // Software prefetch along the solve order (unprepared models, whose ids are not in that
  // order): the model's rows of the states a few components ahead, in stages, since each load
  // depends on the one before (state_begin -> choice_begin -> target, probability, cost -> the
  // successors' values). Why: ippc2006 tireworld p05 spends most of its solve waiting for these
  // scattered rows, not computing.
  const StateId* order = scc.states.data();
  const std::size_t npos = scc.states.size();
  std::size_t prefetched = 0;  // positions whose four stages have all been issued
  auto prefetch_ahead = [&](std::size_t pos) {
    if (pm) return;  // the renumbered model is in solve order already
    constexpr std::size_t kA = 48, kB = 32, kC = 16, kD = 8;
    for (std::size_t q = std::max(prefetched, pos > 64 ? pos - 64 : 0); q < pos; ++q) {
      if (q + kA < npos) __builtin_prefetch(&m.state_begin[order[q + kA]]);
      if (q + kB < npos) __builtin_prefetch(&m.choice_begin[m.state_begin[order[q + kB]]]);
      if (q + kC < npos) {
        const auto t0 = m.choice_begin[m.state_begin[order[q + kC]]];
        __builtin_prefetch(&m.target[t0]);
        __builtin_prefetch(&m.probability[t0]);
        __builtin_prefetch(&m.cost[t0]);
      }
      if (q + kD < npos) {
        const StateId x = order[q + kD];
        const auto t1 = m.choice_begin[m.state_begin[x + 1]];
        for (auto t = m.choice_begin[m.state_begin[x]]; t < t1; ++t) {
          __builtin_prefetch(&lo[m.target[t]]);
          __builtin_prefetch(&hi[m.target[t]]);
        }
      }
    }
    prefetched = std::max(prefetched, pos);
  };
  for (std::size_t c = 0; c < scc.num_components(); ++c) {
    const auto b0 = scc.begin[c], b1 = scc.begin[c + 1];
    prefetch_ahead(b1);
    if (b1 - b0 == 1) {
      if (!fixed[scc.states[b0]]) solve_singleton(scc.states[b0]);
      continue;
    }
    members.clear();
    for (auto i = b0; i < b1; ++i)
      if (!fixed[scc.states[i]]) members.push_back(scc.states[i]);
    if (members.empty()) continue;
    // The cached structure applies when no member is fixed (e.g. inherited infinite by a warm start).
    const Block* tmpl = pm && members.size() == b1 - b0 ? &pm->blocks[pm->block_of[c]] : nullptr;
    solve_members(members, tmpl);
  }
}

}  // namespace riskplan::mdp::solver
