// Brackets at the floating-point resolution of the values, and when a limit counts as having
// stopped a solve. The failure mode of mdp-lib's exploding blocksworld p03 (about two million
// states, values near 650) at small scale: an absolute epsilon below what double arithmetic
// resolves at the values' magnitude. Value iteration then reaches a fixpoint of its sweep whose
// bracket the old criterion could never accept, and swept on until a limit stopped it. The
// bracket must contain the optimum computed independently here (closed form, long double).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "helpers.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;

namespace {

double ring_cost(std::size_t i, double scale) { return scale * (1.0 + static_cast<double>(i % 7) / 10.0); }

/// A ring of n states (one SCC) and a goal: "advance" (cost c_i) reaches the goal w.p. p and the
/// next state otherwise; "detour" (cost 2 c_i) moves to the next state surely, never better.
ExplicitMdp leaky_ring(std::size_t n, double p, double scale) {
  ExplicitMdp m;
  const auto goal = static_cast<StateId>(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.add_state(false);
    const auto next = static_cast<StateId>((i + 1) % n);
    const double c = ring_cost(i, scale);
    m.add_choice({{goal, p, c}, {next, 1.0 - p, c}});
    m.add_choice({{next, 1.0, 2.0 * c}});
  }
  m.add_state(true);
  m.initial = 3;
  m.validate();
  return m;
}

/// Exact optimum at state i of leaky_ring, for gamma = 1 (expected cost) or gamma < 1 (certainty
/// equivalent), in long double: one period of the ring summed, the cycle closed geometrically.
double ring_value(std::size_t n, double p, double scale, double gamma, std::size_t i) {
  using L = long double;
  const L q = 1.0L - static_cast<L>(p);
  if (gamma == 1.0) {
    // V_i = c_i + q V_{i+1}: V_i = sum_k q^k c_{i+k} / (1 - q^n).
    L sum = 0, w = 1;
    for (std::size_t k = 0; k < n; ++k, w *= q) sum += w * ring_cost((i + k) % n, scale);
    return static_cast<double>(sum / (1.0L - w));
  }
  // U_i = e^(lambda c_i) (p + q U_{i+1}): U_i = A_i / (1 - B), B = prod_j q e^(lambda c_j).
  const L lambda = -std::log(static_cast<L>(gamma));
  L a = 0, w = 1;
  for (std::size_t k = 0; k < n; ++k) {
    const L e = std::exp(lambda * ring_cost((i + k) % n, scale));
    a += w * e * static_cast<L>(p);
    w *= q * e;
  }
  return static_cast<double>(std::log(a / (1.0L - w)) / lambda);
}

/// The bracket contains @p exact (up to the rounding of the reference itself) and is at the
/// resolution of the values: a few hundred ulps, far below what the old criterion accepted.
void expect_resolution_bracket(const SolveResult& r, double exact, double epsilon) {
  const double ulp = std::numeric_limits<double>::epsilon() * std::abs(exact);
  EXPECT_EQ(r.stopped_by, StopReason::None) << r.message;
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.lower_bound, exact + 2 * ulp);
  EXPECT_GE(r.upper_bound, exact - 2 * ulp);
  EXPECT_LE(r.upper_bound - r.lower_bound, 1e4 * ulp);
  EXPECT_LE(r.lower_bound, r.upper_bound);
  // Wider than epsilon: said so (no limit stopped it); within: closed, nothing to say.
  if (r.upper_bound - r.lower_bound > epsilon)
    EXPECT_NE(r.message.find("floating-point resolution"), std::string::npos) << r.message;
  else
    EXPECT_TRUE(r.message.empty()) << r.message;
}

}  // namespace

TEST(SolveResolution, SmallBlockWithEpsilonBelowTheValuesUlpTerminates) {
  // Values near 4e8: one ulp is 6e-8, epsilon 1e-9 cannot be met; the dense evaluation and the
  // lower certificate path (blocks up to 2000 states).
  const std::size_t n = 50;
  const double p = 0.3, scale = 1e8;
  const ExplicitMdp m = leaky_ring(n, p, scale);
  SolveOptions o;
  o.epsilon = 1e-9;
  o.max_sweeps = 1'000'000;
  const SolveResult r = solve(m, o);
  expect_resolution_bracket(r, ring_value(n, p, scale, 1.0, m.initial), o.epsilon);
  EXPECT_LT(r.sweeps, 10'000u);  // ended at the fixpoint, not at a limit
  EXPECT_EQ(r.policy[m.initial], 0);
}

TEST(SolveResolution, LargeBlockWithEpsilonBelowTheValuesUlpTerminates) {
  // More states than the exact-evaluation limit: the optimistic upper bound and the large-block
  // policy iteration's certificates (the path of the p03 block of 6,934 states).
  const std::size_t n = 2500;
  const double p = 0.3, scale = 1e8;
  const ExplicitMdp m = leaky_ring(n, p, scale);
  SolveOptions o;
  o.epsilon = 1e-9;
  o.max_sweeps = 20'000;
  const SolveResult r = solve(m, o);
  expect_resolution_bracket(r, ring_value(n, p, scale, 1.0, m.initial), o.epsilon);
  EXPECT_LT(r.sweeps, 10'000u);
  EXPECT_EQ(r.policy[m.initial], 0);
}

namespace {

/// The block structure of p03's slow block: a two-state block U (u0 reaches the goal w.p. 0.5,
/// else u1, which returns to u0; cost 1 per step) closes by its lower certificate with a gap
/// near half of epsilon, and a ring L of n states (cost c per step) leaves to u0 w.p. 0.05 per
/// step. L's target leaves a room of a few hundredths of epsilon over its exits' gap, below the
/// rounding of its checks at values near 20 c.
ExplicitMdp ring_over_pair(std::size_t n, double c) {
  ExplicitMdp m;
  const auto goal = static_cast<StateId>(n + 2), u0 = static_cast<StateId>(n), u1 = static_cast<StateId>(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    m.add_state(false);
    m.add_choice({{u0, 0.05, c}, {static_cast<StateId>((i + 1) % n), 0.95, c}});
  }
  m.add_state(false);
  m.add_choice({{goal, 0.5, 1.0}, {u1, 0.5, 1.0}});
  m.add_state(false);
  m.add_choice({{u0, 1.0, 1.0}});
  m.add_state(true);
  m.initial = 0;
  m.validate();
  return m;
}

}  // namespace

TEST(SolveResolution, LargeBlockAboveAnInexactBlockTerminates) {
  // Exact: V(u0) = 1 + 0.5 (1 + V(u0)) = 3; in the ring every state has V = 20 c + 3.
  const std::size_t n = 2500;
  const double c = 300.0;
  const ExplicitMdp m = ring_over_pair(n, c);
  SolveOptions o;
  o.epsilon = 1e-9;
  o.max_sweeps = 20'000;
  const SolveResult r = solve(m, o);
  expect_resolution_bracket(r, 20.0 * c + 3.0, o.epsilon);
  EXPECT_LT(r.sweeps, 10'000u);
}

TEST(SolveResolution, LogSpaceWithEpsilonBelowTheValuesUlpTerminates) {
  // gamma < 1: certainty equivalents near 4.7 (one ulp 9e-16) with epsilon 1e-15.
  const std::size_t n = 50;
  const double p = 0.3, scale = 1.0, gamma = 0.9;
  const ExplicitMdp m = leaky_ring(n, p, scale);
  SolveOptions o;
  o.gamma = gamma;
  o.epsilon = 1e-15;
  o.max_sweeps = 1'000'000;
  for (const bool prepared : {false, true}) {
    const PreparedMdp pm(m);
    const SolveResult r = prepared ? solve(pm, o) : solve(m, o);
    expect_resolution_bracket(r, ring_value(n, p, scale, gamma, m.initial), o.epsilon);
    EXPECT_LT(r.sweeps, 10'000u);
  }
}

TEST(SolveResolution, EpsilonAtTheResolutionCountsAsClosed) {
  // The same ring with an epsilon the values can resolve: closed, no message.
  const std::size_t n = 50;
  const double p = 0.3, scale = 1e8;
  const ExplicitMdp m = leaky_ring(n, p, scale);
  SolveOptions o;
  o.epsilon = 1e-3;
  const SolveResult r = solve(m, o);
  const double exact = ring_value(n, p, scale, 1.0, m.initial);
  EXPECT_EQ(r.stopped_by, StopReason::None);
  EXPECT_TRUE(r.message.empty()) << r.message;
  EXPECT_LE(r.upper_bound - r.lower_bound, o.epsilon);
  EXPECT_LE(r.lower_bound, exact * (1 + 1e-15));
  EXPECT_GE(r.upper_bound, exact * (1 - 1e-15));
}

namespace {

/// The initial state 0 reaches the goal directly (cost 1, or 1000 if @p ring_reachable); the
/// ring after it (states 1..n, a block of n states, value 100: 1 per round, goal w.p. 0.01) is
/// reached from it only if @p ring_reachable, through a second choice (cost 0.5).
ExplicitMdp start_and_ring(std::size_t n, bool ring_reachable) {
  ExplicitMdp m;
  const auto goal = static_cast<StateId>(n + 1);
  m.add_state(false);
  m.add_choice({{goal, 1.0, ring_reachable ? 1000.0 : 1.0}});
  if (ring_reachable) m.add_choice({{1, 1.0, 0.5}});
  for (std::size_t i = 0; i < n; ++i) {
    m.add_state(false);
    const auto next = static_cast<StateId>(1 + (i + 1) % n);
    m.add_choice({{goal, 0.01, 1.0}, {next, 0.99, 1.0}});
  }
  m.add_state(true);
  m.initial = 0;
  m.validate();
  return m;
}

}  // namespace

TEST(SolveResolution, SweepLimitElsewhereDoesNotOpenAClosedBracket) {
  // The sweep limit stops the ring's block (unreachable from the initial state), whose bracket
  // stays open; the initial state's bracket is exact: the solve counts as closed.
  const ExplicitMdp m = start_and_ring(100, false);
  SolveOptions o;
  o.max_sweeps = 1;
  const SolveResult r = solve(m, o);
  EXPECT_EQ(r.stopped_by, StopReason::None) << r.message;
  EXPECT_TRUE(r.message.empty()) << r.message;
  EXPECT_EQ(r.lower_bound, 1.0);
  EXPECT_EQ(r.upper_bound, 1.0);
  EXPECT_GT(r.value[1] - r.lower_value[1], o.epsilon);  // the ring itself was cut short
}

TEST(SolveResolution, SweepLimitOnTheInitialStatesPathStopsTheSolve) {
  // The ring is the initial state's best way (0.5 + 100 against 1000): its open bracket reaches
  // the initial state, so the limit stopped the solve.
  const ExplicitMdp m = start_and_ring(100, true);
  SolveOptions o;
  o.max_sweeps = 1;
  const SolveResult r = solve(m, o);
  EXPECT_EQ(r.stopped_by, StopReason::SweepLimit) << r.message;
  EXPECT_GT(r.upper_bound - r.lower_bound, o.epsilon);
  EXPECT_LE(r.lower_bound, 100.5 + 1e-12);
  EXPECT_GE(r.upper_bound, 100.5 - 1e-12);
}
