// Planner::sweep certifies most gammas from the previous gamma's policy (mdp::certify_policy)
// instead of solving them. The sweep must report what independent cold solves report: every
// gamma in exactly one candidate (or infeasible), and each candidate's certainty equivalent at
// each of its gammas equal to the optimum of a cold solve at that gamma.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "riskplan/ppddl/planner.hpp"

namespace {

using riskplan::ppddl::Planner;

std::vector<std::string> files_of(const std::string& name) {
  if (name == "tank_field")
    return {std::string(RISKPLAN_SOURCE_DIR) + "/scenarios/planning/tank_field/domain.pddl",
            std::string(RISKPLAN_SOURCE_DIR) + "/scenarios/planning/tank_field/problem.pddl"};
  const std::string d = std::string(RISKPLAN_DATA_DIR) + "/seed-ppddl/" + name;
  return {d + "/SonarAUVDomain.pddl", d + "/SonarAUVProblem.pddl"};
}

TEST(SweepShortcut, CandidatesCarryTheColdOptimumAtEveryGamma) {
  for (const char* name : {"tank_field", "10states", "20states"}) {
    const auto gammas = riskplan::ppddl::sample_gammas(40, 0.2, 1.0, 5);
    riskplan::ppddl::PlannerOptions o;
    o.method = riskplan::ppddl::SolveMethod::Explicit;
    o.threads = 2;
    auto sweeper = Planner::from_files(files_of(name), o);
    const auto s = sweeper.sweep(gammas);
    auto cold = Planner::from_files(files_of(name), o);
    std::size_t seen = s.infeasible_gammas.size();
    for (const double g : s.infeasible_gammas) EXPECT_FALSE(cold.solve(g).feasible) << name << " gamma " << g;
    for (const auto& c : s.candidates) {
      ASSERT_EQ(c.gammas.size(), c.certainty_equivalents.size());
      seen += c.gammas.size();
      for (std::size_t i = 0; i < c.gammas.size(); ++i) {
        const auto r = cold.solve(c.gammas[i]);  // no warm start, no certificate
        ASSERT_TRUE(r.feasible) << name << " gamma " << c.gammas[i];
        const double tol = 1e-6 * (1 + std::abs(r.upper_bound));
        EXPECT_NEAR(c.certainty_equivalents[i], r.certainty_equivalent, tol) << name << " gamma " << c.gammas[i];
        EXPECT_GE(c.certainty_equivalents[i], r.lower_bound - tol) << name << " gamma " << c.gammas[i];
      }
    }
    EXPECT_EQ(seen, gammas.size()) << name;
  }
}

}  // namespace
