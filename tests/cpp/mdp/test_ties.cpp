// Tie-breaking of the returned policy: choices with equal Q values (up to rounding) give the
// lowest-indexed one, whatever the arithmetic that produced each Q. The heuristic search relies
// on it: it verifies its envelope with solve() and expands the tips the returned policy reaches,
// so a policy that flips between tied branches on rounding noise makes it wander (see the pinned
// expansion counts in tests/cpp/mdp/test_search_expansions.cpp).
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "riskplan/mdp/solve.hpp"

namespace {

using riskplan::mdp::ExplicitMdp;
using riskplan::mdp::SolveOptions;
using riskplan::mdp::testing::make;
using riskplan::mdp::testing::S;

/// s0 (in a cycle with s1, so it is solved as a block) has three choices in the given order:
///   retry:  cost 1, reaches the goal with probability q, else stays (Q = 1/q);
///   direct: cost 1/q straight to the goal (Q = 1/q, computed differently: a tie up to rounding);
///   detour: cost 10 to s1, which returns to s0 at cost 1 (never optimal).
ExplicitMdp tied(double q, bool retry_first) {
  const std::vector<riskplan::mdp::Outcome> retry{{2, q, 1.0}, {0, 1.0 - q, 1.0}}, direct{{2, 1.0, 1.0 / q}},
      detour{{1, 1.0, 10.0}};
  S s0;
  s0.choices = retry_first ? std::vector<std::vector<riskplan::mdp::Outcome>>{retry, direct, detour}
                           : std::vector<std::vector<riskplan::mdp::Outcome>>{direct, retry, detour};
  return make({s0, S{false, {{{0, 1.0, 1.0}}}}, S{true, {}}});
}

TEST(Ties, TiedChoicesGiveTheLowestIndexInABlock) {
  for (const double q : {0.3, 0.7, 0.1, 0.9, 0.37, 0.61}) {
    for (const bool retry_first : {true, false}) {
      const auto m = tied(q, retry_first);
      const SolveOptions o;  // gamma = 1: both choices cost 1/q in expectation
      const auto r = riskplan::mdp::solve(m, o);
      ASSERT_TRUE(r.feasible);
      EXPECT_NEAR(r.value[0], 1.0 / q, 1e-9);
      EXPECT_EQ(r.policy[0], 0) << "q " << q << (retry_first ? " retry first" : " direct first");
      // Prepared and warm-started solves break the tie the same way.
      const riskplan::mdp::PreparedMdp pm(m);
      EXPECT_EQ(riskplan::mdp::solve(pm, o).policy[0], 0);
      EXPECT_EQ(riskplan::mdp::solve(m, o, &r).policy[0], 0);
    }
  }
}

}  // namespace
