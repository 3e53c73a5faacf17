// Analytic tests of solve() / evaluate_policy(). Each closed form is derived in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "helpers.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/graph.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;
using riskplan::mdp::testing::make;
using riskplan::mdp::testing::S;

namespace {

SolveOptions with_gamma(double g) {
  SolveOptions o;
  o.gamma = g;
  return o;
}

// Two routes from s0 to the goal (state 1):
//   safe  (choice 0): cost 3 surely;
//   risky (choice 1): cost 0 or 4 with probability 1/2 each (E = 2).
// Risk-neutral: risky (2 < 3). Exponential utility with z = e^lambda = 1/gamma:
//   U_safe = z^3, U_risky = (1 + z^4)/2. Equal iff z^4 - 2 z^3 + 1 = 0
//   = (z - 1)(z^3 - z^2 - z - 1): z* is the tribonacci constant
//   (1 + cbrt(19 + 3 sqrt 33) + cbrt(19 - 3 sqrt 33)) / 3 ~ 1.8392867552.
//   For gamma > gamma* = 1/z* risky is better, below it safe is better.
ExplicitMdp two_routes() {
  return make({S{false, {{{1, 1.0, 3.0}}, {{1, 0.5, 0.0}, {2, 0.5, 4.0}}}}, S{true, {}}, S{true, {}}});
}
double switch_gamma() {
  const double r = std::sqrt(33.0);
  const double z = (1.0 + std::cbrt(19.0 + 3.0 * r) + std::cbrt(19.0 - 3.0 * r)) / 3.0;
  return 1.0 / z;
}

}  // namespace

TEST(Solve, TwoRoutesRiskNeutral) {
  const auto m = two_routes();
  const auto r = solve(m, with_gamma(1.0));
  EXPECT_EQ(r.policy[0], 1);
  EXPECT_NEAR(r.value_at_initial, 2.0, 1e-12);
  EXPECT_NEAR(r.expected_cost, 2.0, 1e-12);
  EXPECT_NEAR(r.cost_variance, 4.0, 1e-12);  // 0 or 4 with prob 1/2
  EXPECT_NEAR(r.goal_probability, 1.0, 1e-15);
}

TEST(Solve, TwoRoutesSwitchGammaClosedForm) {
  const auto m = two_routes();
  const double gs = switch_gamma();
  ASSERT_NEAR(gs, 0.543689012692076, 1e-12);
  const auto above = solve(m, with_gamma(gs + 1e-6));
  const auto below = solve(m, with_gamma(gs - 1e-6));
  EXPECT_EQ(above.policy[0], 1) << "risky just above gamma*";
  EXPECT_EQ(below.policy[0], 0) << "safe just below gamma*";
  // Values: safe CE is exactly 3; risky CE = ln((1 + z^4)/2) / lambda.
  EXPECT_NEAR(below.value_at_initial, 3.0, 1e-9);
  const double l = -std::log(gs + 1e-6);
  EXPECT_NEAR(above.value_at_initial, std::log((1 + std::exp(4 * l)) / 2) / l, 1e-9);
  EXPECT_LT(above.value_at_initial, 3.0);
  EXPECT_NEAR(above.certainty_equivalent, above.value_at_initial, 1e-9);
}

TEST(Solve, CertaintyEquivalentLimits) {
  // Risky route alone: C in {0, 4} w.p. 1/2. CE(gamma) = ln((1 + e^(4 lambda))/2)/lambda.
  const auto m = make({S{false, {{{1, 0.5, 0.0}, {1, 0.5, 4.0}}}}, S{true, {}}});
  for (double g : {1.0 - 1e-7, 0.999, 0.5, 1e-3, 1e-12}) {
    const auto r = solve(m, with_gamma(g));
    const double l = -std::log(g);
    EXPECT_NEAR(r.value_at_initial, std::log1p(std::expm1(4 * l) / 2) / l, 1e-8 * (1 + r.value_at_initial)) << g;
    EXPECT_GE(r.value_at_initial, 2.0 - 1e-9);
    EXPECT_LE(r.value_at_initial, 4.0 + 1e-9);
  }
  // gamma -> 1: E[C] = 2; gamma -> 0: worst case 4 (within ln 2 / lambda).
  EXPECT_NEAR(solve(m, with_gamma(1.0 - 1e-9)).value_at_initial, 2.0, 1e-6);
  const auto tiny = solve(m, with_gamma(1e-300));
  EXPECT_NEAR(tiny.value_at_initial, 4.0, std::log(2.0) / (300 * std::log(10.0)) + 1e-9);
}

// Retry loop: "try" costs c; with prob p it fails (back to s0), else goal. C = c N, N ~ Geom(1-p)
// on {1, 2, ...}: E[C] = c/(1-p), Var[C] = c^2 p/(1-p)^2,
// U = E[e^(lambda c N)] = (1-p) e^(lambda c) / (1 - p e^(lambda c)) when p e^(lambda c) < 1,
// so gamma_min = p^(1/c).
// The same chain split in two states (s0 -c-> s1, s1 -> s0 w.p. p at cost 0, goal w.p. 1-p)
// has the same distribution and exercises the multi-state SCC path.
ExplicitMdp retry(double p, double c, bool split) {
  if (!split) return make({S{false, {{{0, p, c}, {1, 1 - p, c}}}}, S{true, {}}});
  return make({S{false, {{{1, 1.0, c}}}}, S{false, {{{0, p, 0.0}, {2, 1 - p, 0.0}}}}, S{true, {}}});
}

TEST(Solve, RetryLoopClosedForms) {
  for (bool split : {false, true}) {
    const double p = 0.6, c = 2.0;
    const auto m = retry(p, c, split);
    const auto r = solve(m, with_gamma(1.0));
    EXPECT_NEAR(r.value_at_initial, c / (1 - p), 1e-9) << split;
    EXPECT_LE(r.lower_bound, c / (1 - p) + 1e-12);
    EXPECT_GE(r.upper_bound, c / (1 - p) - 1e-9);
    EXPECT_LE(r.upper_bound - r.lower_bound, 1e-9);
    EXPECT_NEAR(r.cost_variance, c * c * p / ((1 - p) * (1 - p)), 1e-8);
    const double g = 0.9, l = -std::log(g);
    ASSERT_LT(p * std::exp(l * c), 1.0);
    const auto rg = solve(m, with_gamma(g));
    const double u = (1 - p) * std::exp(l * c) / (1 - p * std::exp(l * c));
    EXPECT_TRUE(rg.feasible);
    EXPECT_NEAR(rg.value_at_initial, std::log(u) / l, 1e-8) << split;
    EXPECT_LE(rg.lower_bound, std::log(u) / l + 1e-9);
    EXPECT_GE(rg.upper_bound, std::log(u) / l - 1e-9);
    EXPECT_NEAR(rg.certainty_equivalent, std::log(u) / l, 1e-8);
    EXPECT_NEAR(rg.expected_cost, c / (1 - p), 1e-9);
  }
}

TEST(Solve, RetryLoopMinFeasibleGamma) {
  for (bool split : {false, true}) {
    const double p = 0.5, c = 1.0;  // gamma_min = p^(1/c) = 0.5
    const auto m = retry(p, c, split);
    const auto r = solve(m, with_gamma(0.3));
    EXPECT_FALSE(r.feasible) << split;
    EXPECT_NE(r.message.find("infeasible"), std::string::npos);
    ASSERT_TRUE(r.min_feasible_gamma.has_value());
    EXPECT_NEAR(*r.min_feasible_gamma, 0.5, 1e-6) << split;
    EXPECT_GE(*r.min_feasible_gamma, 0.5);
    EXPECT_TRUE(solve(m, with_gamma(0.5 + 1e-4)).feasible);
    SolveOptions o = with_gamma(0.5 - 1e-4);
    o.find_min_gamma = false;
    const auto r2 = solve(m, o);
    EXPECT_FALSE(r2.feasible);
    EXPECT_FALSE(r2.min_feasible_gamma.has_value());
  }
}

// Two retry loops from s0: A (cost 1, fails w.p. 1/2: finite iff 1/2 e^lambda < 1, gamma > 1/2)
// and B (cost 3, fails w.p. 1/10: gamma > 10^(-1/3) ~ 0.4642). At gamma = 0.6 A is optimal
// (CE ln 5 / lambda ~ 3.15 against ~ 4.01 for B), so the first feasible policy's own threshold
// (1/2) is not the answer: the search must find B below it. The smallest feasible gamma is B's.
TEST(Solve, MinFeasibleGammaLooksBelowTheFirstPolicysThreshold) {
  const auto m = make({S{false, {{{0, 0.5, 1.0}, {1, 0.5, 1.0}}, {{0, 0.1, 3.0}, {1, 0.9, 3.0}}}}, S{true, {}}});
  const double lambda = -std::log(0.6), z = std::exp(lambda);
  const auto at = solve(m, with_gamma(0.6));
  ASSERT_TRUE(at.feasible);
  EXPECT_EQ(at.policy[0], 0);
  EXPECT_NEAR(at.value_at_initial, std::log(0.5 * z / (1 - 0.5 * z)) / lambda, 1e-6);
  const auto r = solve(m, with_gamma(0.3));
  EXPECT_FALSE(r.feasible);
  ASSERT_TRUE(r.min_feasible_gamma.has_value());
  EXPECT_NEAR(*r.min_feasible_gamma, std::pow(10.0, -1.0 / 3.0), 1e-6);
  EXPECT_GE(*r.min_feasible_gamma, std::pow(10.0, -1.0 / 3.0) - 1e-12);
}

TEST(Solve, InfeasibleLoopAvoidedWhenAlternativeExists) {
  // s0: retry loop (p = 0.5, c = 1, diverges for gamma < 0.5) or a sure route of cost 10.
  const auto m = make({S{false, {{{0, 0.5, 1.0}, {1, 0.5, 1.0}}, {{1, 1.0, 10.0}}}}, S{true, {}}});
  const auto r = solve(m, with_gamma(0.3));
  EXPECT_TRUE(r.feasible);
  EXPECT_EQ(r.policy[0], 1);
  EXPECT_NEAR(r.value_at_initial, 10.0, 1e-9);
}

TEST(Solve, LogSpaceStableOnLongChainAtTinyGamma) {
  // 1000 steps, each costing 1 or 2 with probability 1/2: CE = 1000 * ln((e^l + e^(2l))/2)/l.
  // At gamma = 0.01, U = e^(lambda C) ~ e^(9000) overflows doubles: only log space works.
  const int n = 1000;
  std::vector<S> st;
  for (int i = 0; i < n; ++i) st.push_back(S{false, {{{static_cast<StateId>(i + 1), 0.5, 1.0}, {static_cast<StateId>(i + 1), 0.5, 2.0}}}});
  st.push_back(S{true, {}});
  // Outcomes to the same target with different costs are legal transitions (costs per transition).
  const auto m = make(st);
  const double g = 0.01, l = -std::log(g);
  const auto r = solve(m, with_gamma(g));
  const double per_step = (l + std::log1p(std::exp(l)) - std::log(2.0)) / l;
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR(r.value_at_initial, n * per_step, 1e-8 * n);
  EXPECT_NEAR(r.certainty_equivalent, n * per_step, 1e-8 * n);
  EXPECT_NEAR(r.expected_cost, 1500.0, 1e-8);
  EXPECT_NEAR(r.cost_variance, 250.0, 1e-8);
}

TEST(Solve, ZeroCostSelfLoopIsNotAFreeLunch) {
  // s0: "wait" (zero-cost self-loop) or "go": goal or dead end (state 2) w.p. 1/2, cost 0.
  // Value iteration from 0 would stall at 0 on "wait" forever; the proper optimum is D/2.
  const auto m = make({S{false, {{{0, 1.0, 0.0}}, {{1, 0.5, 0.0}, {2, 0.5, 0.0}}}}, S{true, {}}, S{false, {}}});
  SolveOptions o;
  o.dead_end_penalty = 1000;
  for (double g : {1.0, 0.9}) {
    o.gamma = g;
    const auto r = solve(m, o);
    EXPECT_EQ(r.policy[0], 1);
    const double l = -std::log(g);
    EXPECT_NEAR(r.value_at_initial, g == 1.0 ? 500.0 : std::log(0.5 + 0.5 * std::exp(l * 1000)) / l, 1e-7);
    EXPECT_NEAR(r.goal_probability, 0.5, 1e-12);
  }
}

TEST(Solve, ZeroCostCycleBetweenStates) {
  // s0 <-> s1 at zero cost; s0 exits at cost 7, s1 at cost 5 (both to the goal).
  // Optimum: V(s0) = V(s1) = 5 (walk to s1 for free, then exit); the policy must leave the cycle.
  const auto m = make({S{false, {{{1, 1.0, 0.0}}, {{2, 1.0, 7.0}}}}, S{false, {{{0, 1.0, 0.0}}, {{2, 1.0, 5.0}}}}, S{true, {}}});
  for (double g : {1.0, 0.5}) {
    const auto r = solve(m, with_gamma(g));
    EXPECT_NEAR(r.value[0], 5.0, 1e-9);
    EXPECT_NEAR(r.value[1], 5.0, 1e-9);
    EXPECT_EQ(r.policy[0], 0);
    EXPECT_EQ(r.policy[1], 1);
    EXPECT_NEAR(r.goal_probability, 1.0, 1e-12);
    EXPECT_NEAR(r.expected_cost, 5.0, 1e-9);
  }
}

TEST(Solve, NegativeCostsOnLeavingTransitions) {
  // Goal reward 10 on entering the goal from a retry loop: C = N - 10 with N ~ Geom(1/2):
  // E[C] = 2 - 10 = -8.
  const auto m = make({S{false, {{{0, 0.5, 1.0}, {1, 0.5, -9.0}}}}, S{true, {}}});
  const auto r = solve(m, with_gamma(1.0));
  EXPECT_NEAR(r.value_at_initial, -8.0, 1e-9);
  // gamma < 1: U = E[e^(l(N - 10))] = e^(-10 l) * 0.5 e^l / (1 - 0.5 e^l).
  const double g = 0.8, l = -std::log(g);
  const auto rg = solve(m, with_gamma(g));
  EXPECT_NEAR(rg.value_at_initial, (-10 * l + std::log(0.5 * std::exp(l) / (1 - 0.5 * std::exp(l)))) / l, 1e-8);
}

TEST(Solve, NegativeCostsInsideACycleWithBoundedOptimum) {
  // s0 -(-1)-> s1, s1 -(+3)-> s0: the cycle costs +2 per round, so the optimum is bounded.
  // s0 also exits at cost 10, s1 at cost 1. V(s1) = min(1, 3 + V(s0)), V(s0) = min(10, -1 + V(s1)):
  // V(s0) = 0, V(s1) = 1.
  const auto m = make({S{false, {{{1, 1.0, -1.0}}, {{2, 1.0, 10.0}}}}, S{false, {{{0, 1.0, 3.0}}, {{2, 1.0, 1.0}}}}, S{true, {}}});
  const auto r = solve(m, with_gamma(1.0));
  EXPECT_NEAR(r.value[0], 0.0, 1e-9);
  EXPECT_NEAR(r.value[1], 1.0, 1e-9);
  EXPECT_EQ(r.policy[0], 0);
  EXPECT_EQ(r.policy[1], 1);
  EXPECT_LE(r.lower_bound, r.upper_bound);
  const auto rg = solve(m, with_gamma(0.7));
  EXPECT_NEAR(rg.value[0], 0.0, 1e-9);  // deterministic: CE = cost
  EXPECT_NEAR(rg.value[1], 1.0, 1e-9);
}

TEST(Solve, RewardGainingCycleIsRejected) {
  // s0 -(-3)-> s1 -(+1)-> s0 gains 2 per round forever; the goal is reachable, but the optimum is -inf.
  const auto m = make({S{false, {{{1, 1.0, -3.0}}, {{2, 1.0, 1.0}}}}, S{false, {{{0, 1.0, 1.0}}, {{2, 1.0, 1.0}}}}, S{true, {}}});
  for (double g : {1.0, 0.9}) {
    try {
      solve(m, with_gamma(g));
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("unbounded"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("state"), std::string::npos) << e.what();
    }
  }
  // A negative self-loop that never exits, too.
  const auto m2 = make({S{false, {{{0, 1.0, -1.0}}, {{1, 1.0, 1.0}}}}, S{true, {}}});
  EXPECT_THROW(solve(m2, with_gamma(1.0)), std::invalid_argument);
}

// Dead ends. s0: A = goal w.p. 0.9 / dead end w.p. 0.1, cost 1; B = cost 50 to s1, s1 -> goal at 0.
// Penalty D: Q_A = 1 + 0.1 D, Q_B = 50 -> A for D < 490, B above. MaxProb: P* = 1, only B keeps it.
ExplicitMdp dead_end_model() {
  return make({S{false, {{{2, 0.9, 1.0}, {3, 0.1, 1.0}}, {{1, 1.0, 50.0}}}}, S{false, {{{2, 1.0, 0.0}}}}, S{true, {}}, S{false, {}}});
}

TEST(Solve, DeadEndPenaltyMode) {
  const auto m = dead_end_model();
  SolveOptions o;
  o.dead_end_penalty = 100;
  auto r = solve(m, o);
  EXPECT_EQ(r.policy[0], 0);
  EXPECT_NEAR(r.value_at_initial, 11.0, 1e-12);
  EXPECT_NEAR(r.goal_probability, 0.9, 1e-12);
  EXPECT_NEAR(r.expected_cost, 11.0, 1e-12);
  EXPECT_NEAR(r.value[3], 100.0, 0);  // entering the dead end costs D
  o.dead_end_penalty = 1000;
  r = solve(m, o);
  EXPECT_EQ(r.policy[0], 1);
  EXPECT_NEAR(r.value_at_initial, 50.0, 1e-12);
  EXPECT_NEAR(r.goal_probability, 1.0, 1e-12);
}

TEST(Solve, MaxProbMode) {
  const auto m = dead_end_model();
  SolveOptions o;
  o.dead_ends = DeadEndMode::MaxProb;
  o.dead_end_penalty = 1;  // ignored in MaxProb mode
  const auto r = solve(m, o);
  EXPECT_EQ(r.policy[0], 1);
  EXPECT_NEAR(r.goal_probability, 1.0, 1e-12);
  EXPECT_NEAR(r.value_at_initial, 50.0, 1e-12);
  const auto p = max_goal_probability(m);
  EXPECT_NEAR(p.value_at_initial, 1.0, 1e-12);
  EXPECT_EQ(p.policy[0], 1);
}

TEST(Solve, MaxProbModeWithPreservingSelfLoop) {
  // s0: "wait" (P*-preserving zero-cost self-loop), "gamble" (goal w.p. 0.3, else dead end, cost 2),
  // "safe" (s1 at cost 4; s1: goal w.p. 0.6 / dead w.p. 0.4 at cost 1 or back to s0... ).
  // s1's only choice: goal w.p. 0.6, dead w.p. 0.4, cost 1. So P*(s0) = 0.6 via "safe".
  // The criterion is optimized among proper P*-preserving policies: "wait" forever is excluded.
  const auto m = make({S{false, {{{0, 1.0, 0.0}}, {{2, 0.3, 2.0}, {3, 0.7, 2.0}}, {{1, 1.0, 4.0}}}},
                       S{false, {{{2, 0.6, 1.0}, {3, 0.4, 1.0}}}}, S{true, {}}, S{false, {}}});
  SolveOptions o;
  o.dead_ends = DeadEndMode::MaxProb;
  for (double g : {1.0, 0.8}) {
    o.gamma = g;
    const auto r = solve(m, o);
    EXPECT_EQ(r.policy[0], 2);
    EXPECT_NEAR(r.goal_probability, 0.6, 1e-12);
    EXPECT_NEAR(r.expected_cost, 5.0, 1e-12);  // dead ends cost 0 in MaxProb mode
    EXPECT_NEAR(r.value_at_initial, 5.0, 1e-9);  // deterministic cost 5 on every path
  }
  const auto p = max_goal_probability(m);
  EXPECT_NEAR(p.value_at_initial, 0.6, 1e-12);
  EXPECT_NEAR(p.upper_bound, 0.6, 1e-12);
  EXPECT_NEAR(p.goal_probability, 0.6, 1e-12);
}

TEST(Solve, MaxGoalProbabilityThroughEndComponent) {
  // s0 <-> s1 freely (end component); s0 exits to goal w.p. 0.2 (else dead), s1 w.p. 0.7 (else dead).
  // P* = 0.7 in both; upper value iteration from 1 would stall at 1 without collapsing.
  const auto m = make({S{false, {{{1, 1.0, 1.0}}, {{2, 0.2, 1.0}, {3, 0.8, 1.0}}}},
                       S{false, {{{0, 1.0, 1.0}}, {{2, 0.7, 1.0}, {3, 0.3, 1.0}}}}, S{true, {}}, S{false, {}}});
  const auto p = max_goal_probability(m, 1e-12);
  EXPECT_NEAR(p.lower_bound, 0.7, 1e-12);
  EXPECT_NEAR(p.upper_bound, 0.7, 1e-12);
  EXPECT_NEAR(p.goal_probability, 0.7, 1e-12);
  EXPECT_EQ(p.policy[0], 0);
  EXPECT_EQ(p.policy[1], 1);
}

TEST(Solve, VarianceApproximationNearGammaOne) {
  // Retry loop p = 1/2, c = 1: E = 2, Var = 2. CE = E + (lambda/2) Var + O(lambda^2).
  const auto m = retry(0.5, 1.0, false);
  for (double g : {0.999, 0.9999}) {
    const double l = -std::log(g);
    const auto r = solve(m, with_gamma(g));
    EXPECT_NEAR(r.certainty_equivalent, 2.0 + l / 2 * 2.0, 20 * l * l) << g;
  }
}

TEST(Solve, OptionsValidation) {
  const auto m = two_routes();
  auto expect_field = [&](SolveOptions o, const char* field) {
    try {
      solve(m, o);
      FAIL() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SolveOptions o;
  o.gamma = 0;
  expect_field(o, "gamma");
  o = {};
  o.gamma = 1.5;
  expect_field(o, "gamma");
  o = {};
  o.epsilon = -1;
  expect_field(o, "epsilon");
  o = {};
  o.dead_end_penalty = -1;
  expect_field(o, "dead_end_penalty");
  o = {};
  o.max_sweeps = 0;
  expect_field(o, "max_sweeps");
}

TEST(Solve, BracketContainsExactValueOnRandomModels) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const auto m = riskplan::mdp::testing::random_mdp(seed, 25);
    for (double g : {1.0, 0.95, 0.7}) {
      SolveOptions o = with_gamma(g);
      o.dead_end_penalty = 40;
      const auto r = solve(m, o);
      if (!r.feasible) {
        // Infeasible: the reported smallest feasible gamma must be feasible, slightly less not.
        ASSERT_LT(g, 1.0);
        ASSERT_TRUE(r.min_feasible_gamma.has_value());
        SolveOptions o2 = o;
        o2.find_min_gamma = false;
        o2.epsilon = 1e-3;          // near the critical gamma value iteration converges slowly;
        o2.max_sweeps = 200'000;    // feasibility only needs a finite upper bound
        o2.gamma = *r.min_feasible_gamma;
        EXPECT_TRUE(solve(m, o2).feasible) << seed;
        o2.gamma = *r.min_feasible_gamma - 1e-5;
        EXPECT_FALSE(solve(m, o2).feasible) << seed;
        continue;
      }
      EXPECT_LE(r.lower_bound, r.upper_bound + 1e-12);
      EXPECT_LE(r.upper_bound - r.lower_bound, 1e-9 * 1.01) << seed << " " << g;
      // The upper bound is the exact value of the returned policy.
      const auto ev = evaluate_policy(m, r.policy, g, o);
      EXPECT_NEAR(ev.certainty_equivalent, r.upper_bound, 1e-8 * (1 + std::abs(r.upper_bound))) << seed << " " << g;
      // No single-choice deviation improves on the solution (optimality check by one-step lookahead).
      for (StateId s = 0; s < m.num_states(); ++s) {
        if (r.policy[s] < 0 || !std::isfinite(r.value[s])) continue;
        for (std::size_t k = 0; k < m.num_choices(s); ++k) {
          Policy alt = r.policy;
          alt[s] = static_cast<std::int32_t>(k);
          ExplicitMdp ms = m;
          ms.initial = s;
          const auto e2 = evaluate_policy(ms, alt, g, o);
          EXPECT_GE(e2.certainty_equivalent, r.value[s] - 1e-7 * (1 + std::abs(r.value[s]))) << seed << " s" << s << " k" << k;
        }
      }
    }
  }
}

// A two-state cycle whose values are 650 nats apart in log space (beyond the range of the
// linear-space sweep, U = e^(W - R)) and a transition probability of 1e-300: the solve must
// still be exact. s0 -a (cost 1)-> goal w.p. 1 - q, s1 w.p. q; s1 -b (cost C)-> goal or s0, 1/2 each.
// With U = E[e^(lambda cost)]: U0 = e^l (1 - q) + e^l q U1 and U1 = e^(lC) (1 + U0) / 2, so
// U0 = e^l (1 - q + q e^(lC) / 2) / (1 - e^l q e^(lC) / 2) and U1 follows.
TEST(Solve, LogSweepAcrossAWideValueSpan) {
  const double g = 0.5, l = -std::log(g), q = 1e-300, C = 650.0 / l;
  const auto m = make({S{false, {{{2, 1 - q, 1.0}, {1, q, 1.0}}}}, S{false, {{{2, 0.5, C}, {0, 0.5, C}}}}, S{true, {}}});
  const double a = std::exp(l) * q * std::exp(l * C) / 2;
  const double u0 = std::exp(l) * (1 - q + q * std::exp(l * C) / 2) / (1 - a);
  const double u1 = std::exp(l * C) * (1 + u0) / 2;
  ASSERT_GT(std::log(u1) - std::log(u0), 600.0);
  const auto r = solve(m, with_gamma(g));
  ASSERT_TRUE(r.feasible);
  EXPECT_NEAR(r.value[0], std::log(u0) / l, 1e-9 * std::log(u0) / l);
  EXPECT_NEAR(r.value[1], std::log(u1) / l, 1e-9 * std::log(u1) / l);
  EXPECT_LE(r.lower_value[1], std::log(u1) / l * (1 + 1e-12));
  EXPECT_GE(r.value[1], std::log(u1) / l * (1 - 1e-12));
}

// The sweep-kernel counters are a part of the total: the split retry chain is one cyclic block
// solved by value-iteration sweeps over its 2 internal transitions (s0 -> s1, s1 -> s0; the
// transition to the goal leaves the block and is folded into a constant).
TEST(Solve, SweepCountersArePartOfTheUpdates) {
  for (double g : {1.0, 0.9}) {
    const auto r = solve(retry(0.6, 2.0, true), with_gamma(g));
    EXPECT_GT(r.sweeps, 0u);
    EXPECT_EQ(r.sweep_updates, 2u * r.sweeps);
    EXPECT_LT(r.sweep_updates, r.transition_updates);
    EXPECT_GE(r.sweep_seconds, 0.0);
  }
}

// A solve stopped (max_sweeps or time_limit_s) before any finite-utility policy was found says
// "undecided", not "infeasible": the split retry loop at gamma = 0.3 < p^(1/c) = 0.5 is
// infeasible, which the uncapped solve proves (divergence certificate after 64 sweeps), but 10
// sweeps, or a time limit already over at the first check (every 8th sweep), prove nothing.
TEST(Solve, StoppedBeforeAFinitePolicyIsUndecided) {
  const auto m = retry(0.5, 1.0, true);
  const auto proven = solve(m, with_gamma(0.3));
  EXPECT_FALSE(proven.feasible);
  EXPECT_NE(proven.message.find("infeasible"), std::string::npos) << proven.message;
  auto capped = with_gamma(0.3);
  capped.max_sweeps = 10;
  auto timed = with_gamma(0.3);
  timed.time_limit_s = 1e-9;
  for (const auto& [o, field] : {std::pair{capped, "max_sweeps"}, std::pair{timed, "time_limit_s"}}) {
    const auto r = solve(m, o);
    EXPECT_FALSE(r.feasible);
    EXPECT_NE(r.message.find("undecided"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(field), std::string::npos) << r.message;
    EXPECT_EQ(r.message.find("infeasible"), std::string::npos) << r.message;
    EXPECT_FALSE(r.min_feasible_gamma.has_value());
    EXPECT_LE(r.lower_bound, 1e300);
  }
  auto bad = with_gamma(0.9);
  bad.time_limit_s = -1;
  EXPECT_THROW(solve(m, bad), std::invalid_argument);
}

// A cycle whose transformed spectral radius is exactly 1: A (cost 1) reaches the goal with 1/10
// and B with 9/10; B returns to A at cost 0. At gamma = 9/10, e^lambda = 10/9, so one round
// A -> B -> A has weight 9/10 * 10/9 = 1 and U(A) = sum over rounds of 1/10 * 10/9 = infinity
// (value iteration grows only linearly in U: a strict-margin certificate never succeeds). The
// start's sure route of cost 10 is then optimal. Just above the boundary (gamma = 0.95) the
// loop is finite: U(A) = (1/10 e^lambda) / (1 - 9/10 e^lambda), CE = ln U / lambda.
TEST(Solve, DivergenceAtTheExactBoundaryRadiusIsProven) {
  // 0: start (sure route, or into the loop at cost 0); 1: A; 2: B; 3: goal.
  const auto m = make({S{false, {{{3, 1.0, 10.0}}, {{1, 1.0, 0.0}}}}, S{false, {{{3, 0.1, 1.0}, {2, 0.9, 1.0}}}},
                       S{false, {{{1, 1.0, 0.0}}}}, S{true, {}}});
  auto o = with_gamma(0.9);
  o.time_limit_s = 30;  // a guard only: the proof takes microseconds
  const auto r = solve(m, o);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_EQ(r.message.find("time_limit_s"), std::string::npos) << r.message;
  EXPECT_EQ(r.policy[0], 0);
  EXPECT_NEAR(r.value_at_initial, 10.0, 1e-9);
  EXPECT_EQ(r.lower_value[1], std::numeric_limits<double>::infinity());
  EXPECT_EQ(r.lower_value[2], std::numeric_limits<double>::infinity());
  // Just above the boundary both loop states are finite, with the closed form.
  const double g = 0.95, lambda = -std::log(g), z = std::exp(lambda);
  const auto above = solve(m, with_gamma(g));
  ASSERT_TRUE(above.feasible) << above.message;
  EXPECT_NEAR(above.value[1], std::log(0.1 * z / (1.0 - 0.9 * z)) / lambda, 1e-6);
}
