#include <algorithm>
#include <cmath>

#include "block_solver.hpp"

namespace riskplan::mdp::solver {

void BlockSolver::set_time_limit(double seconds, std::chrono::steady_clock::time_point from) {
  has_deadline = seconds > 0;
  if (has_deadline)
    deadline = from +
               std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

std::vector<StateId> BlockSolver::solve(const Block& b, Values& out) {
  interrupt();
  updates += kernel.fill(b);
  std::vector<double> vlo(b.ns), vhi(b.ns, kernel.maximize() ? 1.0 : kInf);
  std::vector<std::uint32_t> pol;
  const double target = std::max(0.5 * eps_int, num.exit_gap + 0.01 * eps_int);
  if (mode != Mode::Prob && !b.nonneg) {
    pol = policy_iteration(b, vhi);
    for (std::uint32_t u = 0; u < b.ns; ++u) vlo[u] = vhi[u] - num.exit_gap;
  } else {
    if (mode == Mode::Prob) {
      std::fill(vlo.begin(), vlo.end(), 0.0);
      std::fill(vhi.begin(), vhi.end(), 1.0);
    } else {
      const double st = std::isfinite(num.start) ? num.start : (num.start == kInf ? kInf : 0.0);
      std::fill(vlo.begin(), vlo.end(), st);
      if (!warm.empty() && st < kInf) {
        // Both are lower bounds; in a collapsed end component every member has the same value.
        for (std::uint32_t u = 0; u < b.ns; ++u)
          for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j)
            vlo[u] = std::max(vlo[u], warm[b.members[b.super_members[j]]]);
      }
      if (st < kInf && b.ns >= kDeterministicStartMin) deterministic_lower(b, vlo);
      if (st == kInf) {  // every exit is infinite
        std::fill(vhi.begin(), vhi.end(), kInf);
        pol = kernel.greedy(b, num.k_hi, vhi);
        updates += b.tg.size();
        out = {std::move(pol), std::move(vlo), std::move(vhi)};
        return {};
      }
    }
    // The first policy check after 1 sweep, or after 4 in blocks started from the
    // determinization bound (their greedy policy after 1-2 sweeps was usually still improper
    // among tied choices: ippc2006 elevators p06, 74 wasted checks in 63 blocks; 14% fewer
    // instructions per solve). (Measured and reverted: after 6 in blocks up to 2000 states gave
    // 7% fewer instructions on elevators p06 but 15% more time on p10 at gamma 0.9, whose
    // divergence certificates, tried at a check from the 64th sweep, then came at 96 and 192.)
    std::size_t local = 0, next_check = b.ns >= kDeterministicStartMin ? 4 : 1;

    bool small_used = false;
    double previous_check_delta = kInf;
    const double tol = 1e-3 * target;
    std::vector<double> cand, steps, lcert;
    for (;;) {
      double delta;
      const auto sweep_start = std::chrono::steady_clock::now();
      interrupt.at(sweep_start);
      if (mode == Mode::Log) {
        delta = kernel.sweep_log(b, num.k_lo, vlo);
      } else {
        delta = kernel.sweep_linear(b, num.k_lo, vlo);
        if (mode == Mode::Prob) kernel.sweep_linear(b, num.k_hi, vhi);
      }
      sweep_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count();
      ++local;
      ++sweeps;
      updates += b.tg.size() * (mode == Mode::Prob ? 2 : 1);
      sweep_updates += b.tg.size() * (mode == Mode::Prob ? 2 : 1);
      bool check = local >= next_check;
      if (!check && delta <= tol && !small_used) {
        check = true;
        small_used = true;
      }
      if (check) {
        if (local >= next_check) {
          next_check = 2 * local;
          small_used = false;
        }
        const double last_check_delta = previous_check_delta;
        previous_check_delta = delta;
        if (mode == Mode::Prob) {
          double gap = 0;
          for (std::uint32_t u = 0; u < b.ns; ++u) gap = std::max(gap, vhi[u] - vlo[u]);
          if (gap <= target) {
            pol = kernel.greedy(b, num.k_lo, vlo);
            updates += b.tg.size();
            break;
          }
        } else {
          std::vector<std::uint32_t> g;
          bool have = false;
          // The lower iterates stopped moving: the certificates get a step above their rounding
          // margins (the room target - exit_gap can be below what the checks resolve at the
          // values' magnitude: 1e-11 at values of 650 in mdp-lib's exploding blocksworld p03),
          // and a block whose bracket then still does not close ends here instead of sweeping on.
          const bool stuck = delta == 0.0 || (stalled(b, vlo, delta) && stalled(b, vlo, last_check_delta));
          if (b.ns > kExactEvaluationLimit) {
            have = optimistic_upper(b, vlo, 0.5 * target, cand, g);
            if (!have && (local >= 8 || stuck)) {
              bool done = large_block_pi(b, vlo, target, cand, g);
              if (!done && stuck && large_block_pi(b, vlo, target, cand, g, checker.rounding_step(b, vlo))) {
                done = true;
                for (std::uint32_t u = 0; u < b.ns && !resolution_hit; ++u) resolution_hit = cand[u] - vlo[u] > target;
              }
              if (done) {
                pol = g;
                vhi = cand;
                break;
              }
            }
          } else {
            g = kernel.greedy(b, num.k_lo, vlo, BellmanKernel::tie_tolerance(target));
            updates += b.tg.size();  // policy improvement: one backup of every internal transition
            have = evaluator.evaluate(b, g, vlo, cand, &steps);
          }
          if (have) {
            double gap = 0;
            for (std::uint32_t u = 0; u < b.ns; ++u) {
              cand[u] = std::max(cand[u], vlo[u]);
              gap = std::max(gap, cand[u] - vlo[u]);
            }
            if (gap > target && !feasibility_only && !steps.empty() && target > num.exit_gap) {
              // Try to close the bracket from the policy's exact value (policy-iteration style).
              double dmax = 0;
              for (double d : steps) dmax = std::max(dmax, d);
              const double tau = 0.9 * (target - num.exit_gap) / dmax;
              bool certified = tau > 0 && checker.lower_certificate(b, cand, steps, tau, lcert);
              if (!certified && stuck) {
                const double step = std::max(tau, checker.rounding_step(b, cand));
                certified = checker.lower_certificate(b, cand, steps, step, lcert);
                updates += b.tg.size();
              }
              if (certified) {
                updates += b.tg.size();  // the check backed up every internal transition
                gap = 0;
                for (std::uint32_t u = 0; u < b.ns; ++u) {
                  vlo[u] = std::max(vlo[u], std::min(lcert[u], cand[u]));
                  gap = std::max(gap, cand[u] - vlo[u]);
                }
              }
            }
            if (gap <= target || feasibility_only || stuck) {
              if (gap > target && !feasibility_only) resolution_hit = true;
              pol = g;
              vhi = cand;
              break;
            }
          } else if (mode == Mode::Log && local >= 64 && !(delta < 0.25 * last_check_delta)) {
            // The iterates are not contracting: look for a divergence certificate.
            auto cert = checker.divergence_certificate(b, vlo);
            std::vector<StateId> gone;
            for (std::uint32_t u = 0; u < b.ns; ++u)
              if (cert[u] || vlo[u] == kInf)
                for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) gone.push_back(b.members[b.super_members[j]]);
            if (!gone.empty()) return gone;
          } else if (stuck && b.ns > kExactEvaluationLimit) {
            // No certificate closed at the iterates' fixpoint: the greedy policy's exact value
            // bounds the block from above (as at a limit), the iterates from below.
            g = kernel.greedy(b, num.k_lo, vlo);
            updates += b.tg.size();
            if (evaluator.evaluate(b, g, vlo, cand)) {
              for (std::uint32_t u = 0; u < b.ns; ++u) cand[u] = std::max(cand[u], vlo[u]);
              resolution_hit = true;
              pol = g;
              vhi = cand;
              break;
            }
          }
        }
      }
      const bool out_of_time = has_deadline && (local & 7) == 0 && std::chrono::steady_clock::now() > deadline;
      if (sweeps >= max_sweeps || out_of_time) {
        (out_of_time ? time_limit_hit : sweep_limit_hit) = true;
        pol = kernel.greedy(b, num.k_lo, vlo);
        updates += b.tg.size();
        if (mode != Mode::Prob && !evaluator.evaluate(b, pol, vlo, vhi)) std::fill(vhi.begin(), vhi.end(), kInf);
        break;
      }
    }
  }
  out = {std::move(pol), std::move(vlo), std::move(vhi)};
  return {};
}

std::vector<std::uint32_t> BlockSolver::policy_iteration(const Block& b, std::vector<double>& v) {
  auto pol = evaluator.attractor(b);
  std::vector<double> scale(b.ns, 0.0), val;
  if (mode == Mode::Log) {
    // A finite scale estimate: a few sweeps of the policy's own log-space operator.
    for (std::uint32_t u = 0; u < b.ns; ++u) scale[u] = std::isfinite(num.start) ? num.start : 0.0;
    for (int it = 0; it < 50; ++it)
      for (std::uint32_t u = 0; u < b.ns; ++u)
        if (pol[u] != kNone) {
          const double q = kernel.q_log(b, pol[u], num.k_hi[pol[u]], scale);
          if (std::isfinite(q)) scale[u] = q;
        }
  }
  for (std::size_t iter = 0;; ++iter) {
    if (!evaluator.evaluate(b, pol, scale, val)) {
      // Proper (attractor) start, but infinite utility (Log), or no proper policy at all.
      pi_infeasible = true;
      std::fill(v.begin(), v.end(), kInf);
      return pol;
    }
    ++sweeps;
    updates += b.tg.size();
    const bool changed = kernel.improve_policy(b, num.k_hi, val, pol, 1e-12);
    if (!changed || iter > 100000) {
      v = val;
      return pol;
    }
    const auto good = evaluator.reaches_exit(b, pol);
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (!good[u]) {
        const auto k = pol[u];
        naming.throw_unbounded(b.members[b.owner[k]], b.gch[k]);
      }
    scale = val;
  }
}

bool BlockSolver::large_block_pi(const Block& b, std::vector<double>& vlo, double target, std::vector<double>& vhi,
                    std::vector<std::uint32_t>& pol, double tau_min) {
  if (target <= num.exit_gap && !(tau_min > 0)) return false;
  auto g = kernel.greedy(b, num.k_lo, vlo, BellmanKernel::tie_tolerance(target));
  {
    // Make it proper: states that do not reach an exit under g take the attractor's choice
    // (which moves closer to an exit or to a state that reaches one).
    const auto good = evaluator.reaches_exit(b, g);
    std::vector<std::uint32_t> att;
    for (std::uint32_t i = 0; i < b.ns; ++i)
      if (!good[i]) {
        if (att.empty()) att = evaluator.attractor(b);
        g[i] = att[i];
      }
  }
  std::vector<double> val, d, u, l, scale = vlo;
  for (int iter = 0; iter < 60; ++iter) {
    if (!evaluator.evaluate(b, g, scale, val, &d, true) || d.empty()) {
      if (iter > 0) return false;
      g = evaluator.attractor(b);
      if (!evaluator.evaluate(b, g, scale, val, &d, true) || d.empty()) return false;
    }
    ++sweeps;
    updates += b.tg.size();
    // Residual of the approximate solution, in units of d: T_g v - v <= r d.
    double r = 0, dmax = 0;
    for (std::uint32_t i = 0; i < b.ns; ++i) {
      const auto k = g[i];
      double q;
      if (mode == Mode::Log) {
        q = kernel.q_log(b, k, num.k_hi[k], val);
      } else {
        q = num.k_hi[k];
        for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += W[t] * val[b.tg[t]];
      }
      r = std::max(r, std::abs(q - val[i]) / d[i]);  // |T_g v - v| <= r d
      dmax = std::max(dmax, d[i]);
    }
    updates += b.tg.size();
    // Both certificates get 0.45 of the room (upper - lower = (tau_u + tau_l) d + exit_gap <=
    // target); they hold when the residual |T_g v - v| is below tau d minus the rounding margin.
    const double room = std::max(0.0, target - num.exit_gap) / dmax;
    const double tau = std::max(0.45 * room, tau_min);
    if (r * dmax < tau && checker.upper_certificate(b, g, val, d, tau, u)) {
      updates += b.tg.size();
      if (checker.lower_certificate(b, val, d, tau, l)) {
        updates += b.tg.size();
        for (std::uint32_t i = 0; i < b.ns; ++i) vlo[i] = std::max(vlo[i], std::min(l[i], u[i]));
        vhi = u;
        pol = g;
        return true;
      }
      updates += b.tg.size();
    }
    // Policy improvement on the hi constants (switch only on a clear improvement).
    const bool changed = kernel.improve_policy(b, num.k_hi, val, g, 1e-13);
    updates += b.tg.size();
    if (!changed) return false;
    scale = val;
  }
  return false;
}

bool BlockSolver::optimistic_upper(const Block& b, const std::vector<double>& vlo, double tau, std::vector<double>& out,
                      std::vector<std::uint32_t>& pol) {
  std::vector<double> u(b.ns), tu(b.ns);
  for (std::uint32_t i = 0; i < b.ns; ++i) u[i] = vlo[i] + tau;
  for (int round = 0; round < 4; ++round) {
    bool ok_all = true;
    for (std::uint32_t i = 0; i < b.ns; ++i) {
      double best = kInf;
      for (auto k = b.sbeg[i]; k < b.sbeg[i + 1]; ++k) {
        double q;
        if (mode == Mode::Log) {
          q = kernel.q_log(b, k, num.k_hi[k], u);
        } else {
          q = num.k_hi[k];
          for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += W[t] * u[b.tg[t]];
        }
        best = std::min(best, q);
      }
      tu[i] = best;
      if (!(best <= u[i])) ok_all = false;
    }
    updates += b.tg.size();
    if (ok_all) {
      pol = kernel.greedy(b, num.k_hi, u);
      out = tu;
      return true;
    }
    u.swap(tu);
  }
  return false;
}

void BlockSolver::deterministic_lower(const Block& b, std::vector<double>& vlo) {
  const double unit = mode == Mode::Log ? lambda : 1.0;
  const std::uint32_t ns = b.ns;
  const std::size_t nk = b.gch.size(), nt = b.tg.size();
  dl_owner.resize(nk);
  for (std::uint32_t u = 0; u < ns; ++u)
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) dl_owner[k] = u;
  dl_rb.assign(ns + 1, 0);
  for (std::size_t t = 0; t < nt; ++t) ++dl_rb[b.tg[t] + 1];
  for (std::uint32_t u = 0; u < ns; ++u) dl_rb[u + 1] += dl_rb[u];
  // The reverse lists hold each edge's source and cost themselves, so that the search below
  // reads them in order (by index into the choices and transitions, each edge cost two
  // scattered loads: blocksworld p01's 1.3 M-transition block spent most of its search there).
  dl_rw.resize(nt);
  dl_rc.resize(nt);
  dl_fill.assign(dl_rb.begin(), dl_rb.end() - 1);
  for (std::uint32_t k = 0; k < nk; ++k) {
    const std::uint32_t w = dl_owner[k];
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
      const auto at = dl_fill[b.tg[t]]++;
      dl_rw[at] = w;
      dl_rc[at] = unit * b.tc[t];
    }
  }
  dl_d.assign(ns, kInf);
  for (std::uint32_t k = 0; k < nk; ++k)
    for (auto e = b.ebeg[k]; e < b.ebeg[k + 1]; ++e) {
      const double v = unit * b.ec[e] + lo[b.ex[e]];
      if (v < dl_d[dl_owner[k]]) dl_d[dl_owner[k]] = v;
    }
  using Item = std::pair<double, std::uint32_t>;
  dl_heap.clear();
  for (std::uint32_t u = 0; u < ns; ++u)
    if (dl_d[u] < kInf) dl_heap.emplace_back(dl_d[u], u);
  const auto cmp = [](const Item& a, const Item& c) { return a.first > c.first; };
  std::make_heap(dl_heap.begin(), dl_heap.end(), cmp);
  while (!dl_heap.empty()) {
    std::pop_heap(dl_heap.begin(), dl_heap.end(), cmp);
    const auto [du, u] = dl_heap.back();
    dl_heap.pop_back();
    if (du > dl_d[u]) continue;  // stale entry
    for (auto i = dl_rb[u]; i < dl_rb[u + 1]; ++i) {
      const std::uint32_t w = dl_rw[i];
      const double c = du + dl_rc[i];
      if (w != u && c < dl_d[w]) {
        dl_d[w] = c;
        dl_heap.emplace_back(c, w);
        std::push_heap(dl_heap.begin(), dl_heap.end(), cmp);
      }
    }
  }
  for (std::uint32_t u = 0; u < ns; ++u)
    if (dl_d[u] < kInf && dl_d[u] > vlo[u]) vlo[u] = dl_d[u];
}

bool BlockSolver::stalled(const Block& b, const std::vector<double>& v, double delta) {
  constexpr double ulp = 1.2e-16;
  return delta <= 16.0 * ulp * (1.0 + magnitude(b, v));
}

}  // namespace riskplan::mdp::solver
