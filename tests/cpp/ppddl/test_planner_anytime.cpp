// Anytime search through the planner on IPPC problems: a stop by SearchOptions::expansion_limit
// (deterministic) returns the incumbent with its bracket and estimates, and the figures agree
// with the exact values the competition README gives.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "riskplan/ppddl/planner.hpp"

namespace {

using riskplan::mdp::SearchStatus;
using riskplan::ppddl::Planner;

const std::string kData = RISKPLAN_DATA_DIR;

riskplan::ppddl::PlannerOptions anytime_options(std::size_t expansion_limit, std::size_t rollouts) {
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Search;
  o.search.anytime = true;
  o.search.expansion_limit = expansion_limit;
  o.search.rollouts = rollouts;
  o.search.rollout_horizon = 500;
  o.search.seed = 3;
  o.search.time_limit_s = 60;  // a regression fails instead of hanging; the stop comes far earlier
  return o;
}

// ippc2008 triangle-tireworld p01: the optimum is 25/4 expected actions with goal probability 1
// (the README's table, from an exact model checker). Stopped after a few expansions, the
// incumbent is bracketed around it, evaluated exactly, and its estimate covers its exact value.
TEST(PlannerAnytime, TriangleTireworldBracketAndEstimate) {
  const std::vector<std::string> files{kData + "/ippc/ippc2008-triangle-tireworld/p01.pddl"};  // embeds its domain
  const double optimum = 25.0 / 4.0;
  int bounded = 0;
  for (const std::size_t limit : {1, 2, 4, 8}) {
    auto p = Planner::from_files(files, anytime_options(limit, 400));
    const auto r = p.solve(1.0);
    ASSERT_TRUE(r.feasible) << r.message;
    EXPECT_FALSE(r.explicit_model);
    EXPECT_LE(r.lower_bound, optimum + 1e-9) << limit;
    if (r.stopped_by == riskplan::mdp::StopReason::None) {  // finished within the limit
      EXPECT_EQ(r.status, SearchStatus::Solved);
      EXPECT_NEAR(r.expected_cost, optimum, 1e-6);
      continue;
    }
    EXPECT_EQ(r.stopped_by, riskplan::mdp::StopReason::ExpansionLimit);
    EXPECT_EQ(r.actions, limit);  // expanded by the search
    ASSERT_EQ(r.estimate.runs, 400u);
    EXPECT_LE(r.lower_bound, r.estimate.expected_cost_ci.high);
    EXPECT_FALSE(r.plan.empty());
    if (r.status == SearchStatus::Bounded) {
      ++bounded;
      EXPECT_GE(r.upper_bound, optimum - 1e-9) << limit;
      EXPECT_LE(r.estimate.expected_cost_ci.low, r.expected_cost) << limit;
      EXPECT_GE(r.estimate.expected_cost_ci.high, r.expected_cost) << limit;
      EXPECT_LE(r.estimate.goal_probability_ci.low, r.goal_probability) << limit;
      EXPECT_GE(r.estimate.goal_probability_ci.high, r.goal_probability) << limit;
    } else {
      EXPECT_TRUE(std::isinf(r.upper_bound));
      EXPECT_TRUE(std::isnan(r.expected_cost));
    }
  }
  EXPECT_GT(bounded, 0);
}

// ippc2006 blocksworld p07 does not finish in seconds; stopped after 30 expansions the planner
// returns a policy, the same one (and the same estimate) for the same seed.
TEST(PlannerAnytime, HopelessSearchReturnsTheSameIncumbentTwice) {
  const std::vector<std::string> files{kData + "/ippc/ippc2006-blocksworld/domain.pddl",
                                       kData + "/ippc/ippc2006-blocksworld/p07.pddl"};
  auto o = anytime_options(30, 20);
  auto a = Planner::from_files(files, o).solve(1.0);
  auto b = Planner::from_files(files, o).solve(1.0);
  EXPECT_EQ(a.stopped_by, riskplan::mdp::StopReason::ExpansionLimit);
  EXPECT_NE(a.status, SearchStatus::Solved);
  EXPECT_GT(a.lower_bound, 0.0);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.plan, b.plan);
  EXPECT_EQ(a.estimate.expected_cost, b.estimate.expected_cost);
  EXPECT_EQ(a.estimate.goal_probability, b.estimate.goal_probability);
  EXPECT_FALSE(a.plan.empty());
  EXPECT_EQ(a.estimate.runs, 20u);
  if (a.status == SearchStatus::Bounded) EXPECT_GE(a.upper_bound, a.lower_bound);
  // A sweep needs complete policies: anytime does not apply there.
  auto sweeper = Planner::from_files(files, o);
  EXPECT_THROW(sweeper.sweep({1.0}), riskplan::mdp::SearchBudgetExceeded);
  EXPECT_TRUE(sweeper.options().search.anytime);  // restored after the sweep
}

// A two-state retry cycle (unit costs; back to the start with probability 1/2 every two steps):
// finite utility iff gamma > 2^(-1/2). The planner's result names the budget that stopped an
// explicit solve as it does a search's (it used to leave stopped_by empty there).
const char* kRetryDomain = R"((define (domain retry) (:requirements :probabilistic-effects)
  (:predicates (at-a) (at-b) (done))
  (:action go :precondition (at-a) :effect (and (not (at-a)) (at-b)))
  (:action try :precondition (at-b)
    :effect (probabilistic 1/2 (and (not (at-b)) (done)) 1/2 (and (not (at-b)) (at-a))))))";
const char* kRetryProblem = "(define (problem retry-1) (:domain retry) (:init (at-a)) (:goal (done)))";

TEST(PlannerAnytime, AnExplicitSolveNamesTheBudgetThatStoppedIt) {
  riskplan::ppddl::PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Explicit;
  auto task = [] { return riskplan::ppddl::parse_sources({{"retry-domain", kRetryDomain}, {"retry-problem", kRetryProblem}}); };
  // Undecided at gamma 0.3: the time limit is over at the first check.
  o.solve.time_limit_s = 1e-9;
  const auto undecided = Planner(task(), o).solve(0.3);
  EXPECT_FALSE(undecided.feasible);
  EXPECT_EQ(undecided.status, SearchStatus::Unevaluated);
  EXPECT_EQ(undecided.stopped_by, riskplan::mdp::StopReason::TimeLimit) << undecided.message;
  o.solve.time_limit_s = 0;
  const auto solved = Planner(task(), o).solve(1.0);
  EXPECT_EQ(solved.status, SearchStatus::Solved);
  EXPECT_EQ(solved.stopped_by, riskplan::mdp::StopReason::None);
  EXPECT_NEAR(solved.expected_cost, 4.0, 1e-9);
  // The paper's 20states problem under a sweep limit: undecided, or a bracket of the optimum.
  const std::vector<std::string> files{kData + "/seed-ppddl/20states/SonarAUVDomain.pddl",
                                       kData + "/seed-ppddl/20states/SonarAUVProblem.pddl"};
  const double optimum = Planner::from_files(files, o).solve(1.0).expected_cost;
  int bounded = 0;
  for (const std::size_t sweeps : {1, 64}) {
    o.solve.max_sweeps = sweeps;
    const auto r = Planner::from_files(files, o).solve(1.0);
    EXPECT_EQ(r.stopped_by, riskplan::mdp::StopReason::SweepLimit) << sweeps << ": " << r.message;
    EXPECT_LE(r.lower_bound, optimum + 1e-9);
    if (r.feasible) {
      ++bounded;
      EXPECT_EQ(r.status, SearchStatus::Bounded);
      EXPECT_GE(r.upper_bound, optimum - 1e-9);
    } else {
      EXPECT_EQ(r.status, SearchStatus::Unevaluated);
    }
  }
  EXPECT_GT(bounded, 0);
}

}  // namespace
