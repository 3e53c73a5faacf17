// solve() on a PreparedMdp (gamma-independent analyses cached for sweeps): identical to a cold
// solve of the plain model, warm-started sweeps within epsilon, results independent of threads.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "helpers.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;
using riskplan::mdp::testing::make;
using riskplan::mdp::testing::S;

namespace {

SolveOptions at(double g, DeadEndMode mode = DeadEndMode::Penalty) {
  SolveOptions o;
  o.gamma = g;
  o.dead_end_penalty = 40;
  o.dead_ends = mode;
  o.find_min_gamma = false;  // the bisection is tested once, below
  return o;
}

void expect_identical(const SolveResult& a, const SolveResult& b, const std::string& what) {
  ASSERT_EQ(a.feasible, b.feasible) << what;
  EXPECT_EQ(a.policy, b.policy) << what;
  EXPECT_EQ(a.value, b.value) << what;
  EXPECT_EQ(a.lower_value, b.lower_value) << what;
  EXPECT_EQ(a.lower_bound, b.lower_bound) << what;
  EXPECT_EQ(a.upper_bound, b.upper_bound) << what;
  EXPECT_EQ(a.certainty_equivalent, b.certainty_equivalent) << what;
  EXPECT_EQ(a.goal_probability, b.goal_probability) << what;
  EXPECT_EQ(a.min_feasible_gamma, b.min_feasible_gamma) << what;
  EXPECT_EQ(a.model_fingerprint, b.model_fingerprint) << what;
  EXPECT_EQ(a.solved_gamma, b.solved_gamma) << what;
}

/// Both brackets contain the optimum, so each lower value is below the other's upper value;
/// the warm bracket is within epsilon and its policy's exact value is its upper bound.
void expect_compatible(const ExplicitMdp& m, const SolveOptions& o, const SolveResult& warm, const SolveResult& cold,
                       const std::string& what) {
  ASSERT_EQ(warm.feasible, cold.feasible) << what;
  const double tol = 2.5 * o.epsilon * (1 + std::abs(cold.value_at_initial));
  for (StateId s = 0; s < m.num_states(); ++s) {
    if (!std::isfinite(cold.value[s])) {
      EXPECT_EQ(warm.value[s], cold.value[s]) << what << " s" << s;
      continue;
    }
    EXPECT_NEAR(warm.value[s], cold.value[s], tol) << what << " s" << s;
    EXPECT_LE(warm.lower_value[s], cold.value[s] + tol) << what << " s" << s;
    EXPECT_LE(cold.lower_value[s], warm.value[s] + tol) << what << " s" << s;
  }
  if (!cold.feasible) return;
  EXPECT_LE(warm.upper_bound - warm.lower_bound, o.epsilon * 1.01) << what;
  const auto ev = evaluate_policy(m, warm.policy, o.gamma, o);
  EXPECT_NEAR(ev.certainty_equivalent, warm.upper_bound, 1e-8 * (1 + std::abs(warm.upper_bound))) << what;
}

}  // namespace

TEST(Prepared, ColdSolveIdenticalToPlainSolve) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const auto m = riskplan::mdp::testing::random_mdp(seed, 40, 0, 5, 0.15);
    const PreparedMdp pm(m);
    EXPECT_EQ(&pm.model(), &m);
    for (auto mode : {DeadEndMode::Penalty, DeadEndMode::MaxProb})
      for (double g : {1.0, 0.9, 0.6, 0.3}) {
        const auto o = at(g, mode);
        expect_identical(solve(pm, o), solve(m, o), "seed " + std::to_string(seed) + " gamma " + std::to_string(g));
      }
  }
}

TEST(Prepared, WarmSweepMatchesColdSolves) {
  const std::vector<double> gammas{1.0, 0.97, 0.9, 0.8, 0.7, 0.55, 0.4, 0.25};
  for (std::uint64_t seed = 40; seed <= 70; ++seed) {
    const auto m = riskplan::mdp::testing::random_mdp(seed, 35, 0, 4, 0.1);
    const PreparedMdp pm(m);
    for (auto mode : {DeadEndMode::Penalty, DeadEndMode::MaxProb}) {
      SolveResult prev;
      bool have = false;
      for (double g : gammas) {
        SolveOptions o = at(g, mode);
        o.find_min_gamma = false;
        const SolveResult cold = solve(m, o);
        SolveResult warm = solve(pm, o, have ? &prev : nullptr);
        // A plain warm solve from the same predecessor gives the same result.
        if (have) {
          const SolveResult plain_warm = solve(m, o, &prev);
          expect_compatible(m, o, plain_warm, cold, "plain warm seed " + std::to_string(seed));
        }
        expect_compatible(m, o, warm, cold, "seed " + std::to_string(seed) + " gamma " + std::to_string(g));
        prev = std::move(warm);
        have = true;
      }
    }
  }
}

TEST(Prepared, InfeasibleAndMinGamma) {
  // Retry loop (p = 0.5, c = 1): infeasible below gamma = 0.5.
  const auto loop = make({S{false, {{{0, 0.5, 1.0}, {1, 0.5, 1.0}}}}, S{true, {}}});
  const PreparedMdp pm(loop);
  SolveOptions bisect = at(0.3);
  bisect.find_min_gamma = true;
  const auto r = solve(pm, bisect);
  EXPECT_FALSE(r.feasible);
  ASSERT_TRUE(r.min_feasible_gamma.has_value());
  EXPECT_NEAR(*r.min_feasible_gamma, 0.5, 1e-6);
  expect_identical(r, solve(loop, bisect), "retry");
  // Warm start through the threshold carries +inf along.
  SolveOptions o = at(0.6);
  o.find_min_gamma = false;
  const auto a = solve(pm, o);
  EXPECT_TRUE(a.feasible);
  o.gamma = 0.4;
  const auto b = solve(pm, o, &a);
  EXPECT_FALSE(b.feasible);
  o.gamma = 0.2;
  const auto c = solve(pm, o, &b);
  EXPECT_FALSE(c.feasible);
  EXPECT_EQ(c.value[0], std::numeric_limits<double>::infinity());
}

TEST(Prepared, WarmStartChecksApply) {
  const auto m = riskplan::mdp::testing::random_mdp(3, 30);
  const auto other = riskplan::mdp::testing::random_mdp(4, 31);
  const PreparedMdp pm(m), po(other);
  EXPECT_EQ(pm.fingerprint(), solve(m, at(1.0)).model_fingerprint);
  const SolveResult r = solve(pm, at(0.8));
  EXPECT_THROW(solve(pm, at(0.9), &r), std::invalid_argument);
  EXPECT_THROW(solve(po, at(0.5), &r), std::invalid_argument);
  EXPECT_NO_THROW(solve(pm, at(0.5), &r));
  EXPECT_NO_THROW(solve(m, at(0.5), &r));  // prepared and plain results are interchangeable
  ExplicitMdp bad = m;
  bad.probability[0] = 2.0;
  EXPECT_THROW(PreparedMdp{bad}, std::invalid_argument);
  EXPECT_THROW(PreparedMdp{ExplicitMdp{}}, std::invalid_argument);
}

TEST(Prepared, ThreadsShareOnePreparedModel) {
  const auto m = riskplan::mdp::testing::random_mdp(77, 400, 0, 5, 0.05);
  const PreparedMdp pm(m);  // per-mode data built lazily, concurrently
  const std::vector<double> gammas{1.0, 0.8, 0.6, 0.45};
  std::vector<SolveResult> a(gammas.size()), b(gammas.size());
  std::thread t1([&] {
    for (std::size_t i = 0; i < gammas.size(); ++i) a[i] = solve(pm, at(gammas[i], DeadEndMode::MaxProb));
  });
  std::thread t2([&] {
    for (std::size_t i = gammas.size(); i-- > 0;) b[i] = solve(pm, at(gammas[i], DeadEndMode::MaxProb));
  });
  t1.join();
  t2.join();
  for (std::size_t i = 0; i < gammas.size(); ++i) {
    expect_identical(a[i], b[i], "gamma " + std::to_string(gammas[i]));
    expect_identical(a[i], solve(m, at(gammas[i], DeadEndMode::MaxProb)), "plain");
  }
}

TEST(Prepared, PureSelfLoopChoiceInsideACycle) {
  // s0: "go" to s1 (cost 1) or a pure self-loop (cost 1, never proper); s1: back to s0 or the
  // goal, 1/2 each (cost 1). Optimum: always go; E[C] = 4, U = e^(2 lambda)/2 / (1 - e^(2 lambda)/2).
  const auto m = make({S{false, {{{1, 1.0, 1.0}}, {{0, 1.0, 1.0}}}}, S{false, {{{0, 0.5, 1.0}, {2, 0.5, 1.0}}}}, S{true, {}}});
  const PreparedMdp pm(m);
  for (double g : {1.0, 0.9, 0.8}) {
    const double l = -std::log(g), e = std::exp(2 * l) / 2;
    const double exact = g == 1.0 ? 4.0 : std::log(e / (1 - e)) / l;
    for (const auto& r : {solve(m, at(g)), solve(pm, at(g))}) {
      ASSERT_TRUE(r.feasible) << g;
      EXPECT_LE(r.lower_bound, exact + 1e-12) << g;
      EXPECT_GE(r.upper_bound, exact - 1e-12) << g;
      EXPECT_LE(r.upper_bound - r.lower_bound, 1.01e-9) << g;
      EXPECT_EQ(r.policy[0], 0) << g;
    }
  }
}
