#pragma once
// The Bellman operators of the explicit solver on one block (internal), per objective: expected
// cost and goal probability (linear: bellman.cpp), exponential utility in log space, with its
// linear-space form U = e^(W - R) where the values' span allows (bellman_log.cpp).

#include <cmath>
#include <cstdint>
#include <vector>

#include "solve_common.hpp"

namespace riskplan::mdp::solver {

/// The numbers of the block being solved (refilled per block from the exit values) and the
/// operators on them: Gauss-Seidel sweeps, Q values, greedy policies and policy improvement.
/// Reads the exit values from the solver's per-state lower and upper values.
class BellmanKernel {
 public:
  BellmanKernel(Mode mode, double lambda, const std::vector<double>& lo, const std::vector<double>& hi)
      : mode(mode), lambda(lambda), lo(lo), hi(hi) {}

  const Mode mode;
  const double lambda;  // Log: -ln gamma
  bool maximize() const { return mode == Mode::Prob; }

  /// Numeric part of the block being solved (refilled per block from the exit values):
  struct Numbers {
    std::vector<double> w;       // Log: ln p + lambda c per internal transition
    std::vector<double> k_lo, k_hi;  // per local choice: exit constant (lo / hi exits)
    double start = kInf;         // lower start (Cost/Log): min over exits
    double exit_gap = 0;         // max over exits of hi - lo
  } num;
  const double* W = nullptr;     // weight per internal transition: p (Cost, Prob) or num.w (Log)
  /// Log mode, linear-space sweeps (sweep_log): weights p e^(lambda c) per internal transition,
  /// the reference R, e^(K_lo - R) per local choice, the largest finite K_lo, and U = e^(W - R).
  struct Linear {
    std::vector<double> e, k, u;
    double ref = 0, kmax = 0;
  };
  mutable Linear lin;

  /// Fills the numeric part (num, W) of @p b from the current exit values. Reads only the
  /// block's contiguous arrays (no gathers from the model). Returns the transitions it read.
  std::uint64_t fill(const Block& b);

  /// One Gauss-Seidel sweep over v; returns the largest change. Cost/Prob.
  /// Cost: transitions back to the updated super state itself (self-loops, mass s) are solved
  /// exactly, v(u) = (k + sum_{t != u} p v(t)) / (1 - s): the fixpoint of the state's own update,
  /// which keeps the iterates below the optimum (T is monotone and the optimum is a fixpoint).
  double sweep_linear(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const;
  /// Log-space Gauss-Seidel sweep, run in linear space where the block's values allow: with a
  /// reference R, U = e^(W - R) satisfies the linear equations of sweep_linear with weights
  /// p e^(lambda c) (computed once per block) and constants e^(K - R) (once per reference), so
  /// a sweep costs one exp and one log per state instead of one exp per transition and a log per
  /// choice. Why it is exact: e^x is monotone, so the minimum over choices and the self-loop
  /// formula are the same in both spaces; only the rounding differs (relative 1e-16 in U, the
  /// same order as the log-space sums). The reference moves when the values drift more than
  /// 300 nats from it; blocks whose values or constants span more than 600 nats (where U would
  /// under- or overflow) keep the log-space sweep.
  double sweep_log(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const;
  /// Whether the Log-mode operators can run in linear space, U = e^(W - ref) (lin.e, lin.k): the
  /// lower exit constants @p kc and values @p v within 600 nats of a reference (moved, and lin.k
  /// recomputed, when the values drift 300 nats from it).
  bool linear_ready(const Block& b, const std::vector<double>& kc, const std::vector<double>& v) const;

  /// Log-space Q value of local choice k.
  /// Choices with at most one term (common: deterministic actions) take no exp/log; the result is
  /// bitwise the general formula's (mx + ln(e^0) = mx).
  double q_log(const Block& b, std::uint32_t k, double kc, const std::vector<double>& v) const {
    const auto t0 = b.cbeg[k], t1 = b.cbeg[k + 1];
    if (t0 == t1) return kc;
    if (t1 == t0 + 1 && kc == -kInf) return W[t0] + v[b.tg[t0]];
    double mx = kc;
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) mx = std::max(mx, W[t] + v[b.tg[t]]);
    if (!(mx < kInf)) return kInf;
    if (mx == -kInf) return -kInf;
    double sum = kc == -kInf ? 0.0 : std::exp(kc - mx);
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) sum += std::exp(W[t] + v[b.tg[t]] - mx);
    return mx + std::log(sum);
  }

  /// q_value() with a bound @p err on its rounding error, for the certificates' checks.
  double q_with_error(const Block& b, std::uint32_t k, double kc, const std::vector<double>& v, double& err) const {
    constexpr double ulp = 1.2e-16;
    const auto t0 = b.cbeg[k], t1 = b.cbeg[k + 1];
    const double nterms = static_cast<double>(t1 - t0 + 2);
    if (mode == Mode::Log) {
      const double q = q_log(b, k, kc, v);
      err = 16.0 * nterms * ulp * (std::abs(q) + 1.0);
      return q;
    }
    double q = kc, mag = std::abs(q);
    for (auto t = t0; t < t1; ++t) {
      q += W[t] * v[b.tg[t]];
      mag += std::abs(W[t] * v[b.tg[t]]);
    }
    err = 4.0 * nterms * ulp * (mag + 1.0);
    return q;
  }

  /// Q value of choice k: constant kc plus its transitions against @p v (log-sum-exp in Log mode).
  double q_value(const Block& b, std::uint32_t k, double kc, const std::vector<double>& v) const {
    if (mode == Mode::Log) return q_log(b, k, kc, v);
    double q = kc;
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += W[t] * v[b.tg[t]];
    return q;
  }

  /// Policy improvement (minimization) against @p v: pol[u] switches to its best choice only on a
  /// clear improvement, more than rel_tol relative to the current choice's Q. Returns whether any
  /// state switched.
  bool improve_policy(const Block& b, const std::vector<double>& kc, const std::vector<double>& v,
                      std::vector<std::uint32_t>& pol, double rel_tol) const;
  /// Greedy local policy w.r.t. @p v. With @p tie_tol > 0 (only where the policy is then evaluated
  /// exactly, so its values stay sound), a choice within tie_tol of the best Q is replaced by the
  /// lowest-indexed such choice: equal Q values then give the same policy whatever rounding noise
  /// or convergence order (e.g. exact self-loop updates) separates them. Why it matters: the
  /// heuristic search verifies its envelope with this solver and expands the tips the returned
  /// policy reaches; on problems with many tied optimal plans (the paper's 40states), breaking
  /// ties by noise made it wander across equivalent branches (97 -> 3946 expansions).
  std::vector<std::uint32_t> greedy(const Block& b, const std::vector<double>& kc, const std::vector<double>& v,
                                    double tie_tol = 0.0) const;

  /// Ties for greedy(): far below the bracket's target (a tied choice costs at most this much more,
  /// so the bracket can still close) and far above the rounding of a Q value.
  static double tie_tolerance(double target) { return 1e-3 * target; }

 private:
  template <bool Max, bool Self>
  double sweep_linear_t(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const;
  /// Q of choice k in linear space (see sweep_log_linear), from lin.u = e^(v - ref).
  double q_linear(const Block& b, std::uint32_t u, std::uint32_t k) const;
  double sweep_log_linear(const Block& b, std::vector<double>& v) const;
  /// The log-space sweep itself (max-shifted sums).
  double sweep_log_direct(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const;
  /// ln of the sum over choice k's exits of p e^(lambda c + lo/hi(x)), max-shifted by @p mx.
  double log_sum_exits(const Block& b, std::size_t k, double mx, bool low) const;

  const std::vector<double>& lo;  // per state: lower values (exits of the block)
  const std::vector<double>& hi;  //   and upper values
  mutable std::vector<double> qbuf;  // per local choice: Q values (greedy)
};

}  // namespace riskplan::mdp::solver
