// SearchOptions::deep_passes changes only the order in which ILAO* expands states: on the
// paper's 40states problem it finds the same plan and expected cost, certified, as the default.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "riskplan/ppddl/planner.hpp"

namespace {

riskplan::ppddl::PlanResult solve_40states(bool deep, double gamma) {
  const std::string d = std::string(RISKPLAN_DATA_DIR) + "/seed-ppddl/40states";
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Search;
  o.search.deep_passes = deep;
  o.search.time_limit_s = 60;
  auto p = riskplan::ppddl::Planner::from_files({d + "/SonarAUVDomain.pddl", d + "/SonarAUVProblem.pddl"}, o);
  return p.solve(gamma);
}

TEST(SearchDeepPasses, SamePlanAndCostAsDefault) {
  for (double gamma : {1.0, 0.9}) {
    const auto a = solve_40states(false, gamma), b = solve_40states(true, gamma);
    ASSERT_TRUE(a.feasible && b.feasible);
    EXPECT_EQ(a.plan, b.plan) << gamma;
    EXPECT_NEAR(a.expected_cost, b.expected_cost, 1e-9);
    EXPECT_NEAR(a.certainty_equivalent, b.certainty_equivalent, 1e-9);
    EXPECT_LE(b.lower_bound, b.upper_bound + 1e-9);
    EXPECT_NEAR(b.lower_bound, b.upper_bound, 1e-6 * b.upper_bound);
    EXPECT_LE(b.actions, 2 * a.actions);  // expanded states
  }
}

}  // namespace
