// certify_policy(): the sweep shortcut that keeps a warm start's policy when it is provably still
// optimal at a smaller gamma. Checked against independent cold solves (bracket soundness and
// width at the initial state, the evaluated policy value) and against the closed-form switch of
// the two-routes model (the check must fail across the switch).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "helpers.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;
using riskplan::mdp::testing::make;
using riskplan::mdp::testing::random_mdp;
using riskplan::mdp::testing::S;

namespace {

SolveOptions at(double g, double penalty = 40) {
  SolveOptions o;
  o.gamma = g;
  o.dead_end_penalty = penalty;
  o.find_min_gamma = false;
  return o;
}

// Two routes to the goal: safe (cost 3) and risky (0 or 4, p = 1/2); risky is optimal above
// gamma* = 1/tribonacci ~ 0.5436890127, safe below (see test_solve.cpp for the derivation).
ExplicitMdp two_routes() {
  return make({S{false, {{{1, 1.0, 3.0}}, {{1, 0.5, 0.0}, {2, 0.5, 4.0}}}}, S{true, {}}, S{true, {}}});
}
constexpr double kSwitch = 0.543689012692076;

}  // namespace

TEST(Certify, FailsAcrossThePolicySwitchAndHoldsOnEachSide) {
  const auto m = two_routes();
  const PreparedMdp pm(m);
  const auto above = solve(pm, at(0.7));
  ASSERT_EQ(above.policy[0], 1);
  SolveResult c;
  ASSERT_TRUE(certify_policy(pm, at(0.6), above, c));  // risky still optimal
  EXPECT_EQ(c.policy[0], 1);
  const double l = -std::log(0.6);
  EXPECT_NEAR(c.value_at_initial, std::log((1 + std::exp(4 * l)) / 2) / l, 1e-9);
  EXPECT_LE(c.lower_bound, c.upper_bound);
  EXPECT_LE(c.upper_bound - c.lower_bound, 1e-9 * 1.01);
  EXPECT_EQ(c.sweeps, 0u);
  // Just below the switch the risky route is worse: no certificate, the result is untouched.
  SolveResult untouched;
  untouched.message = "unchanged";
  EXPECT_FALSE(certify_policy(pm, at(kSwitch - 1e-4), c, untouched));
  EXPECT_EQ(untouched.message, "unchanged");
  EXPECT_TRUE(certify_policy(pm, at(kSwitch + 1e-4), c, untouched));
  // Below the switch, the safe policy certifies further down.
  const auto below = solve(pm, at(0.5));
  ASSERT_EQ(below.policy[0], 0);
  ASSERT_TRUE(certify_policy(pm, at(0.3), below, c));
  EXPECT_NEAR(c.value_at_initial, 3.0, 1e-9);
  // Gamma 1 -> gamma 1 (expected cost): certified with the same value.
  const auto neutral = solve(pm, at(1.0));
  ASSERT_TRUE(certify_policy(pm, at(1.0), neutral, c));
  EXPECT_NEAR(c.value_at_initial, 2.0, 1e-12);
  // Not applicable in MaxProb mode; an increasing gamma is rejected like a warm start.
  EXPECT_THROW(certify_policy(pm, at(0.8), above, c), std::invalid_argument);
}

// On random models, along descending gamma chains: every certified result's bracket at the
// initial state contains the optimum found by an independent cold solve, is at most epsilon wide,
// and its upper bound is the exact value of its policy (evaluate_policy).
TEST(Certify, SoundAgainstColdSolvesOnRandomModels) {
  std::size_t certified = 0, tried = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const auto m = random_mdp(seed, 12 + seed % 17, 1, 4, 0.1);
    const PreparedMdp pm(m);
    std::vector<double> gammas;
    for (double g = 1.0; g > 0.35; g -= 0.013 + 0.002 * static_cast<double>(seed % 5)) gammas.push_back(g);
    SolveResult prev = solve(pm, at(gammas[0]));
    for (std::size_t i = 1; i < gammas.size(); ++i) {
      const SolveOptions o = at(gammas[i]);
      const SolveResult cold = solve(m, o);
      SolveResult c;
      ++tried;
      if (!prev.feasible || !cold.feasible || !certify_policy(pm, o, prev, c)) {
        prev = solve(pm, o, &prev);
        continue;
      }
      ++certified;
      const double tol = 1e-9 * (1 + std::abs(cold.value_at_initial));
      EXPECT_LE(c.lower_bound, cold.upper_bound + tol) << "seed " << seed << " gamma " << o.gamma;
      EXPECT_LE(cold.lower_bound, c.upper_bound + tol) << "seed " << seed << " gamma " << o.gamma;
      EXPECT_LE(c.upper_bound - c.lower_bound, o.epsilon * 1.01 + 1e-12 * std::abs(c.upper_bound));
      const auto ev = evaluate_policy(m, c.policy, o.gamma, o);
      EXPECT_NEAR(ev.certainty_equivalent, c.upper_bound, tol) << "seed " << seed << " gamma " << o.gamma;
      EXPECT_NEAR(c.certainty_equivalent, ev.certainty_equivalent, tol);
      prev = c;  // chains of certified results, as in a sweep
    }
  }
  // The shortcut must actually apply on most steps of these slowly varying chains.
  EXPECT_GT(certified, tried / 2) << certified << " of " << tried;
}
