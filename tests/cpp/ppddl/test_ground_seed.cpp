// Grounding of the paper's seed problems and of IPPC problems with known exact values.

#include <gtest/gtest.h>

#include <cmath>

#include "test_ground_util.hpp"

namespace riskplan::ppddl {
namespace {

using testing::count_states;
using testing::explore;
using testing::ground_files;
using testing::max_goal_probability;
using testing::min_expected_cost;
using testing::seed;

GroundOptions no_relevance() {
  GroundOptions o;
  o.relevance_analysis = false;
  return o;
}

TEST(GroundSeed, SixWaypointStateCounts) {
  auto with = seed("6states");
  EXPECT_EQ(count_states(*with), 72u);
  EXPECT_EQ(with->stats().relevant_atoms, 10u);  // 6 positions, 2 inspections, 2 sonars
  EXPECT_TRUE(with->stats().unit_costs);
  auto without = seed("6states", no_relevance());
  EXPECT_EQ(count_states(*without), 73728u);
  EXPECT_EQ(without->stats().relevant_atoms, 20u);
}

TEST(GroundSeed, TwentyWaypointStateCount) {
  auto m = seed("20states");
  EXPECT_EQ(count_states(*m), 6144u);
}

TEST(GroundSeed, ActionLabelsAndCaseFolding) {
  auto m = seed("6states");
  auto s0 = m->initial_state();
  bool found = false;
  for (std::size_t a = 0; a < m->num_actions(s0); ++a)
    found |= m->action_label(s0, a) == "(waypoint-following auv initialpoint oilleakagepoint ssssonar1 ssssonar0)";
  EXPECT_TRUE(found);
  auto atoms = m->true_atoms(s0);
  ASSERT_EQ(atoms.size(), 1u);
  EXPECT_EQ(atoms[0], "(at auv initialpoint)");
  auto constants = m->constant_true_atoms();
  EXPECT_NE(std::find(constants.begin(), constants.end(), "(objectavoidancefailure0 initialpoint oilleakagepoint)"),
            constants.end());
}

TEST(GroundSeed, RelevanceKeepsOptimalValues) {
  for (const char* size : {"3states", "4states", "5states", "6states"}) {
    SCOPED_TRACE(size);
    auto a = seed(size);
    auto b = seed(size, no_relevance());
    auto ea = explore(*a), eb = explore(*b);
    EXPECT_LE(ea.size(), eb.size());
    EXPECT_NEAR(max_goal_probability(ea)[0], max_goal_probability(eb)[0], 1e-9);
    EXPECT_NEAR(max_goal_probability(ea)[0], 1.0, 1e-9);  // all seed problems are solvable
    double ca = min_expected_cost(ea)[0], cb = min_expected_cost(eb)[0];
    EXPECT_TRUE(std::isfinite(ca));
    EXPECT_NEAR(ca, cb, 1e-7);
  }
}

TEST(GroundSeed, TimeLimitStopsGrounding) {
  GroundOptions o;
  o.time_limit_s = 1e-9;  // over before the first check
  try {
    seed("50states", o);
    FAIL() << "expected GroundingBudgetExceeded";
  } catch (const GroundingBudgetExceeded& e) {
    EXPECT_EQ(e.limit_s, 1e-9);
    EXPECT_NE(std::string(e.what()).find("time limit"), std::string::npos) << e.what();
  }
  o.time_limit_s = 600;  // a budget that is not used up changes nothing
  auto m = seed("20states", o);
  EXPECT_EQ(count_states(*m), count_states(*seed("20states")));
  o.time_limit_s = -1;
  EXPECT_THROW(seed("6states", o), std::invalid_argument);
}

TEST(GroundSeed, FifteenWaypointProblemIsRejected) {
  // objects used but never declared: must be rejected with a message naming the object
  try {
    seed("15states");
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("point"), std::string::npos) << e.what();
  }
}

struct IppcCase {
  const char* domain;  // empty when the problem file holds the domain
  const char* problem;
  double max_prob;
  double min_cost;  // NaN when not finite
  bool unit;
};

TEST(GroundIppc, ExactValues) {
  const double nan = std::nan("");
  const IppcCase cases[] = {
      {"", "ippc/ippc2008-triangle-tireworld/p01.pddl", 1, 25.0 / 4, true},
      {"", "ippc/ippc2008-triangle-tireworld/p02.pddl", 1, 759.0 / 64, true},
      {"", "ippc/ippc2008-blocksworld/p01.pddl", 1, 287.0 / 18, true},
      {"", "ippc/ippc2006-elevators/p01.pddl", 1, 13, true},
      {"ippc/ippc2006-tireworld/domain.pddl", "ippc/ippc2006-tireworld/p01.pddl", 729.0 / 3125, nan, true},
      {"ippc/ippc2006-tireworld/domain.pddl", "ippc/ippc2006-tireworld/p03.pddl", 1, 19.0 / 5, true},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.problem);
    std::vector<std::string> files;
    if (*c.domain) files.push_back(c.domain);
    files.push_back(c.problem);
    for (bool relevance : {true, false}) {
      GroundOptions o;
      o.costs = CostModel::Unit;
      o.relevance_analysis = relevance;
      auto m = ground_files(files, o);
      auto ex = explore(*m);
      EXPECT_NEAR(max_goal_probability(ex)[0], c.max_prob, 1e-9);
      double v = min_expected_cost(ex)[0];
      if (std::isnan(c.min_cost)) {
        EXPECT_TRUE(std::isinf(v));
      } else {
        EXPECT_NEAR(v, c.min_cost, 1e-7);
      }
    }
  }
}

}  // namespace
}  // namespace riskplan::ppddl
