// Large strongly connected components (more states than the sparse-LU limit of the block solver):
// policy iteration with BiCGSTAB evaluations and checked certificates, self-loops solved exactly
// in the sweeps. The bracket must contain the optimum computed independently here (long
// Gauss-Seidel value iteration from below, and the exact value of its greedy policy from above).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "helpers.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;

namespace {

/// A ring of n states (one SCC) and a goal: "walk" (cost 1) moves forward w.p. 0.8 and back
/// otherwise, except every 40th state where it reaches the goal w.p. 0.5; "step" (cost 1.5)
/// moves forward surely; "tower" (cost 1) jumps two ahead w.p. 0.1 and stays otherwise (its
/// transformed self-loop mass 0.9/gamma reaches 1 at gamma = 0.9).
ExplicitMdp ring(std::size_t n) {
  ExplicitMdp m;
  const auto goal = static_cast<StateId>(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.add_state(false);
    const auto next = static_cast<StateId>((i + 1) % n), prev = static_cast<StateId>((i + n - 1) % n);
    if (i % 40 == 0) m.add_choice({{goal, 0.5, 1.0}, {next, 0.5, 1.0}});
    else m.add_choice({{next, 0.8, 1.0}, {prev, 0.2, 1.0}});
    m.add_choice({{next, 1.0, 1.5}});
    m.add_choice({{static_cast<StateId>((i + 2) % n), 0.1, 1.0}, {static_cast<StateId>(i), 0.9, 1.0}});
  }
  m.add_state(true);
  m.initial = 7;
  m.validate();
  return m;
}

/// Reference optimum bracket [lo, hi] at the initial state (certainty equivalents).
std::pair<double, double> reference(const ExplicitMdp& m, double gamma) {
  const std::size_t n = m.num_states();
  const double lambda = gamma < 1 ? -std::log(gamma) : 0.0;
  // Gauss-Seidel from below: expected cost from 0, resp. utility U = e^(lambda C) from 1.
  std::vector<double> v(n, gamma < 1 ? 1.0 : 0.0);
  Policy pol(n, -1);
  for (int sweep = 0; sweep < 200000; ++sweep) {
    double change = 0;
    for (std::size_t s = n; s-- > 0;) {
      if (m.is_goal(static_cast<StateId>(s))) continue;
      double best = INFINITY;
      for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
        double q = 0;
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
          q += gamma < 1 ? m.probability[t] * std::exp(lambda * m.cost[t]) * v[m.target[t]]
                         : m.probability[t] * (m.cost[t] + v[m.target[t]]);
        if (q < best) {
          best = q;
          pol[s] = static_cast<std::int32_t>(k - m.state_begin[s]);
        }
      }
      change = std::max(change, std::abs(best - v[s]) / std::max(1.0, std::abs(best)));
      v[s] = best;
    }
    if (change < 1e-16) break;
  }
  SolveOptions o;
  const double lo = gamma < 1 ? std::log(v[m.initial]) / lambda : v[m.initial];
  const double hi = evaluate_policy(m, pol, gamma, o).certainty_equivalent;
  return {lo, hi};
}

}  // namespace

TEST(LargeScc, BracketContainsIndependentOptimum) {
  const auto m = ring(2400);
  const PreparedMdp pm(m);
  SolveResult prev;
  bool have = false;
  for (double g : {1.0, 0.998, 0.995}) {
    SolveOptions o;
    o.gamma = g;
    o.epsilon = 1e-6;  // 1e-9 in CE units at gamma near 1 is below the rounding of the log-space check
    o.find_min_gamma = false;
    const auto [ref_lo, ref_hi] = reference(m, g);
    ASSERT_LE(ref_lo, ref_hi + 1e-9);
    ASSERT_LE(ref_hi - ref_lo, 1e-8) << g;
    const SolveResult cold = solve(m, o), prepared = solve(pm, o), warm = solve(pm, o, have ? &prev : nullptr);
    for (const SolveResult* r : {&cold, &prepared, &warm}) {
      ASSERT_TRUE(r->feasible) << g;
      EXPECT_LE(r->lower_bound, ref_hi + 1e-10 * ref_hi) << "gamma " << g;
      EXPECT_GE(r->upper_bound, ref_lo - 1e-10 * ref_lo) << "gamma " << g;
      EXPECT_LE(r->upper_bound - r->lower_bound, 1.01e-6) << g;
      EXPECT_TRUE(r->message.empty()) << r->message;
      EXPECT_NEAR(evaluate_policy(m, r->policy, g, o).certainty_equivalent, r->upper_bound, 1e-8 * ref_hi) << g;
    }
    prev = warm;
    have = true;
  }
}
