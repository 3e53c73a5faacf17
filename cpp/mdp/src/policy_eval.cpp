#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "policy_eval.hpp"
#include "sparse_solve.hpp"

namespace riskplan::mdp::solver {

namespace {

/// Solves dense * x = x (and dense * y = y) in place: Gaussian elimination with partial pivoting
/// on the n x n row-major matrix in `dense` (overwritten). False on a zero pivot.
bool dense_solve(std::vector<double>& dense, std::uint32_t n, Eigen::VectorXd& x, Eigen::VectorXd* y) {
  double* a = dense.data();
  for (std::uint32_t c = 0; c < n; ++c) {
    std::uint32_t piv = c;
    double best = std::abs(a[static_cast<std::size_t>(c) * n + c]);
    for (std::uint32_t r = c + 1; r < n; ++r) {
      const double v = std::abs(a[static_cast<std::size_t>(r) * n + c]);
      if (v > best) {
        best = v;
        piv = r;
      }
    }
    if (!(best > 0)) return false;
    if (piv != c) {
      std::swap_ranges(a + static_cast<std::size_t>(c) * n, a + static_cast<std::size_t>(c + 1) * n,
                       a + static_cast<std::size_t>(piv) * n);
      std::swap(x[c], x[piv]);
      if (y) std::swap((*y)[c], (*y)[piv]);
    }
    const double* rc = a + static_cast<std::size_t>(c) * n;
    const double inv = 1.0 / rc[c];
    for (std::uint32_t r = c + 1; r < n; ++r) {
      double* rr = a + static_cast<std::size_t>(r) * n;
      if (rr[c] == 0.0) continue;
      const double f = rr[c] * inv;
      rr[c] = 0.0;
      for (std::uint32_t j = c + 1; j < n; ++j) rr[j] -= f * rc[j];
      x[r] -= f * x[c];
      if (y) (*y)[r] -= f * (*y)[c];
    }
  }
  for (std::uint32_t c = n; c-- > 0;) {
    const double* rc = a + static_cast<std::size_t>(c) * n;
    double sx = x[c], sy = y ? (*y)[c] : 0.0;
    for (std::uint32_t j = c + 1; j < n; ++j) {
      sx -= rc[j] * x[j];
      if (y) sy -= rc[j] * (*y)[j];
    }
    x[c] = sx / rc[c];
    if (y) (*y)[c] = sy / rc[c];
  }
  return true;
}

/// Solves (I - M) x = rhs (and (I - M) y = 1) for the policy's matrix M component by component:
/// the SCCs of the policy graph in reverse topological order, each with the values of the
/// components it leads to already known. Singletons take the exact self-loop formula, small
/// components a dense LU, larger ones a sparse LU. Why: under a fixed policy most blocks fall
/// apart into far smaller components (often chains of singletons), so this is linear time where
/// a factorization of the whole block (what it replaced) dominated the solve on IPPC models.
/// False when the policy is improper (a component without an exit, directly or through the
/// components after it) or its Log-mode retry loop diverges (self mass >= 1).
template <class Coef>
bool solve_by_components(const PolicyEvaluator::PolicyComponents& comps, std::vector<double>& dense, const Block& b, const std::vector<std::uint32_t>& pol, const Eigen::VectorXd& rhs,
                         const Coef& coef, Eigen::VectorXd& x, Eigen::VectorXd* y) {
  const std::uint32_t n = b.ns;
  std::vector<std::uint32_t> local;  // per super state of the current component: its local index
  for (std::size_t c = 0; c < comps.size(); ++c) {
    const std::uint32_t c0 = comps.begin[c], c1 = comps.begin[c + 1], sz = c1 - c0;
    bool proper = false;
    for (auto i = c0; i < c1 && !proper; ++i) {
      const std::uint32_t u = comps.nodes[i];
      if (b.has_exit[pol[u]]) proper = true;
      for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1] && !proper; ++t) proper = comps.comp[b.tg[t]] != c;
    }
    if (!proper) return false;
    if (sz == 1) {
      const std::uint32_t u = comps.nodes[c0];
      double self = 0, ax = rhs[u], ay = 1.0;
      for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) {
        const double a = coef(u, t);
        if (b.tg[t] == u) {
          self += a;
        } else {
          ax += a * x[b.tg[t]];
          if (y) ay += a * (*y)[b.tg[t]];
        }
      }
      if (!(self < 1.0)) return false;
      x[u] = ax / (1.0 - self);
      if (y) (*y)[u] = ay / (1.0 - self);
      continue;
    }
    if (local.empty()) local.assign(n, kNone);
    for (auto i = c0; i < c1; ++i) local[comps.nodes[i]] = i - c0;
    Eigen::VectorXd cx(sz), cy;
    if (y) cy.resize(sz);
    std::uint64_t inside = 0;  // nonzeros of the component's matrix
    for (auto i = c0; i < c1; ++i) {
      const std::uint32_t u = comps.nodes[i];
      double ax = rhs[u], ay = 1.0;
      for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t)
        if (comps.comp[b.tg[t]] != c) {
          const double a = coef(u, t);
          ax += a * x[b.tg[t]];
          if (y) ay += a * (*y)[b.tg[t]];
        } else {
          ++inside;
        }
      cx[i - c0] = ax;
      if (y) cy[i - c0] = ay;
    }
    if (sz <= kDenseLimit || (sz <= kDenseComponentLimit && kDenseShare * inside >= std::uint64_t{sz} * sz)) {
      dense.assign(static_cast<std::size_t>(sz) * sz, 0.0);
      for (auto i = c0; i < c1; ++i) {
        const std::uint32_t u = comps.nodes[i];
        double* row = dense.data() + static_cast<std::size_t>(i - c0) * sz;
        row[i - c0] += 1.0;
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t)
          if (comps.comp[b.tg[t]] == c) row[local[b.tg[t]]] -= coef(u, t);
      }
      if (!dense_solve(dense, sz, cx, y ? &cy : nullptr)) return false;
    } else {
      std::vector<Eigen::Triplet<double>> trip;
      for (auto i = c0; i < c1; ++i) {
        const std::uint32_t u = comps.nodes[i];
        trip.emplace_back(i - c0, i - c0, 1.0);
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t)
          if (comps.comp[b.tg[t]] == c) trip.emplace_back(i - c0, local[b.tg[t]], -coef(u, t));
      }
      SparseMatrix a(sz, sz);
      a.setFromTriplets(trip.begin(), trip.end());
      if (!sparse_lu_solve(a, cx, y ? &cy : nullptr)) return false;
    }
    for (auto i = c0; i < c1; ++i) {
      x[comps.nodes[i]] = cx[i - c0];
      if (y) (*y)[comps.nodes[i]] = cy[i - c0];
    }
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> PolicyEvaluator::reaches_exit(const Block& b, const std::vector<std::uint32_t>& pol) const {
  std::vector<std::uint32_t> rb(b.ns + 1, 0), radj;
  for (std::uint32_t u = 0; u < b.ns; ++u)
    if (pol[u] != kNone)
      for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) ++rb[b.tg[t] + 1];
  for (std::uint32_t u = 0; u < b.ns; ++u) rb[u + 1] += rb[u];
  radj.resize(rb[b.ns]);
  std::vector<std::uint32_t> fill(rb.begin(), rb.end() - 1);
  for (std::uint32_t u = 0; u < b.ns; ++u)
    if (pol[u] != kNone)
      for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) radj[fill[b.tg[t]]++] = u;
  std::vector<std::uint8_t> good(b.ns, 0);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t u = 0; u < b.ns; ++u)
    if (pol[u] != kNone && b.has_exit[pol[u]]) {
      good[u] = 1;
      queue.push_back(u);
    }
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (auto i = rb[queue[h]]; i < rb[queue[h] + 1]; ++i)
      if (!good[radj[i]]) {
        good[radj[i]] = 1;
        queue.push_back(radj[i]);
      }
  return good;
}

const PolicyEvaluator::PolicyComponents& PolicyEvaluator::policy_components(const Block& b, const std::vector<std::uint32_t>& pol) const {
  // Iterative Tarjan on the policy's graph (one choice per node) in arrays sized once per call
  // (each node is at most once on each stack): no push_back in the loop.
  const std::uint32_t n = b.ns;
  PolicyComponents& c = pc;
  c.comp.assign(n, kNone);
  c.index.assign(n, kNone);
  c.low.resize(n);
  c.begin.resize(n + 1);
  c.nodes.resize(n);
  c.stack.resize(n);
  c.call_v.resize(n);
  c.call_t.resize(n);
  std::uint32_t* comp = c.comp.data();
  std::uint32_t* index = c.index.data();
  std::uint32_t* low = c.low.data();
  std::uint32_t* stack = c.stack.data();
  std::uint32_t* call_v = c.call_v.data();
  std::uint32_t* call_t = c.call_t.data();
  std::uint32_t sp = 0, cp = 0, nn = 0, nc = 0, counter = 0;
  c.begin[0] = 0;
  const std::uint32_t* tg = b.tg.data();
  const std::uint32_t* cbeg = b.cbeg.data();
  const std::uint32_t* pl = pol.data();
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] != kNone) continue;
    index[root] = low[root] = counter++;
    stack[sp++] = root;
    call_v[cp] = root;
    call_t[cp++] = cbeg[pl[root]];
    while (cp > 0) {
      const std::uint32_t v = call_v[cp - 1];
      const std::uint32_t end = cbeg[pl[v] + 1];
      std::uint32_t t = call_t[cp - 1];
      bool descended = false;
      while (t < end) {
        const std::uint32_t w = tg[t++];
        if (index[w] == kNone) {
          call_t[cp - 1] = t;
          index[w] = low[w] = counter++;
          stack[sp++] = w;
          call_v[cp] = w;
          call_t[cp++] = cbeg[pl[w]];
          descended = true;
          break;
        }
        if (comp[w] == kNone) low[v] = std::min(low[v], index[w]);  // on the stack
      }
      if (descended) continue;
      if (low[v] == index[v]) {
        std::uint32_t u;
        do {
          u = stack[--sp];
          comp[u] = nc;
          c.nodes[nn++] = u;
        } while (u != v);
        c.begin[++nc] = nn;
      }
      --cp;
      if (cp > 0) {
        const std::uint32_t p = call_v[cp - 1];
        low[p] = std::min(low[p], low[v]);
      }
    }
  }
  c.begin.resize(nc + 1);
  return c;
}

bool PolicyEvaluator::evaluate(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& scale,
              std::vector<double>& out, std::vector<double>* steps, bool iterative) const {
  for (std::uint32_t u = 0; u < b.ns; ++u)
    if (pol[u] == kNone) return false;
  if (iterative) {
    const auto good = reaches_exit(b, pol);
    for (auto g : good)
      if (!g) return false;
  }
  const std::uint32_t n = b.ns;
  // System (I - M) x = rhs; for Log, M_ut = P e^(lambda c + scale_t - scale_u) and W = scale + ln x.
  // @p steps (optional): a positive d with d - M d > 0 (the solution of (I - M) y = 1, mapped back
  // to unscaled units), used for the lower-bound certificate.
  Eigen::VectorXd rhs(n), x, y;
  for (std::uint32_t u = 0; u < n; ++u) {
    const auto k = pol[u];
    if (mode == Mode::Log) {
      if (!std::isfinite(scale[u]) || num.k_hi[k] == kInf) return false;
      rhs[u] = num.k_hi[k] == -kInf ? 0.0 : std::exp(num.k_hi[k] - scale[u]);
    } else {
      rhs[u] = num.k_hi[k];
    }
  }
  auto coef = [&](std::uint32_t u, std::uint32_t t) {
    return mode == Mode::Log ? std::exp(W[t] + scale[b.tg[t]] - scale[u]) : W[t];
  };
  bool by_components = !iterative;
  if (iterative) {
    // Large blocks: exact by components too when the policy's graph falls apart into
    // components small enough for a sparse LU (ippc2006 blocksworld p01: one 103k-state block,
    // whose BiCGSTAB evaluations took half the solve).
    policy_components(b, pol);
    std::uint32_t largest = 0;
    for (std::size_t c = 0; c < pc.size(); ++c) largest = std::max(largest, pc.begin[c + 1] - pc.begin[c]);
    by_components = largest <= kExactEvaluationLimit;
  } else {
    policy_components(b, pol);
  }
  if (by_components) {
    x.resize(n);
    if (steps) y.resize(n);
    if (!solve_by_components(pc, dense, b, pol, rhs, coef, x, steps ? &y : nullptr)) return false;
  } else if (n <= kDenseLimit) {
    // Dense Gaussian elimination with partial pivoting in a reused row-major buffer: far cheaper
    // than a sparse factorization (or a heap-allocating dense one) for the many small blocks.
    const std::size_t nn = static_cast<std::size_t>(n) * n;
    dense.assign(nn, 0.0);
    for (std::uint32_t u = 0; u < n; ++u) {
      double* row = dense.data() + static_cast<std::size_t>(u) * n;
      row[u] = 1.0;
      for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) row[b.tg[t]] -= coef(u, t);
    }
    x = rhs;
    if (steps) y = Eigen::VectorXd::Ones(n);
    if (!dense_solve(dense, n, x, steps ? &y : nullptr)) return false;
  } else {
    std::vector<Eigen::Triplet<double>> trip;
    for (std::uint32_t u = 0; u < n; ++u) {
      trip.emplace_back(u, u, 1.0);
      for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) trip.emplace_back(u, b.tg[t], -coef(u, t));
    }
    SparseMatrix a(n, n);
    a.setFromTriplets(trip.begin(), trip.end());
    if (iterative) {
      Eigen::VectorXd guess(n);
      for (std::uint32_t u = 0; u < n; ++u) guess[u] = mode == Mode::Log ? 1.0 : (std::isfinite(scale[u]) ? scale[u] : 0.0);
      if (!bicgstab_solve(a, rhs, guess, x, steps ? &y : nullptr)) return false;
    } else {
      x = rhs;
      if (steps) y = Eigen::VectorXd::Ones(n);
      if (!sparse_lu_solve(a, x, steps ? &y : nullptr)) return false;
    }
  }
  out.resize(n);
  for (std::uint32_t u = 0; u < n; ++u) {
    if (!std::isfinite(x[u])) return false;
    if (mode == Mode::Log) {
      if (!(x[u] > 0)) return false;
      out[u] = scale[u] + std::log(x[u]);
    } else {
      out[u] = x[u];
    }
  }
  if (steps) {
    steps->assign(n, 0.0);
    for (std::uint32_t u = 0; u < n; ++u) {
      // Log: with S = diag(e^(scale - W)), M' = S^-1 M S, so d = S y has d - M d = S 1 > 0.
      const double d = mode == Mode::Log ? y[u] * std::exp(scale[u] - out[u]) : y[u];
      if (!(d > 0) || !std::isfinite(d)) {
        steps->clear();
        break;
      }
      (*steps)[u] = d;
    }
  }
  return true;
}

std::vector<std::uint32_t> PolicyEvaluator::attractor(const Block& b) const {
  std::vector<std::uint32_t> pol(b.ns, kNone);
  // reverse edges: target super -> local choice
  std::vector<std::uint32_t> rb(b.ns + 1, 0), rc;
  for (std::uint32_t k = 0; k < b.gch.size(); ++k)
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) ++rb[b.tg[t] + 1];
  for (std::uint32_t u = 0; u < b.ns; ++u) rb[u + 1] += rb[u];
  rc.resize(rb[b.ns]);
  std::vector<std::uint32_t> fill(rb.begin(), rb.end() - 1), state_of(b.gch.size());
  for (std::uint32_t u = 0; u < b.ns; ++u)
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) state_of[k] = u;
  for (std::uint32_t k = 0; k < b.gch.size(); ++k)
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) rc[fill[b.tg[t]]++] = k;
  std::vector<std::uint32_t> queue;
  for (std::uint32_t u = 0; u < b.ns; ++u)
    for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k)
      if (b.has_exit[k] && pol[u] == kNone && (mode != Mode::Log || num.k_hi[k] < kInf)) {
        pol[u] = k;
        queue.push_back(u);
      }
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (auto i = rb[queue[h]]; i < rb[queue[h] + 1]; ++i) {
      const auto k = rc[i];
      const auto u = state_of[k];
      if (pol[u] == kNone) {
        pol[u] = k;
        queue.push_back(u);
      }
    }
  return pol;
}

}  // namespace riskplan::mdp::solver
