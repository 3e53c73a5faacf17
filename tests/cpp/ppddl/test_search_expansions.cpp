// Pins the work of the heuristic search on the paper's larger problems. The search verifies its
// envelope with the explicit solver and expands the tips that the returned policy reaches; a
// change in how the solver breaks ties among equal-valued choices once made the 40states search
// wander across equivalent branches (97 -> 3946 expansions, 22 ms -> 40 s). The bounds are twice
// the counts measured when this test was written (40states: 97 at gamma 1 and 0.9; 50states: 127).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "riskplan/ppddl/planner.hpp"

namespace {

std::vector<std::string> seed(const std::string& name) {
  const std::string d = std::string(RISKPLAN_DATA_DIR) + "/seed-ppddl/" + name;
  return {d + "/SonarAUVDomain.pddl", d + "/SonarAUVProblem.pddl"};
}

struct Case {
  const char* name;
  double gamma;
  std::size_t measured_expansions;
  double expected_cost;
};

class SearchExpansions : public ::testing::TestWithParam<Case> {};

TEST_P(SearchExpansions, StayNearThePinnedCount) {
  const Case c = GetParam();
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Search;
  o.search.time_limit_s = 60;  // a regression fails here instead of hanging the suite
  auto p = riskplan::ppddl::Planner::from_files(seed(c.name), o);
  const auto r = p.solve(c.gamma);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_FALSE(r.explicit_model);
  EXPECT_NEAR(r.expected_cost, c.expected_cost, 1e-3) << c.name;
  // PlanResult::actions holds the number of expanded states for search results.
  EXPECT_LE(r.actions, 2 * c.measured_expansions) << c.name << " gamma " << c.gamma;
  EXPECT_GT(r.actions, 0u);
}

INSTANTIATE_TEST_SUITE_P(Paper, SearchExpansions,
                         ::testing::Values(Case{"40states", 1.0, 97, 68.5556}, Case{"40states", 0.9, 97, 68.5556},
                                           Case{"50states", 1.0, 127, 89.6667}));

}  // namespace
