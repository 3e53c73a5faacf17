// SearchOptions::deep_passes changes only the order in which ILAO* expands states: on the
// paper's 40states problem it finds the same plan and expected cost, certified, as the default.
#include <gtest/gtest.h>

#include "ppddl_fixture.hpp"

namespace {

using namespace riskplan::mdp;
using riskplan::mdp::testing::ground_seed;
using riskplan::mdp::testing::nominal_plan;
using riskplan::mdp::testing::search_lmcut;

SearchResult search_40states(bool deep, double gamma) {
  auto model = ground_seed("40states");
  SolveOptions opt;
  opt.gamma = gamma;
  SearchOptions so;
  so.deep_passes = deep;
  so.time_limit_s = 60;  // a regression fails here instead of hanging the suite
  return search_lmcut(*model, opt, so);
}

TEST(SearchDeepPasses, SamePlanAndCostAsDefault) {
  for (double gamma : {1.0, 0.9}) {
    const auto a = search_40states(false, gamma), b = search_40states(true, gamma);
    ASSERT_TRUE(a.feasible && b.feasible);
    EXPECT_EQ(b.status, SearchStatus::Solved);
    EXPECT_EQ(nominal_plan(a), nominal_plan(b)) << gamma;
    EXPECT_FALSE(nominal_plan(b).empty());
    EXPECT_NEAR(a.expected_cost, b.expected_cost, 1e-9);
    EXPECT_NEAR(a.certainty_equivalent, b.certainty_equivalent, 1e-9);
    EXPECT_LE(b.lower_bound, b.upper_bound + 1e-9);
    EXPECT_NEAR(b.lower_bound, b.upper_bound, 1e-6 * b.upper_bound);
    EXPECT_LE(b.states_expanded, 2 * a.states_expanded);
  }
}

}  // namespace
