#include <algorithm>
#include <cmath>
#include <limits>

#include "bellman.hpp"

namespace riskplan::mdp::solver {

std::uint64_t BellmanKernel::fill(const Block& b) {
  const std::size_t nt = b.tg.size(), nk = b.gch.size();
  num.k_lo.resize(nk);
  num.k_hi.resize(nk);
  num.start = kInf;
  num.exit_gap = 0;
  const bool lg = mode == Mode::Log;
  if (lg) {
    num.w.resize(nt);
    for (std::size_t i = 0; i < nt; ++i) num.w[i] = b.tlnp[i] + lambda * b.tc[i];
    W = num.w.data();
  } else {
    W = b.tp.data();  // Cost, Prob: the weight is the probability
  }
  const StateId* ex = b.ex.data();
  const double *ep = b.ep.data(), *ec = b.ec.data(), *elnp = b.elnp.data();
  for (std::size_t k = 0; k < nk; ++k) {
    double klo, khi;
    const auto e0 = b.ebeg[k], e1 = b.ebeg[k + 1];
    if (lg) {
      // ln sum over exits of p e^(lambda c + W(x)), one exp per term.
      double mlo = -kInf, mhi = -kInf;
      bool same = true;  // exits known exactly (lo = hi): one sum serves both constants
      for (auto e = e0; e < e1; ++e) {
        const StateId x = ex[e];
        const double base = elnp[e] + lambda * ec[e];
        mlo = std::max(mlo, base + lo[x]);
        mhi = std::max(mhi, base + hi[x]);
        same = same && lo[x] == hi[x];
        num.exit_gap = std::max(num.exit_gap, hi[x] - lo[x]);
        num.start = std::min(num.start, lambda * ec[e] + lo[x]);
      }
      if (e1 - e0 <= 1) {  // one exit (or none): the sum is its term
        klo = mlo;
        khi = mhi;
      } else {
        klo = log_sum_exits(b, k, mlo, true);
        khi = same ? klo : log_sum_exits(b, k, mhi, false);
      }
    } else {
      klo = khi = mode == Mode::Cost ? b.kint[k] : 0.0;
      for (auto e = e0; e < e1; ++e) {
        const StateId x = ex[e];
        const double p = ep[e], c = ec[e];
        num.exit_gap = std::max(num.exit_gap, hi[x] - lo[x]);
        if (mode == Mode::Cost) {
          klo += p * (c + lo[x]);
          khi += p * (c + hi[x]);
          num.start = std::min(num.start, c + lo[x]);
        } else {
          klo += p * lo[x];
          khi += p * hi[x];
        }
      }
    }
    num.k_lo[k] = klo;
    num.k_hi[k] = khi;
  }
  if (!std::isfinite(num.exit_gap)) num.exit_gap = 0;  // infinite exits: both bounds agree (inf)
  if (lg) {
    // The weights of the linear-space sweep (sweep_log): p e^(lambda c), one exp per distinct
    // cost in a row (unit costs: one per block).
    lin.e.resize(nt);
    double last_c = std::numeric_limits<double>::quiet_NaN(), last_e = 0;
    for (std::size_t i = 0; i < nt; ++i) {
      if (!(b.tc[i] == last_c)) {
        last_c = b.tc[i];
        last_e = std::exp(lambda * last_c);
      }
      lin.e[i] = b.tp[i] * last_e;
    }
    lin.ref = std::numeric_limits<double>::quiet_NaN();
    lin.kmax = -kInf;
    for (std::size_t k = 0; k < nk; ++k)
      if (std::isfinite(num.k_lo[k])) lin.kmax = std::max(lin.kmax, num.k_lo[k]);
  }
  return b.global_transitions;
}

double BellmanKernel::sweep_linear(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
  // Instantiated per direction and per whether the block has self-loops at all (most blocks of
  // IPPC models have none): the inner loop then has no branch but the loop's own.
  if (maximize()) return b.self_loops ? sweep_linear_t<true, true>(b, kc, v) : sweep_linear_t<true, false>(b, kc, v);
  return b.self_loops ? sweep_linear_t<false, true>(b, kc, v) : sweep_linear_t<false, false>(b, kc, v);
}

template <bool Max, bool Self>
double BellmanKernel::sweep_linear_t(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
  double delta = 0;
  const bool self_exact = Self && mode == Mode::Cost;
  const std::uint32_t* tg = b.tg.data();
  const std::uint32_t* sbeg = b.sbeg.data();
  const std::uint32_t* cbeg = b.cbeg.data();
  const double* w = W;
  const double* kp = kc.data();
  double* vp = v.data();
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    double best = Max ? -kInf : kInf;
    const std::uint32_t k0 = sbeg[u], k1 = sbeg[u + 1];
    std::uint32_t t = cbeg[k0];
    for (auto k = k0; k < k1; ++k) {
      double q = kp[k], self = 0;
      const std::uint32_t t1 = cbeg[k + 1];
      for (; t < t1; ++t) {
        if (self_exact && tg[t] == u) self += w[t];
        else q += w[t] * vp[tg[t]];
      }
      if (self_exact && self > 0) q = self < 1.0 - 1e-15 ? q / (1.0 - self) : kInf;
      best = Max ? std::max(best, q) : std::min(best, q);
    }
    if (k0 == k1) best = Max ? 0.0 : kInf;
    const double d = std::abs(best - vp[u]);
    if (d > delta || std::isnan(d)) delta = std::isnan(d) ? 0.0 : d;
    vp[u] = best;
  }
  return delta;
}

bool BellmanKernel::improve_policy(const Block& b, const std::vector<double>& kc, const std::vector<double>& v,
                    std::vector<std::uint32_t>& pol, double rel_tol) const {
  bool changed = false;
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    double cur = 0, best = kInf;
    std::uint32_t arg = pol[u];
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
      const double q = q_value(b, k, kc[k], v);
      if (k == pol[u]) cur = q;
      if (q < best) {
        best = q;
        arg = k;
      }
    }
    if (arg != pol[u] && best < cur - rel_tol * std::max(1.0, std::abs(cur))) {
      pol[u] = arg;
      changed = true;
    }
  }
  return changed;
}

std::vector<std::uint32_t> BellmanKernel::greedy(const Block& b, const std::vector<double>& kc, const std::vector<double>& v,
                                  double tie_tol) const {
  std::vector<std::uint32_t> pol(b.ns, kNone);
  qbuf.resize(b.gch.size());
  if (mode == Mode::Log && linear_ready(b, kc, v)) {
    // In linear space (U = e^(W - ref), as the sweeps): no exp per transition nor log per
    // choice (ippc2006 tireworld p05 at gamma 0.9: greedy was 14% of the solve's instructions).
    // ln is monotone, so the argmin is the same; a tie within tie_tol nats is a ratio e^tie_tol.
    lin.u.resize(b.ns);
    for (std::uint32_t u = 0; u < b.ns; ++u) lin.u[u] = std::exp(v[u] - lin.ref);
    const double tie_ratio = std::exp(tie_tol);
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      double best = kInf;
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        const double q = q_linear(b, u, k);
        qbuf[k] = q;
        if (pol[u] == kNone || q < best) {
          best = q;
          pol[u] = k;
        }
      }
      if (tie_tol > 0 && best < kInf)
        for (auto k = b.sbeg[u]; k < pol[u]; ++k)
          if (qbuf[k] <= best * tie_ratio) {
            pol[u] = k;
            break;
          }
    }
    return pol;
  }
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    double best = maximize() ? -kInf : kInf;
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
      const double q = q_value(b, k, kc[k], v);
      qbuf[k] = q;
      if (pol[u] == kNone || (maximize() ? q > best : q < best)) {
        best = q;
        pol[u] = k;
      }
    }
    if (tie_tol > 0 && !maximize() && std::isfinite(best))
      for (auto k = b.sbeg[u]; k < pol[u]; ++k)
        if (qbuf[k] <= best + tie_tol) {
          pol[u] = k;
          break;
        }
  }
  return pol;
}

}  // namespace riskplan::mdp::solver
