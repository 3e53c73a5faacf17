// The planning front end: solve and sweep on the shipped tank-field problem and the paper's
// problems, against values derived by hand (see tests/py/test_planning.py for the derivation).
#include <gtest/gtest.h>

#include <chrono>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/ppddl/planner.hpp"

namespace {

using riskplan::ppddl::Planner;
using riskplan::ppddl::sample_gammas;

const std::string kSource = RISKPLAN_SOURCE_DIR;
const std::string kData = RISKPLAN_DATA_DIR;

std::vector<std::string> tank_field() {
  return {kSource + "/scenarios/planning/tank_field/domain.pddl", kSource + "/scenarios/planning/tank_field/problem.pddl"};
}

std::vector<std::string> seed(const std::string& name) {
  return {kData + "/seed-ppddl/" + name + "/SonarAUVDomain.pddl", kData + "/seed-ppddl/" + name + "/SonarAUVProblem.pddl"};
}

bool uses(const std::vector<std::string>& plan, const std::string& waypoint) {
  return std::any_of(plan.begin(), plan.end(), [&](const std::string& a) { return a.find(waypoint) != std::string::npos; });
}

// Certainty equivalent of one edge of duration t with probability p of a recovery delay d.
double edge_ce(double t, double p, double d, double lambda) {
  return t + std::log1p(p * std::expm1(lambda * d)) / lambda;
}

TEST(SampleGammas, DeterministicInRangeAndUniform) {
  const auto a = sample_gammas(10000, 0.4, 1.0, 42);
  const auto b = sample_gammas(10000, 0.4, 1.0, 42);
  const auto c = sample_gammas(10000, 0.4, 1.0, 43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (double g : a) {
    EXPECT_GE(g, 0.4);
    EXPECT_LT(g, 1.0);
  }
  const double mean = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  EXPECT_NEAR(mean, 0.7, 0.01);  // uniform on [0.4, 1): mean 0.7, sd of the mean ~0.0017
  EXPECT_THROW(sample_gammas(3, 0.0, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(sample_gammas(3, 0.5, 1.2, 1), std::invalid_argument);
}

TEST(Planner, TankFieldRiskNeutralOptimum) {
  auto p = Planner::from_files(tank_field());
  const auto r = p.solve(1.0);
  ASSERT_TRUE(r.feasible);
  EXPECT_FALSE(r.explicit_model);  // Auto: one gamma is searched
  EXPECT_LE(r.lower_bound, 53.0 / 6.0 + 1e-9);
  EXPECT_GE(r.upper_bound, 53.0 / 6.0 - 1e-9);
  EXPECT_NEAR(r.expected_cost, 53.0 / 6.0, 1e-7);
  EXPECT_NEAR(r.goal_probability, 1.0, 1e-12);
  EXPECT_TRUE(uses(r.plan, "quad-passage"));
  ASSERT_EQ(r.plan.size(), 5u);  // move, inspect, move, move, inspect along the nominal outcome
  EXPECT_EQ(r.plan.front(), "(move-start-to-large-tank bluerov2)");
}

TEST(Planner, TankFieldSweepSwitchesRoutesWhereCertaintyEquivalentsCross) {
  auto p = Planner::from_files(tank_field());
  // Closed-form switch points of the transit routes (A: passage, B: around, C: long safe loop).
  auto ce = [](char route, double l) {
    if (route == 'A') return 2 * edge_ce(1.0, 0.15, 5.0, l);
    if (route == 'B') return 2 * edge_ce(1.8, 0.05, 5.0, l);
    return 5.6;
  };
  auto crossing = [&](char x, char y) {  // bisection on lambda
    double lo = 1e-6, hi = 1.0;  // gamma in [0.37, 1): one crossing each
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      ((ce(x, mid) - ce(y, mid) < 0) == (ce(x, lo) - ce(y, lo) < 0) ? lo : hi) = mid;
    }
    return std::exp(-0.5 * (lo + hi));
  };
  const double g_ab = crossing('A', 'B'), g_bc = crossing('B', 'C');
  const std::vector<double> gammas{0.99, g_ab + 1e-4, g_ab - 1e-4, 0.6, g_bc + 1e-4, g_bc - 1e-4, 0.4};
  const auto s = p.sweep(gammas);
  ASSERT_EQ(s.candidates.size(), 3u);
  std::map<char, const riskplan::ppddl::CandidatePlan*> by_route;
  for (const auto& c : s.candidates)
    by_route[uses(c.plan, "quad-passage") ? 'A' : uses(c.plan, "quad-around") ? 'B' : 'C'] = &c;
  ASSERT_EQ(by_route.size(), 3u);
  EXPECT_EQ(by_route['A']->id, "P1");
  EXPECT_EQ(by_route['B']->id, "P2");
  EXPECT_EQ(by_route['C']->id, "P3");
  EXPECT_EQ(by_route['A']->gammas, (std::vector<double>{g_ab + 1e-4, 0.99}));
  EXPECT_EQ(by_route['B']->gammas, (std::vector<double>{g_bc + 1e-4, 0.6, g_ab - 1e-4}));
  EXPECT_EQ(by_route['C']->gammas, (std::vector<double>{0.4, g_bc - 1e-4}));
  EXPECT_NEAR(by_route['C']->expected_cost, 2.0 + 2 * 1.5 / 0.9 + 5.6, 1e-7);
  EXPECT_NEAR(by_route['C']->cost_variance, 2 * 2.25 * 0.1 / 0.81, 1e-7);
  // Each candidate holds its own policy's chain (after the sort by expected cost): evaluated
  // again it gives the candidate's figures at every one of its gammas.
  for (const auto& c : s.candidates) {
    ASSERT_EQ(c.policy_states, c.chain.num_states()) << c.id;
    riskplan::mdp::Policy pol(c.chain.num_states(), -1);
    for (riskplan::mdp::StateId i = 0; i < c.chain.num_states(); ++i)
      if (c.chain.num_choices(i) > 0) pol[i] = 0;
    const auto ev = riskplan::mdp::evaluate_policy(c.chain, pol, 1.0, p.options().solve);
    EXPECT_NEAR(ev.expected_cost, c.expected_cost, 1e-9) << c.id;
    for (std::size_t i = 0; i < c.gammas.size(); ++i)
      EXPECT_NEAR(riskplan::mdp::evaluate_policy(c.chain, pol, c.gammas[i], p.options().solve).certainty_equivalent,
                  c.certainty_equivalents[i], 1e-7) << c.id;
  }
}

TEST(Planner, InfeasibleGammaReportsSmallestFeasible) {
  auto p = Planner::from_files(tank_field());
  const auto r = p.solve(0.1);
  EXPECT_FALSE(r.feasible);
  ASSERT_TRUE(r.min_feasible_gamma.has_value());
  EXPECT_NEAR(*r.min_feasible_gamma, std::pow(10.0, -2.0 / 3.0), 1e-5);  // 0.1 e^{1.5 lambda} = 1
  const auto s = p.sweep({0.1, 0.15, 0.5});
  EXPECT_EQ(s.infeasible_gammas, (std::vector<double>{0.1, 0.15}));
}

// The paper's planner's plan lengths (tank-field README); ours may not be longer.
class SeedProblems : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(SeedProblems, SolvedWithGoalProbabilityOneAndNoLongerPlan) {
  const auto [name, paper_length] = GetParam();
  auto p = Planner::from_files(seed(name));
  const auto r = p.solve(1.0);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_NEAR(r.goal_probability, 1.0, 1e-9) << name;
  EXPECT_LE(static_cast<int>(r.plan.size()), paper_length) << name;
  EXPECT_GT(r.plan.size(), 0u);
  EXPECT_LE(r.lower_bound, r.upper_bound + 1e-9);
  const auto averse = p.solve(0.5);
  ASSERT_TRUE(averse.feasible) << averse.message;
  EXPECT_GE(averse.certainty_equivalent, r.expected_cost - 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Paper, SeedProblems,
                         ::testing::Values(std::make_pair("3states", 5), std::make_pair("4states", 5),
                                           std::make_pair("5states", 6), std::make_pair("6states", 17),
                                           std::make_pair("10states", 13), std::make_pair("20states", 17),
                                           std::make_pair("40states", 66), std::make_pair("50states", 86)));

TEST(Planner, ExplicitAndSearchAgree) {
  for (const char* name : {"6states", "10states"}) {
    riskplan::ppddl::PlannerOptions o;
    o.method = riskplan::ppddl::SolveMethod::Explicit;
    auto ex = Planner::from_files(seed(name), o);
    o.method = riskplan::ppddl::SolveMethod::Search;
    auto se = Planner::from_files(seed(name), o);
    for (double g : {1.0, 0.7}) {
      const auto a = ex.solve(g), b = se.solve(g);
      EXPECT_TRUE(a.explicit_model);
      EXPECT_FALSE(b.explicit_model);
      EXPECT_NEAR(a.certainty_equivalent, b.certainty_equivalent, 1e-5) << name << " gamma " << g;
      EXPECT_EQ(a.plan.size(), b.plan.size()) << name;
    }
  }
}

}  // namespace

namespace {

TEST(Planner, SweepDoesNotDependOnThreadCount) {
  const auto gammas = sample_gammas(40, 0.4, 1.0, 11);
  std::vector<std::vector<std::string>> plans[2];
  std::vector<std::vector<double>> gs[2];
  for (int k = 0; k < 2; ++k) {
    riskplan::ppddl::PlannerOptions o;
    o.threads = k == 0 ? 1 : 3;
    auto p = Planner::from_files(tank_field(), o);
    const auto s = p.sweep(gammas);
    for (const auto& c : s.candidates) {
      plans[k].push_back(c.plan);
      gs[k].push_back(c.gammas);
    }
  }
  EXPECT_EQ(plans[0], plans[1]);
  EXPECT_EQ(gs[0], gs[1]);
  EXPECT_GE(plans[0].size(), 2u);
}

}  // namespace

namespace {

// The 20-waypoint problem has many optimal policies that differ only in the order of equivalent
// visits. A sweep must not report them as distinct plans: every gamma goes to the first
// candidate that is optimal there, and each candidate's recorded certainty equivalent is its own
// exact value, within tolerance of the optimum at that gamma.
TEST(Planner, TieBrokenPoliciesAreOneCandidate) {
  auto p = Planner::from_files(seed("20states"));
  const auto gammas = sample_gammas(12, 0.4, 1.0, 3);
  const auto s = p.sweep(gammas);
  ASSERT_EQ(s.candidates.size(), 1u);
  const auto& c = s.candidates[0];
  ASSERT_EQ(c.gammas.size(), gammas.size());
  for (std::size_t i = 0; i < c.gammas.size(); ++i) {
    const auto r = p.solve(c.gammas[i]);
    EXPECT_LE(c.certainty_equivalents[i], r.upper_bound + 1e-8 * std::max(1.0, r.upper_bound));
    EXPECT_GE(c.certainty_equivalents[i], r.lower_bound - 1e-8 * std::max(1.0, r.upper_bound));
  }
}

}  // namespace

namespace {

// Without a time budget the envelope verification is still capped in sweeps (raised as needed):
// on ippc2006 blocksworld p02 at gamma = 0.9 an uncapped first verification converged for
// minutes; capped, the policy's tips get expanded and the search certifies the optimum at once.
TEST(Planner, SearchCertifiesSlowlyConvergingEnvelopes) {
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Search;
  auto p = Planner::from_files({kData + "/ippc/ippc2006-blocksworld/domain.pddl", kData + "/ippc/ippc2006-blocksworld/p02.pddl"}, o);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = p.solve(0.9);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.goal_probability, 1.0);
  EXPECT_NEAR(r.certainty_equivalent, 16.7006704135, 1e-6);  // the same as before landmark inheritance
  EXPECT_NEAR(r.lower_bound, r.upper_bound, 1e-6 * r.upper_bound);
}

// A search with a wall-clock budget stops with SearchBudgetExceeded, carrying a sound lower
// bound, instead of running on (ippc2006 blocksworld p07 does not finish in seconds).
TEST(Planner, SearchBudgetStopsWithALowerBound) {
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Search;
  // Ground without a budget and give the search its 0.2 s afterwards, so that the grounding's own
  // speed (slower under the sanitizers) cannot use up the budget.
  auto p = Planner::from_files({kData + "/ippc/ippc2006-blocksworld/domain.pddl", kData + "/ippc/ippc2006-blocksworld/p07.pddl"}, o);
  o.search.time_limit_s = 0.2;
  p.set_search_options(o.search);
  try {
    (void)p.solve(1.0);
    FAIL() << "expected SearchBudgetExceeded";
  } catch (const riskplan::mdp::SearchBudgetExceeded& e) {
    EXPECT_EQ(e.limit_s, 0.2);
    EXPECT_GT(e.states_expanded, 0u);
    EXPECT_GT(e.lower_bound, 0.0);
    EXPECT_EQ(e.stopped_by, riskplan::mdp::StopReason::TimeLimit);
  }
  // The search budget bounds grounding too (where the planner may search), not explicit solving.
  o.search.time_limit_s = 1e-9;
  const std::vector<std::string> p50{kData + "/seed-ppddl/50states/SonarAUVDomain.pddl",
                                     kData + "/seed-ppddl/50states/SonarAUVProblem.pddl"};
  EXPECT_THROW(Planner::from_files(p50, o), riskplan::ppddl::GroundingBudgetExceeded);
  o.method = riskplan::ppddl::SolveMethod::Explicit;
  EXPECT_NO_THROW(Planner::from_files(p50, o));
  o.method = riskplan::ppddl::SolveMethod::Search;
  // Unlimited again: a small problem solves on the same planner type.
  o.search.time_limit_s = 0;
  auto q = Planner::from_files({kData + "/ippc/ippc2006-blocksworld/domain.pddl", kData + "/ippc/ippc2006-blocksworld/p01.pddl"}, o);
  EXPECT_TRUE(q.solve(1.0).feasible);
}

}  // namespace

// The planner builds its explicit model without labels (a heap string per choice) and adds them
// only when the model is asked for: explicit plans still carry the ground model's action names,
// and the labelled model agrees with them choice by choice.
TEST(Planner, ExplicitPlansAreLabelledWithoutALabelledModel) {
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Explicit;
  auto p = Planner::from_files(tank_field(), o);
  const auto r = p.solve(1.0);
  ASSERT_TRUE(r.feasible);
  ASSERT_TRUE(r.explicit_model);
  ASSERT_EQ(r.plan.size(), 5u);
  EXPECT_EQ(r.plan.front(), "(move-start-to-large-tank bluerov2)");
  const auto* m = p.explicit_mdp();
  ASSERT_NE(m, nullptr);
  ASSERT_EQ(m->choice_labels.size(), m->num_choices());
  ASSERT_EQ(m->state_labels.size(), m->num_states());
  for (riskplan::mdp::StateId i = 0; i < r.chain.num_states(); ++i) {
    if (r.chain.num_choices(i) == 0) continue;
    const auto s = r.chain_states[i];
    const std::string& label = r.chain.choice_labels[r.chain.state_begin[i]];
    bool found = false;  // the chain's choice is one of the state's labelled choices
    for (auto k = m->state_begin[s]; k < m->state_begin[s + 1]; ++k) found |= m->choice_labels[k] == label;
    EXPECT_TRUE(found) << label;
    EXPECT_FALSE(label.empty());
  }
  // Solving again on the now labelled model gives the same plan.
  EXPECT_EQ(p.solve(1.0).plan, r.plan);
}

// A sweep by search starts each gamma from the lower bounds of the searches at larger gammas
// (SearchOptions::lower_floor). Every gamma's bracket must still hold the optimum a fresh search
// finds alone (a bound taken from a smaller gamma would not be sound: the brackets would miss),
// and its policy's certainty equivalent must be that optimum, on the 40-waypoint problem
// (search only: 2^32 states).
TEST(Planner, SearchSweepFromEarlierBoundsMatchesFreshSearches) {
  const auto gammas = sample_gammas(8, 0.4, 1.0, 5);
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Search;
  auto p = Planner::from_files(seed("40states"), o);
  const auto all = p.solve_all(gammas);
  ASSERT_EQ(all.size(), gammas.size());
  for (std::size_t i = 0; i < gammas.size(); ++i) {
    auto fresh = Planner::from_files(seed("40states"), o);
    const auto r = fresh.solve(gammas[i]);
    ASSERT_TRUE(r.feasible && all[i].feasible);
    const double tol = 1e-6 * std::max(1.0, std::abs(r.upper_bound));
    EXPECT_LE(all[i].lower_bound, r.upper_bound + tol) << gammas[i];
    EXPECT_GE(all[i].upper_bound, r.lower_bound - tol) << gammas[i];
    EXPECT_NEAR(all[i].certainty_equivalent, r.certainty_equivalent, tol) << gammas[i];
  }
}
