#include <algorithm>
#include <cmath>

#include "bellman.hpp"

namespace riskplan::mdp::solver {

double BellmanKernel::log_sum_exits(const Block& b, std::size_t k, double mx, bool low) const {
  if (mx == -kInf) return -kInf;
  if (mx == kInf) return kInf;
  double sum = 0;
  for (auto e = b.ebeg[k]; e < b.ebeg[k + 1]; ++e) {
    const StateId x = b.ex[e];
    sum += std::exp(b.elnp[e] + lambda * b.ec[e] + (low ? lo[x] : hi[x]) - mx);
  }
  return mx + std::log(sum);
}

double BellmanKernel::sweep_log(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
  if (linear_ready(b, kc, v)) return sweep_log_linear(b, v);
  return sweep_log_direct(b, kc, v);
}

bool BellmanKernel::linear_ready(const Block& b, const std::vector<double>& kc, const std::vector<double>& v) const {
  const bool low = &kc == &num.k_lo;  // the constants cached in lin.k are the lower ones
  if (!low || lin.e.size() != b.tg.size()) return false;
  double vmax = -kInf, vmin = kInf;
  for (std::uint32_t u = 0; u < b.ns; ++u)
    if (std::isfinite(v[u])) {
      vmax = std::max(vmax, v[u]);
      vmin = std::min(vmin, v[u]);
    }
  if (!(vmax > -kInf)) return false;
  if (!(std::abs(vmax - lin.ref) <= 300.0 && lin.ref - vmin <= 300.0)) {
    lin.ref = vmax;
    lin.k.resize(b.gch.size());
    for (std::size_t k = 0; k < lin.k.size(); ++k) lin.k[k] = std::exp(kc[k] - lin.ref);
  }
  return lin.ref - vmin <= 600.0 && lin.kmax - lin.ref <= 600.0;
}

double BellmanKernel::q_linear(const Block& b, std::uint32_t u, std::uint32_t k) const {
  const std::uint32_t* tg = b.tg.data();
  const double* e = lin.e.data();
  const double* x = lin.u.data();
  double q = lin.k[k], self = 0;
  for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
    if (tg[t] == u) self += e[t];
    else q += e[t] * x[tg[t]];
  }
  if (self > 0) q = self < 1.0 - 1e-15 ? q / (1.0 - self) : kInf;
  return q;
}

double BellmanKernel::sweep_log_linear(const Block& b, std::vector<double>& v) const {
  const double ref = lin.ref;
  lin.u.resize(b.ns);
  for (std::uint32_t u = 0; u < b.ns; ++u) lin.u[u] = std::exp(v[u] - ref);
  double delta = 0;
  const std::uint32_t* tg = b.tg.data();
  const double* e = lin.e.data();
  double* x = lin.u.data();
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    double best = kInf;
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
      double q = lin.k[k], self = 0;
      for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
        if (tg[t] == u) self += e[t];
        else q += e[t] * x[tg[t]];
      }
      if (self > 0) q = self < 1.0 - 1e-15 ? q / (1.0 - self) : kInf;
      best = q < best ? q : best;
    }
    x[u] = best;
    const double w = best == kInf ? kInf : ref + std::log(best);
    const double d = w - v[u];
    if (std::isfinite(d) && std::abs(d) > delta) delta = std::abs(d);
    v[u] = w;
  }
  return delta;
}

double BellmanKernel::sweep_log_direct(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
  double delta = 0;
  const std::uint32_t* tg = b.tg.data();
  const double* w = W;
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    double best = kInf;
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
      const auto t0 = b.cbeg[k], t1 = b.cbeg[k + 1];
      if (t0 == t1 || (t1 == t0 + 1 && kc[k] == -kInf && tg[t0] != u)) {  // one term: no exp/log
        const double q = t0 == t1 ? kc[k] : w[t0] + v[tg[t0]];
        best = q < best ? q : best;
        continue;
      }
      double mx = kc[k];
      bool has_self = false;
      for (auto t = t0; t < t1; ++t) {
        if (tg[t] == u) {
          has_self = true;
          continue;
        }
        const double x = w[t] + v[tg[t]];
        mx = x > mx ? x : mx;
      }
      double q;
      if (!(mx < kInf)) {
        q = kInf;
      } else {
        double sum = kc[k] == -kInf || mx == -kInf ? 0.0 : std::exp(kc[k] - mx), self = 0;
        for (auto t = t0; t < t1; ++t) {
          if (tg[t] == u) self += std::exp(w[t]);
          else sum += std::exp(w[t] + v[tg[t]] - mx);
        }
        if (has_self && !(self < 1.0 - 1e-15)) q = kInf;  // the retry loop alone diverges
        else if (mx == -kInf) q = -kInf;  // only self-loops with mass < 1 (rewards): unbounded
        else q = mx + std::log(sum) - (has_self ? std::log1p(-self) : 0.0);
      }
      best = q < best ? q : best;
    }
    const double d = best - v[u];
    if (std::isfinite(d) && std::abs(d) > delta) delta = std::abs(d);
    v[u] = best;
  }
  return delta;
}

}  // namespace riskplan::mdp::solver
