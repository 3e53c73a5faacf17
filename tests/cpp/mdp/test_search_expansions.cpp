// Pins the work of the heuristic search on the paper's larger problems. The search verifies its
// envelope with the explicit solver and expands the tips that the returned policy reaches; a
// change in how the solver breaks ties among equal-valued choices once made the 40states search
// wander across equivalent branches (97 -> 3946 expansions, 22 ms -> 40 s). The bounds are twice
// the counts measured when this test was written (40states: 97 at gamma 1 and 0.9; 50states: 127).
#include <gtest/gtest.h>

#include "ppddl_fixture.hpp"

namespace {

using namespace riskplan::mdp;

struct Case {
  const char* name;
  double gamma;
  std::size_t measured_expansions;
  double expected_cost;
};

class SearchExpansions : public ::testing::TestWithParam<Case> {};

TEST_P(SearchExpansions, StayNearThePinnedCount) {
  const Case c = GetParam();
  auto model = riskplan::mdp::testing::ground_seed(c.name);
  SolveOptions opt;
  opt.gamma = c.gamma;
  SearchOptions so;
  so.time_limit_s = 60;  // a regression fails here instead of hanging the suite
  const SearchResult r = riskplan::mdp::testing::search_lmcut(*model, opt, so);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_EQ(r.status, SearchStatus::Solved);
  EXPECT_NEAR(r.expected_cost, c.expected_cost, 1e-3) << c.name;
  EXPECT_LE(r.states_expanded, 2 * c.measured_expansions) << c.name << " gamma " << c.gamma;
  EXPECT_GT(r.states_expanded, 0u);
}

INSTANTIATE_TEST_SUITE_P(Paper, SearchExpansions,
                         ::testing::Values(Case{"40states", 1.0, 97, 68.5556}, Case{"40states", 0.9, 97, 68.5556},
                                           Case{"50states", 1.0, 127, 89.6667}));

}  // namespace
