#pragma once
// Certificates of the explicit solver (internal): sound lower and upper bounds of a block from
// approximate values, checked with margins for their own rounding, and the Collatz-Wielandt
// certificate of states with infinite exponential utility.

#include <cstdint>
#include <vector>

#include "bellman.hpp"
#include "solve_common.hpp"

namespace riskplan::mdp::solver {

/// Checks bounds on the block whose numbers the kernel holds.
class CertificateChecker {
 public:
  explicit CertificateChecker(const BellmanKernel& k)
      : k_(k), mode(k.mode), lambda(k.lambda), num(k.num), W(k.W), lin(k.lin) {}

  /// Lower-bound certificate: l = value - exit_gap - tau d (d from evaluate) is a sound lower bound
  /// if T l >= l at every super state (T with the lower exit constants), checked with a margin
  /// covering the rounding of the check itself. Why: for an optimal proper policy pi* (finite
  /// utility) l <= T l <= T_pi* l implies l <= T_pi*^n l -> v*_lo <= v* (T_pi* is an affine map
  /// with spectral radius < 1 in U = e^W resp. in expected cost); if the optimum is infinite the
  /// claim is trivial. Requires internal costs >= 0 and collapsed zero-cost end components.
  bool lower_certificate(const Block& b, const std::vector<double>& value, const std::vector<double>& d,
                         double tau, std::vector<double>& l) const;

  /// Upper certificate for policy @p pol (proper): u = value + tau d with T_pol u <= u at every
  /// super state (hi exit constants), checked with a rounding margin. Why: T_pol is monotone and
  /// affine (in U = e^W for Log) with T_pol u <= u; properness (every state reaches an exit with
  /// positive probability) makes T_pol^n u - u strictly decreasing along every path, so the
  /// spectral radius of its linear part is < 1 and v_pol = lim T_pol^n u <= u.
  bool upper_certificate(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& value,
                         const std::vector<double>& d, double tau, std::vector<double>& u) const;

  /// Collatz-Wielandt certificate (Log): the largest set S of super states such that every choice
  /// of every state in S satisfies sum_{t in S} P e^(lambda c) e^v(t) >= e^v(s), up to rounding
  /// (kSpectralTolerance). Then every policy's transformed matrix on S has spectral radius >= 1,
  /// so no policy has finite utility from any state of S. Ties are the rule, not the exception:
  /// at the boundary gamma of a retry probability (ippc2006 blocksworld at gamma = 0.9,
  /// pick-tower retries with 9/10 e^lambda = 1) the optimal policy's radius is exactly 1, the
  /// iterates grow only linearly in U, and a strict margin (1e-12, the rule before) certified
  /// nothing: value iteration ran for minutes.
  std::vector<std::uint8_t> divergence_certificate(const Block& b, const std::vector<double>& v0) const;

  /// A step tau for the certificates (l = v - tau d, u = v + tau d) well above the rounding
  /// margins of their checks (q_with_error, lower_certificate_linear: a few ulps per term of
  /// the largest magnitude involved), so that they hold at the iterates' fixpoint.
  double rounding_step(const Block& b, const std::vector<double>& v) const;

 private:
  /// lower_certificate()'s check T l >= l in linear space (Log mode, linear_ready): with
  /// U = e^(l - ref), T_k U = e^(K_lo - ref) + sum p e^(lambda c) U(t) over all internal transitions
  /// (self-loops included: the plain operator), one exp per state instead of one per transition
  /// and a log per choice (ippc2006 tireworld p05 at gamma 0.9: the log-space check was 17% of the
  /// solve). Rounding: every factor (U, the weights lin.e, the constants lin.k) comes from an exp
  /// whose argument was rounded by at most ulp * A nats (A bounds |ref|, |l|, |K_lo| and lambda |c|),
  /// so has relative error <= E = 8 ulp (A + 2); a sum of n + 1 positive products then has relative
  /// error <= (n + 3) E, and the check accepts only Q >= U(u) (1 + (n + 4) 2E), which implies the exact
  /// inequality.
  bool lower_certificate_linear(const Block& b, const std::vector<double>& l) const;
  /// When @p cert proves no state infinite beyond those already known (v0 = +inf), retries with
  /// the Perron candidate. The candidate above sums affine iterates (exit constants included): it
  /// satisfies the certificate only where the iterates grow by more than their exit constants,
  /// which fails where the radius is exactly 1 and U grows linearly by exactly those constants
  /// (a two-state cycle of weight 9/10 e^lambda = 1 at gamma = 0.9 ran to max_sweeps).
  std::vector<std::uint8_t> or_perron(const Block& b, std::vector<std::uint8_t> cert,
                                      const std::vector<double>& v0) const;
  /// Candidate of the homogeneous operator (M y)(s) = min over choices of sum_{t in block}
  /// P e^(lambda c) y(t), exits left out: lazy power iterates y <- (y + M y) / 2, normalized to
  /// max 1, from y = e^(v0 - max v0). They approach M's nonlinear Perron vector (the lazy form
  /// converges on periodic cycles too), on which every sustaining choice holds with equality.
  /// Choices entering proven-infinite states, or with a proven-infinite exit, count as +inf.
  std::vector<double> perron_candidate(const Block& b, const std::vector<double>& v0) const;
  /// The largest set S of the certificate for candidate @p v (log space). States with v0 = +inf
  /// (proven infinite) belong to S and sustain every choice entering them. A worklist: a state
  /// leaves S when one of its choices' internal mass falls short, and only the choices entering
  /// it are checked again (a pass over every state per removal round cost seconds on ippc2006
  /// blocksworld p01, whose removals cascade through about 50k states).
  std::vector<std::uint8_t> certificate_on(const Block& b, const std::vector<double>& v,
                                           const std::vector<double>& v0) const;

  const BellmanKernel& k_;
  const Mode mode;
  const double lambda;
  const BellmanKernel::Numbers& num;  // the kernel's numbers of the current block,
  const double* const& W;             //   its weights
  BellmanKernel::Linear& lin;         //   and its linear-space form (scratch)
};

}  // namespace riskplan::mdp::solver
