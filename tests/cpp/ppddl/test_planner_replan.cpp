// The corpus pass's budget and base-policy paths through the planner: a grounding budget names
// the problem; a model with rewards (negative costs: no search) whose explicit MDP is too large
// gets an estimated replanning policy instead of nothing; on an IPPC problem whose greedy
// incumbent misses the goal, the replanner is chosen and reaches it.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/mdp/build.hpp"
#include "riskplan/ppddl/planner.hpp"

namespace {

using riskplan::mdp::SearchStatus;
using riskplan::ppddl::Planner;
using riskplan::ppddl::PlannerOptions;

const std::string kData = RISKPLAN_DATA_DIR;

// A line p0 .. p6: move goes on with probability 0.8 (else stays) and costs 1 (reward -1);
// collect (once) gains reward 3, a negative cost, so no admissible heuristic applies. The
// replanner walks the line: E[C] = 6 / 0.8 = 7.5, P(goal) = 1.
const char* kLineDomain = R"((define (domain line)
  (:requirements :typing :negative-preconditions :probabilistic-effects :rewards)
  (:types pos)
  (:predicates (at ?p - pos) (next ?a ?b - pos) (bonus))
  (:action move :parameters (?a ?b - pos)
    :precondition (and (at ?a) (next ?a ?b))
    :effect (and (probabilistic 0.8 (and (not (at ?a)) (at ?b))) (decrease (reward) 1)))
  (:action collect :parameters ()
    :precondition (not (bonus))
    :effect (and (bonus) (increase (reward) 3)))))";
const char* kLineProblem = R"((define (problem line7) (:domain line)
  (:objects p0 p1 p2 p3 p4 p5 p6 - pos)
  (:init (at p0) (next p0 p1) (next p1 p2) (next p2 p3) (next p3 p4) (next p4 p5) (next p5 p6))
  (:goal (at p6))))";

// Start s: walk along s - a - b - g (the goal) or jump, which lands on g with probability 0.1 and
// on far with 0.9 (far walks back to s). Each step costs 1 (reward -1); collect gains 3 once (a
// negative cost: no admissible heuristic, as in the line above).
const char* kShortcutDomain = R"((define (domain shortcut)
  (:requirements :typing :negative-preconditions :probabilistic-effects :rewards)
  (:types pos)
  (:predicates (at ?p - pos) (road ?a ?b - pos) (bonus))
  (:action walk :parameters (?a ?b - pos)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (decrease (reward) 1)))
  (:action jump :parameters ()
    :precondition (at s)
    :effect (and (not (at s)) (probabilistic 0.1 (at g) 0.9 (at far)) (decrease (reward) 1)))
  (:action collect :parameters ()
    :precondition (not (bonus))
    :effect (and (bonus) (increase (reward) 3)))))";
const char* kShortcutProblem = R"((define (problem shortcut1) (:domain shortcut)
  (:objects s a b g far - pos)
  (:init (at s) (road s a) (road a b) (road b g) (road far s))
  (:goal (at g))))";

PlannerOptions line_options() {
  PlannerOptions o;
  o.ground.state_limit = 4;  // the explicit MDP (14 states) does not fit
  o.search.anytime = true;
  o.search.rollouts = 400;
  o.search.rollout_horizon = 200;
  o.search.seed = 5;
  return o;
}

}  // namespace

TEST(PlannerReplan, GroundingBudgetNamesTheProblem) {
  PlannerOptions o;
  o.ground.time_limit_s = 1e-9;  // over before the first check
  const std::vector<std::string> files{kData + "/seed-ppddl/50states/SonarAUVDomain.pddl",
                                       kData + "/seed-ppddl/50states/SonarAUVProblem.pddl"};
  try {
    Planner::from_files(files, o);
    FAIL() << "expected GroundingBudgetExceeded";
  } catch (const riskplan::ppddl::GroundingBudgetExceeded& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("SonarAUVProblem.pddl"), std::string::npos) << what;
    EXPECT_NE(what.find("time limit of 1e-09 s"), std::string::npos) << what;
    EXPECT_NE(what.find(" while "), std::string::npos) << what;  // the stage
    EXPECT_NE(e.problem.find("SonarAUVProblem.pddl"), std::string::npos) << e.problem;
  }
}

TEST(PlannerReplan, NegativeCostsWithoutExplicitModelGiveAnEstimatedReplanningPolicy) {
  auto p = Planner(riskplan::ppddl::parse_sources({{"line-domain", kLineDomain}, {"line-problem", kLineProblem}}),
                   line_options());
  ASSERT_TRUE(p.model().stats().negative_costs);
  const auto r = p.solve(1.0);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_EQ(r.status, SearchStatus::Estimated) << r.message;
  EXPECT_EQ(r.stopped_by, riskplan::mdp::StopReason::StateLimit);  // of the explicit model
  EXPECT_FALSE(r.explicit_model);
  EXPECT_TRUE(std::isinf(r.lower_bound) && r.lower_bound < 0);  // no bound is known
  EXPECT_TRUE(std::isinf(r.upper_bound));
  EXPECT_TRUE(std::isnan(r.expected_cost));
  EXPECT_NE(r.message.find("negative costs"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("determinization replanning"), std::string::npos) << r.message;
  const auto& e = r.estimate;
  EXPECT_EQ(e.policy, "replan");
  ASSERT_EQ(e.runs, 400u);
  EXPECT_EQ(e.goal_runs, 400u);
  EXPECT_LE(e.expected_cost_ci.low, 7.5);
  EXPECT_GE(e.expected_cost_ci.high, 7.5);
  // The nominal plan: six moves along the line.
  ASSERT_EQ(r.plan.size(), 6u);
  EXPECT_EQ(r.plan.front(), "(move p0 p1)");
  EXPECT_EQ(r.plan.back(), "(move p5 p6)");
  // Without anytime the planner still refuses, as before.
  PlannerOptions strict = line_options();
  strict.search.anytime = false;
  auto q = Planner(riskplan::ppddl::parse_sources({{"line-domain", kLineDomain}, {"line-problem", kLineProblem}}),
                   strict);
  EXPECT_THROW(q.solve(1.0), riskplan::mdp::StateLimitExceeded);
}

// ippc2006 blocksworld p07 stopped after 30 expansions: the greedy incumbent on the lower bounds
// never reaches the goal (it loops on their plateau until the horizon); determinization
// replanning, chosen as the greedy nominal path does not reach the goal, reaches it in every run. The status stays estimated and
// the lower bound is the search's, whichever policy is estimated.
TEST(PlannerReplan, ReplanningReachesTheGoalWhereTheGreedyIncumbentDoesNot) {
  const std::string bw = kData + "/ippc/ippc2006-blocksworld/";
  PlannerOptions o;
  o.method = riskplan::ppddl::SolveMethod::Search;
  o.search.anytime = true;
  o.search.expansion_limit = 30;
  o.search.rollouts = 40;
  // The replanner's runs are long-tailed (a failed pick-up can undo several steps): with
  // preferred actions one of these 40 runs takes more than 300 steps, all end by 1000.
  o.search.rollout_horizon = 1000;
  o.search.seed = 5;
  o.search.time_limit_s = 60;  // a regression fails instead of hanging
  PlannerOptions greedy_only = o;
  greedy_only.search.replan = false;
  auto g = Planner::from_files({bw + "domain.pddl", bw + "p07.pddl"}, greedy_only).solve(1.0);
  auto r = Planner::from_files({bw + "domain.pddl", bw + "p07.pddl"}, o).solve(1.0);
  ASSERT_EQ(g.status, SearchStatus::Estimated) << g.message;
  ASSERT_EQ(r.status, SearchStatus::Estimated) << r.message;
  EXPECT_EQ(g.estimate.policy, "greedy");
  EXPECT_EQ(g.estimate.goal_runs, 0u);
  EXPECT_EQ(r.estimate.policy, "replan");
  EXPECT_FALSE(r.estimate.greedy_nominal_reaches_goal);
  EXPECT_EQ(r.estimate.goal_runs, 40u);
  EXPECT_EQ(r.lower_bound, g.lower_bound);
  EXPECT_LE(r.lower_bound, r.estimate.expected_cost_ci.high);
  EXPECT_FALSE(r.plan.empty());
}

// The replanner's guides: FF counting actions on the all-outcome relaxation sees the jump (1 step
// to the goal), on the likely-outcome one (GroundModel::replan_heuristic(0.5)) only the walk (3).
// Through the planner (the estimated replanning policy of a model with rewards) the likely
// outcomes come first: every run walks, E[C] = 3 exactly; with replan_likely_ratio 0 the runs
// jump until they land, E[C] = 1.9 / 0.1 = 19.
TEST(PlannerReplan, LikelyOutcomeGuideAndPolicy) {
  auto sources = [] { return riskplan::ppddl::parse_sources({{"shortcut-domain", kShortcutDomain}, {"shortcut-problem", kShortcutProblem}}); };
  {
    auto m = riskplan::ppddl::ground(sources());
    const auto s0 = m->initial_state();
    EXPECT_EQ(m->replan_heuristic()(s0), 1.0);
    EXPECT_EQ(m->replan_heuristic(0.5)(s0), 3.0);
    EXPECT_EQ(m->replan_heuristic(0.1)(s0), 1.0);  // 0.1 >= 0.1 x 0.9: the jump's goal outcome kept
    EXPECT_THROW(m->replan_heuristic(1.5), std::invalid_argument);
    EXPECT_THROW(m->replan_heuristic(-1), std::invalid_argument);
  }
  PlannerOptions o = line_options();
  o.search.rollouts = 2000;
  o.search.seed = 9;
  const auto likely = Planner(sources(), o).solve(1.0);
  ASSERT_EQ(likely.status, SearchStatus::Estimated) << likely.message;
  ASSERT_EQ(likely.estimate.goal_runs, 2000u);
  EXPECT_EQ(likely.estimate.expected_cost, 3.0);
  EXPECT_EQ(likely.estimate.replan_fallbacks, 0u);
  ASSERT_EQ(likely.plan.size(), 3u);
  EXPECT_EQ(likely.plan.front(), "(walk s a)");
  EXPECT_NE(likely.message.find("0 searched all outcomes"), std::string::npos) << likely.message;
  o.search.replan_likely_ratio = 0;
  const auto all = Planner(sources(), o).solve(1.0);
  ASSERT_EQ(all.estimate.goal_runs, 2000u);
  ASSERT_EQ(all.plan.size(), 1u);
  EXPECT_EQ(all.plan.front(), "(jump)");
  EXPECT_LE(all.estimate.expected_cost_ci.low, 19.0);
  EXPECT_GE(all.estimate.expected_cost_ci.high, 19.0);
}
