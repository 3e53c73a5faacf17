#include <algorithm>
#include <cmath>

#include "certificates.hpp"

namespace riskplan::mdp::solver {

bool CertificateChecker::lower_certificate(const Block& b, const std::vector<double>& value, const std::vector<double>& d,
                       double tau, std::vector<double>& l) const {
  const std::uint32_t n = b.ns;
  l.resize(n);
  for (std::uint32_t u = 0; u < n; ++u) l[u] = value[u] - num.exit_gap - tau * d[u];
  constexpr double ulp = 1.2e-16;
  if (mode == Mode::Log && k_.linear_ready(b, num.k_lo, l)) return lower_certificate_linear(b, l);
  for (std::uint32_t u = 0; u < n; ++u) {
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
      double err;
      const double q = k_.q_with_error(b, k, num.k_lo[k], l, err);
      if (!(q >= l[u] + err + 4.0 * ulp * std::abs(l[u]))) return false;
    }
  }
  return true;
}

bool CertificateChecker::lower_certificate_linear(const Block& b, const std::vector<double>& l) const {
  constexpr double ulp = 1.2e-16;
  const std::uint32_t n = b.ns;
  double a = std::abs(lin.ref);
  for (std::uint32_t u = 0; u < n; ++u) {
    if (!std::isfinite(l[u])) return false;
    a = std::max(a, std::abs(l[u]));
  }
  for (const double kc : num.k_lo)
    if (std::isfinite(kc)) a = std::max(a, std::abs(kc));
  for (const double c : b.tc) a = std::max(a, lambda * std::abs(c));
  const double e_rel = 8.0 * ulp * (a + 2.0);
  lin.u.resize(n);
  for (std::uint32_t u = 0; u < n; ++u) lin.u[u] = std::exp(l[u] - lin.ref);
  const std::uint32_t* tg = b.tg.data();
  const double* e = lin.e.data();
  const double* x = lin.u.data();
  for (std::uint32_t u = 0; u < n; ++u) {
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
      if (num.k_lo[k] == kInf) continue;  // T_k l = +inf >= l(u)
      double q = lin.k[k];
      for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += e[t] * x[tg[t]];
      const double nterms = static_cast<double>(b.cbeg[k + 1] - b.cbeg[k] + 4);
      if (!(q >= x[u] * (1.0 + 2.0 * nterms * e_rel))) return false;
    }
  }
  return true;
}

bool CertificateChecker::upper_certificate(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& value,
                       const std::vector<double>& d, double tau, std::vector<double>& u) const {
  const std::uint32_t n = b.ns;
  u.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) u[i] = value[i] + tau * d[i];
  constexpr double ulp = 1.2e-16;
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto k = pol[i];
    double err;
    const double q = k_.q_with_error(b, k, num.k_hi[k], u, err);
    if (!(q + err <= u[i] - 4.0 * ulp * std::abs(u[i]))) return false;
  }
  return true;
}

std::vector<std::uint8_t> CertificateChecker::divergence_certificate(const Block& b, const std::vector<double>& v0) const {
  // Candidate vector: x = ln sum_{j<L} e^(v_j) over L Jacobi iterates v_j = T^j v0. As T is
  // monotone and superadditive in U = e^W (a minimum of linear maps), T e^x >= e^x + e^(v_L) - e^(v_0),
  // so wherever the iterates keep growing, x satisfies the certificate; it is then checked directly.
  const std::size_t len = std::min<std::size_t>(2 * static_cast<std::size_t>(b.ns) + 2, 258);
  {
    // The same iterates in linear space (U = e^(v - R), as sweep_log), where the span allows:
    // a Jacobi step is then a sparse product instead of an exp per transition (ippc2006
    // blocksworld p01 at gamma 0.9: these iterates were most of a many-second solve).
    double vmax = -kInf, vmin = kInf;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (std::isfinite(v0[u])) {
        vmax = std::max(vmax, v0[u]);
        vmin = std::min(vmin, v0[u]);
      }
    if (lin.e.size() == b.tg.size() && vmax > -kInf && vmax - vmin <= 600.0 && lin.kmax - vmax <= 600.0) {
      double ref = vmax;
      std::vector<double> kk(b.gch.size()), u(b.ns), next(b.ns), acc(b.ns);
      for (std::size_t k = 0; k < kk.size(); ++k) kk[k] = std::exp(num.k_lo[k] - ref);
      for (std::uint32_t i = 0; i < b.ns; ++i) acc[i] = u[i] = std::exp(v0[i] - ref);
      for (std::size_t j = 1; j < len; ++j) {
        double top = 0;
        for (std::uint32_t i = 0; i < b.ns; ++i) {
          double best = kInf;
          for (auto k = b.sbeg[i]; k < b.sbeg[i + 1]; ++k) {
            double q = kk[k];
            for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += lin.e[t] * u[b.tg[t]];
            best = q < best ? q : best;
          }
          next[i] = std::max(best, u[i]);
          if (std::isfinite(next[i])) top = std::max(top, next[i]);
        }
        u.swap(next);
        for (std::uint32_t i = 0; i < b.ns; ++i) acc[i] += u[i];
        if (top > 1e250) {  // rescale: R grows by ln 1e250
          constexpr double f = 1e-250;
          for (auto& z : kk) z *= f;
          for (std::uint32_t i = 0; i < b.ns; ++i) {
            u[i] *= f;
            acc[i] *= f;
          }
          ref -= std::log(f);
        }
      }
      std::vector<double> x(b.ns);
      for (std::uint32_t i = 0; i < b.ns; ++i) x[i] = acc[i] == kInf ? kInf : ref + std::log(acc[i]);
      return or_perron(b, certificate_on(b, x, v0), v0);
    }
  }
  std::vector<double> v = v0, next(b.ns), x = v0;
  for (std::size_t j = 1; j < len; ++j) {
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      double best = kInf;
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) best = std::min(best, k_.q_log(b, k, num.k_lo[k], v));
      next[u] = std::max(best, v[u]);
    }
    v.swap(next);
    for (std::uint32_t u = 0; u < b.ns; ++u) x[u] = detail::log_add(x[u], v[u]);
  }
  return or_perron(b, certificate_on(b, x, v0), v0);
}

std::vector<std::uint8_t> CertificateChecker::or_perron(const Block& b, std::vector<std::uint8_t> cert,
                                    const std::vector<double>& v0) const {
  bool proved = false;
  for (std::uint32_t u = 0; u < b.ns && !proved; ++u) proved = cert[u] && v0[u] != kInf;
  if (proved) return cert;
  const auto more = certificate_on(b, perron_candidate(b, v0), v0);
  for (std::uint32_t u = 0; u < b.ns; ++u) cert[u] |= more[u];
  return cert;
}

std::vector<double> CertificateChecker::perron_candidate(const Block& b, const std::vector<double>& v0) const {
  double vmax = -kInf;
  for (std::uint32_t u = 0; u < b.ns; ++u)
    if (std::isfinite(v0[u])) vmax = std::max(vmax, v0[u]);
  std::vector<double> y(b.ns), next(b.ns), e(b.tg.size());
  for (std::size_t t = 0; t < e.size(); ++t) e[t] = std::exp(W[t]);
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    // Far below the top the start is 0 (underflow); the iterates fill such states in.
    y[u] = v0[u] == kInf ? kInf : std::isfinite(vmax) ? std::exp(std::max(v0[u] - vmax, -700.0)) : 1.0;
  }
  const std::size_t len = std::min<std::size_t>(4 * static_cast<std::size_t>(b.ns) + 4, 512);
  for (std::size_t j = 0; j < len; ++j) {
    double top = 0, change = 0;
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      if (y[u] == kInf) {
        next[u] = kInf;
        continue;
      }
      double best = kInf;
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        if (num.k_lo[k] == kInf) continue;
        double q = 0;
        for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += e[t] * y[b.tg[t]];
        best = q < best ? q : best;
      }
      next[u] = best == kInf ? y[u] : 0.5 * (y[u] + best);
      if (next[u] < kInf) top = std::max(top, next[u]);
    }
    if (!(top > 0)) break;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (next[u] < kInf) {
        next[u] /= top;
        change = std::max(change, std::abs(next[u] - y[u]));
      }
    y.swap(next);
    if (change <= 1e-16) break;
  }
  std::vector<double> x(b.ns);
  for (std::uint32_t u = 0; u < b.ns; ++u) x[u] = y[u] > 0 ? std::log(y[u]) : -kInf;
  return x;
}

std::vector<std::uint8_t> CertificateChecker::certificate_on(const Block& b, const std::vector<double>& v,
                                         const std::vector<double>& v0) const {
  const std::uint32_t nc = static_cast<std::uint32_t>(b.gch.size());
  std::vector<std::uint8_t> in(b.ns, 1);
  std::vector<std::uint32_t> state_of(nc);
  for (std::uint32_t u = 0; u < b.ns; ++u)
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) state_of[k] = u;
  // Does choice k of state u keep its mass inside S? Linear space relative to e^v(u): the mass
  // sum_{t in S} e^(W + v(t) - v(u)) against e^(-tolerance), one exp per transition.
  auto sustains = [&](std::uint32_t u, std::uint32_t k) {
    // A choice exiting to a state already proven infinite (lower exit constant +inf, e.g.
    // removed by an earlier certificate or inherited from a warm start) has infinite utility.
    if (num.k_lo[k] == kInf) return true;
    double mass = 0;
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
      const auto g = b.tg[t];
      if (!in[g]) continue;
      if (v[g] == kInf) return true;
      mass += std::exp(W[t] + v[g] - v[u]);
    }
    return mass >= std::exp(-kSpectralTolerance * (1.0 + std::abs(v[u])));
  };
  std::vector<std::uint32_t> queue;
  for (std::uint32_t u = 0; u < b.ns; ++u) {
    if (v0[u] == kInf) continue;  // proven infinite: stays
    bool keep = b.sbeg[u] < b.sbeg[u + 1] && std::isfinite(v[u]);
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1] && keep; ++k) keep = sustains(u, k);
    if (!keep) {
      in[u] = 0;
      queue.push_back(u);
    }
  }
  if (queue.empty()) return in;
  // Reverse edges: target super state -> the local choices with a transition into it.
  std::vector<std::uint32_t> rb(b.ns + 1, 0), rc(b.tg.size());
  for (auto g : b.tg) ++rb[g + 1];
  for (std::uint32_t u = 0; u < b.ns; ++u) rb[u + 1] += rb[u];
  {
    std::vector<std::uint32_t> fill(rb.begin(), rb.end() - 1);
    for (std::uint32_t k = 0; k < nc; ++k)
      for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) rc[fill[b.tg[t]]++] = k;
  }
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (auto i = rb[queue[h]]; i < rb[queue[h] + 1]; ++i) {
      const auto k = rc[i];
      const auto u = state_of[k];
      if (in[u] && v0[u] != kInf && !sustains(u, k)) {
        in[u] = 0;
        queue.push_back(u);
      }
    }
  return in;
}

double CertificateChecker::rounding_step(const Block& b, const std::vector<double>& v) const {
  constexpr double ulp = 1.2e-16;
  double a = magnitude(b, v);
  for (std::size_t k = 0; k < b.gch.size(); ++k) {
    if (std::isfinite(num.k_lo[k])) a = std::max(a, std::abs(num.k_lo[k]));
    if (std::isfinite(num.k_hi[k])) a = std::max(a, std::abs(num.k_hi[k]));
  }
  std::uint32_t terms = 0;
  for (std::size_t k = 0; k < b.gch.size(); ++k) terms = std::max(terms, b.cbeg[k + 1] - b.cbeg[k]);
  if (mode == Mode::Log)
    for (const double c : b.tc) a = std::max(a, lambda * std::abs(c));
  return 32.0 * (terms + 4.0) * ulp * (a + 2.0);
}

}  // namespace riskplan::mdp::solver
