// Warm-started solve() for descending gamma sweeps: same values and bracket as a cold solve,
// and rejection of warm starts that would be unsound.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "helpers.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;
using riskplan::mdp::testing::make;
using riskplan::mdp::testing::S;

namespace {

SolveOptions at(double g, double penalty = 40) {
  SolveOptions o;
  o.gamma = g;
  o.dead_end_penalty = penalty;
  return o;
}

// Compares a warm and a cold result of the same options: feasibility, values and bracket within
// epsilon, and the warm policy's exact value at the initial state equals its reported upper bound.
void expect_same(const ExplicitMdp& m, const SolveOptions& o, const SolveResult& warm, const SolveResult& cold,
                 const std::string& what) {
  ASSERT_EQ(warm.feasible, cold.feasible) << what;
  const double tol = 2.5 * o.epsilon * (1 + std::abs(cold.value_at_initial));
  for (StateId s = 0; s < m.num_states(); ++s) {
    if (!std::isfinite(cold.value[s])) {
      EXPECT_EQ(warm.value[s], cold.value[s]) << what << " s" << s;
      continue;
    }
    EXPECT_NEAR(warm.value[s], cold.value[s], tol) << what << " s" << s;
    // The warm bracket is sound against the cold one (both contain the optimum).
    EXPECT_LE(warm.lower_value[s], cold.value[s] + tol) << what << " s" << s;
    EXPECT_LE(cold.lower_value[s], warm.value[s] + tol) << what << " s" << s;
    EXPECT_LE(warm.value[s] - warm.lower_value[s], o.epsilon * 1.01 + 1e-12 * std::abs(warm.value[s]))
        << what << " s" << s;
  }
  if (!cold.feasible) return;
  EXPECT_LE(warm.upper_bound - warm.lower_bound, o.epsilon * 1.01) << what;
  const auto ev = evaluate_policy(m, warm.policy, o.gamma, o);
  EXPECT_NEAR(ev.certainty_equivalent, warm.upper_bound, 1e-8 * (1 + std::abs(warm.upper_bound))) << what;
  EXPECT_NEAR(warm.certainty_equivalent, cold.certainty_equivalent, 1e-7 * (1 + std::abs(cold.upper_bound))) << what;
}

void sweep_and_compare(const ExplicitMdp& m, const std::vector<double>& gammas, double penalty, const std::string& name,
                       DeadEndMode mode = DeadEndMode::Penalty) {
  SolveResult prev;
  bool have = false;
  for (double g : gammas) {
    SolveOptions o = at(g, penalty);
    o.dead_ends = mode;
    o.find_min_gamma = false;
    const SolveResult cold = solve(m, o);
    SolveResult warm = have ? solve(m, o, &prev) : solve(m, o, nullptr);
    expect_same(m, o, warm, cold, name + " gamma " + std::to_string(g));
    EXPECT_EQ(warm.solved_gamma, g);
    prev = std::move(warm);
    have = true;
  }
}

}  // namespace

TEST(WarmStart, MatchesColdSolveOnRandomModels) {
  const std::vector<double> gammas{1.0, 0.97, 0.9, 0.8, 0.7, 0.55, 0.4};
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    const auto m = riskplan::mdp::testing::random_mdp(seed, 30);
    sweep_and_compare(m, gammas, 40, "seed " + std::to_string(seed));
  }
}

TEST(WarmStart, MatchesColdSolveInMaxProbMode) {
  const std::vector<double> gammas{1.0, 0.9, 0.75, 0.6};
  for (std::uint64_t seed = 30; seed <= 40; ++seed) {
    const auto m = riskplan::mdp::testing::random_mdp(seed, 30, 0, 5, 0.2);
    sweep_and_compare(m, gammas, 40, "maxprob seed " + std::to_string(seed), DeadEndMode::MaxProb);
  }
}

TEST(WarmStart, HandModels) {
  // Two routes (safe cost 3; risky cost 0 or 4): the policy switches at gamma* ~ 0.5437.
  const auto routes = make({S{false, {{{1, 1.0, 3.0}}, {{1, 0.5, 0.0}, {2, 0.5, 4.0}}}}, S{true, {}}, S{true, {}}});
  sweep_and_compare(routes, {1.0, 0.8, 0.6, 0.55, 0.54, 0.5, 0.3}, 40, "routes");
  SolveResult hi = solve(routes, at(0.6));
  SolveResult lo = solve(routes, at(0.5), &hi);
  EXPECT_EQ(hi.policy[0], 1);
  EXPECT_EQ(lo.policy[0], 0);
  EXPECT_NEAR(lo.value_at_initial, 3.0, 1e-9);
  // Retry loop (p = 0.5, c = 1): infeasible below gamma = 0.5, with a sure route of cost 10.
  // Through the threshold the warm start carries +inf states along.
  const auto loop = make({S{false, {{{0, 0.5, 1.0}, {1, 0.5, 1.0}}}}, S{true, {}}});
  sweep_and_compare(loop, {1.0, 0.8, 0.6, 0.51, 0.45, 0.3}, 40, "retry");
  const auto loop_alt = make({S{false, {{{0, 0.5, 1.0}, {1, 0.5, 1.0}}, {{1, 1.0, 10.0}}}}, S{true, {}}});
  sweep_and_compare(loop_alt, {1.0, 0.7, 0.5, 0.45, 0.2}, 40, "retry with alternative");
  // Zero-cost cycle between two states (collapsed end component) with a costly exit.
  const auto zc = make({S{false, {{{1, 1.0, 0.0}}, {{2, 0.5, 1.0}, {3, 0.5, 3.0}}}},
                        S{false, {{{0, 1.0, 0.0}}, {{2, 1.0, 2.5}}}}, S{true, {}}, S{true, {}}});
  sweep_and_compare(zc, {1.0, 0.9, 0.5, 0.2}, 40, "zero-cost cycle");
  // Infeasible from the start: the result says so, and the warm solve keeps saying so.
  SolveOptions o = at(0.3);
  o.find_min_gamma = false;
  const auto r1 = solve(loop, o);
  ASSERT_FALSE(r1.feasible);
  o.gamma = 0.2;
  const auto r2 = solve(loop, o, &r1);
  EXPECT_FALSE(r2.feasible);
  EXPECT_EQ(r2.value[0], std::numeric_limits<double>::infinity());
}

TEST(WarmStart, RejectsInvalidWarmStarts) {
  const auto m = riskplan::mdp::testing::random_mdp(3, 30);
  const auto other = riskplan::mdp::testing::random_mdp(4, 31);
  const auto same_size = riskplan::mdp::testing::random_mdp(5, 30);
  const SolveResult r = solve(m, at(0.8));
  // Increasing gamma: the lower values at 0.8 are not lower bounds at 0.9.
  EXPECT_THROW(solve(m, at(0.9), &r), std::invalid_argument);
  EXPECT_NO_THROW(solve(m, at(0.8), &r));
  EXPECT_NO_THROW(solve(m, at(0.5), &r));
  // Another model (different size, or same size but different transitions).
  EXPECT_THROW(solve(other, at(0.5), &r), std::invalid_argument);
  if (same_size.num_transitions() != m.num_transitions() || same_size.target != m.target)
    EXPECT_THROW(solve(same_size, at(0.5), &r), std::invalid_argument);
  // Other dead-end options.
  EXPECT_THROW(solve(m, at(0.5, 41), &r), std::invalid_argument);
  SolveOptions mp = at(0.5);
  mp.dead_ends = DeadEndMode::MaxProb;
  EXPECT_THROW(solve(m, mp, &r), std::invalid_argument);
  // Not a result of solve().
  EXPECT_THROW(solve(m, at(0.5), &static_cast<const SolveResult&>(SolveResult{})), std::invalid_argument);
  const SolveResult pmax = max_goal_probability(m);
  EXPECT_THROW(solve(m, at(0.5), &pmax), std::invalid_argument);
  // A different initial state is fine: the values are per state.
  ExplicitMdp m2 = m;
  m2.initial = 5;
  EXPECT_NO_THROW(solve(m2, at(0.5), &r));
}

TEST(WarmStart, BracketContainsEnumeratedOptimumOnTinyModels) {
  // Tiny models (6 states, positive costs): the optimum per state is the minimum over every
  // deterministic policy of its exact value (looping policies count as dead ends at cost D = 1000,
  // far above any proper policy here). The lower values of cold and warm solves (whose lower
  // bounds may come from the policy certificate) must not exceed it, the upper values must not
  // fall below it.
  for (std::uint64_t seed = 100; seed < 160; ++seed) {
    const auto m = riskplan::mdp::testing::random_mdp(seed, 6, 1, 4, 0.0);
    std::vector<std::size_t> nc(m.num_states());
    std::size_t total = 1;
    for (StateId s = 0; s < m.num_states(); ++s) {
      nc[s] = std::max<std::size_t>(1, m.num_choices(s));
      total *= nc[s];
    }
    SolveResult prev;
    bool have = false;
    for (double g : {1.0, 0.9, 0.75, 0.6}) {
      SolveOptions o = at(g, 1000);
      o.find_min_gamma = false;
      std::vector<double> best(m.num_states(), std::numeric_limits<double>::infinity());
      for (std::size_t code = 0; code < total; ++code) {
        Policy pol(m.num_states(), -1);
        std::size_t c = code;
        for (StateId s = 0; s < m.num_states(); ++s) {
          if (m.num_choices(s) > 0) pol[s] = static_cast<std::int32_t>(c % nc[s]);
          c /= nc[s];
        }
        for (StateId s = 0; s < m.num_states(); ++s) {
          ExplicitMdp ms = m;
          ms.initial = s;
          best[s] = std::min(best[s], evaluate_policy(ms, pol, g, o).certainty_equivalent);
        }
      }
      const SolveResult cold = solve(m, o);
      const SolveResult warm = have ? solve(m, o, &prev) : cold;
      for (const SolveResult* r : {&cold, &warm})
        for (StateId s = 0; s < m.num_states(); ++s) {
          if (!std::isfinite(best[s])) continue;
          EXPECT_LE(r->lower_value[s], best[s] + 1e-11 * (1 + best[s])) << seed << " g" << g << " s" << s;
          EXPECT_GE(r->value[s], best[s] - 1e-11 * (1 + best[s])) << seed << " g" << g << " s" << s;
        }
      prev = warm;
      have = true;
    }
  }
}
