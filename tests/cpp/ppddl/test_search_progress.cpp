// SearchOptions::progress, PlannerOptions::build_progress and GroundOptions::progress: reports
// while a search, an explicit build or grounding runs, change nothing in it, and an exception
// thrown by the callback aborts it. The interval is set far below one heuristic evaluation (one
// state's expansion, 256 instantiations), so that every check reports (no dependence on how
// fast the machine is).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/ppddl/ground.hpp"
#include "riskplan/ppddl/parser.hpp"
#include "riskplan/ppddl/planner.hpp"

namespace {

namespace mdp = riskplan::mdp;
namespace ppddl = riskplan::ppddl;

std::vector<std::string> seed(const std::string& name) {
  const std::string d = std::string(RISKPLAN_DATA_DIR) + "/seed-ppddl/" + name;
  return {d + "/SonarAUVDomain.pddl", d + "/SonarAUVProblem.pddl"};
}

ppddl::PlannerOptions search_options() {
  ppddl::PlannerOptions o;
  o.method = ppddl::SolveMethod::Search;
  o.search.time_limit_s = 60;  // a regression fails here instead of hanging the suite
  return o;
}

TEST(SearchProgress, ReportsTheCourseOfTheSearchWithoutChangingIt) {
  for (const double gamma : {1.0, 0.9}) {
    auto plain = ppddl::Planner::from_files(seed("40states"), search_options());
    const auto expected = plain.solve(gamma);
    ASSERT_TRUE(expected.feasible) << expected.message;

    std::vector<mdp::SearchProgress> reports;
    auto o = search_options();
    o.search.progress = [&](const mdp::SearchProgress& p) { reports.push_back(p); };
    o.search.progress_interval_s = 1e-12;
    auto watched = ppddl::Planner::from_files(seed("40states"), o);
    const auto r = watched.solve(gamma);
    ASSERT_TRUE(r.feasible) << r.message;
    // Identical search: the same expansions (PlanResult::actions for search results), values, plan.
    EXPECT_EQ(r.actions, expected.actions);
    EXPECT_EQ(r.lower_bound, expected.lower_bound);
    EXPECT_EQ(r.upper_bound, expected.upper_bound);
    EXPECT_EQ(r.plan, expected.plan);

    ASSERT_GT(reports.size(), 10u) << "gamma " << gamma;
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const auto& p = reports[i];
      EXPECT_LE(p.states_expanded, r.actions);
      EXPECT_GE(p.states_generated, p.states_expanded);
      // A sound lower bound all along: never above the optimum the search certifies.
      EXPECT_LE(p.lower_bound, r.upper_bound * (1 + 1e-12)) << "report " << i;
      EXPECT_GE(p.lower_bound, 0.0);
      if (i > 0) {
        EXPECT_GE(p.states_expanded, reports[i - 1].states_expanded);
        EXPECT_GE(p.elapsed_s, reports[i - 1].elapsed_s);
      }
    }
    // The bound at the start is the heuristic's; it rises as the search goes on.
    EXPECT_LT(reports.front().lower_bound, reports.back().lower_bound);
  }
}

// After an anytime stop the lookahead and the runs report too (they take minutes on ippc2008
// schedule p15), in phase order, with the runs counted, and the result is the same.
TEST(SearchProgress, ReportsTheLookaheadAndTheRunsAfterAStop) {
  auto stopped = [] {
    auto o = search_options();
    o.search.anytime = true;
    o.search.expansion_limit = 8;
    o.search.rollouts = 40;
    o.search.rollout_horizon = 500;
    o.search.seed = 3;
    return o;
  };
  auto plain = ppddl::Planner::from_files(seed("40states"), stopped());
  const auto expected = plain.solve(1.0);
  // Bounded: the lookahead completed the incumbent's closure (89 states), then the runs.
  ASSERT_EQ(expected.status, mdp::SearchStatus::Bounded) << expected.message;
  ASSERT_EQ(expected.estimate.runs, 40u);
  ASSERT_GT(expected.estimate.online_expansions, 0u) << "the runs must leave the envelope for this test";

  std::vector<mdp::SearchProgress> reports;
  auto o = stopped();
  o.search.progress = [&](const mdp::SearchProgress& p) { reports.push_back(p); };
  o.search.progress_interval_s = 1e-12;
  auto watched = ppddl::Planner::from_files(seed("40states"), o);
  const auto r = watched.solve(1.0);
  EXPECT_EQ(r.status, expected.status);
  EXPECT_EQ(r.estimate.runs, expected.estimate.runs);
  EXPECT_EQ(r.estimate.expected_cost, expected.estimate.expected_cost);
  EXPECT_EQ(r.estimate.goal_runs, expected.estimate.goal_runs);
  EXPECT_EQ(r.estimate.online_expansions, expected.estimate.online_expansions);
  EXPECT_EQ(r.plan, expected.plan);

  std::size_t in_phase[3] = {0, 0, 0};
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const auto& p = reports[i];
    ++in_phase[static_cast<int>(p.phase)];
    EXPECT_LE(p.lookahead_expansions, r.estimate.online_expansions) << "report " << i;
    if (p.phase == mdp::SearchPhase::Search) {
      EXPECT_EQ(p.lookahead_expansions, 0u);
      EXPECT_LE(p.states_expanded, 8u);
    }
    if (p.phase == mdp::SearchPhase::Rollouts) {
      EXPECT_EQ(p.runs_requested, 40u);
      EXPECT_LT(p.runs_done, 40u) << "a run is under way at every report";
    } else {
      EXPECT_EQ(p.runs_requested, 0u);
    }
    if (i > 0) {
      const auto& q = reports[i - 1];
      EXPECT_GE(static_cast<int>(p.phase), static_cast<int>(q.phase)) << "phases in order, report " << i;
      EXPECT_GE(p.lookahead_expansions, q.lookahead_expansions);
      EXPECT_GE(p.elapsed_s, q.elapsed_s);
      if (p.phase == q.phase) EXPECT_GE(p.runs_done, q.runs_done);
    }
  }
  EXPECT_GT(in_phase[0], 0u);
  EXPECT_GT(in_phase[1], 0u);
  EXPECT_GT(in_phase[2], 10u);
  // Every run reports at each of its steps: the last runs are among the reports.
  EXPECT_EQ(reports.back().phase, mdp::SearchPhase::Rollouts);
  EXPECT_EQ(reports.back().runs_done, 39u);
}

TEST(SearchProgress, AnExceptionFromTheCallbackAbortsTheRuns) {
  struct Abort : std::runtime_error {
    Abort() : std::runtime_error("aborted by the progress callback") {}
  };
  auto o = search_options();
  o.search.anytime = true;
  o.search.expansion_limit = 8;
  o.search.rollouts = 40;
  o.search.rollout_horizon = 500;
  std::size_t runs_seen = 0;
  o.search.progress = [&](const mdp::SearchProgress& p) {
    if (p.phase == mdp::SearchPhase::Rollouts && p.runs_done == 5) {
      runs_seen = p.runs_done;
      throw Abort{};
    }
  };
  o.search.progress_interval_s = 1e-12;
  auto p = ppddl::Planner::from_files(seed("40states"), o);
  EXPECT_THROW(p.solve(1.0), Abort);
  EXPECT_EQ(runs_seen, 5u);
}

TEST(SearchProgress, AnExceptionFromTheCallbackAbortsTheSearch) {
  struct Abort : std::runtime_error {
    Abort() : std::runtime_error("aborted by the progress callback") {}
  };
  int calls = 0;
  auto o = search_options();
  o.search.progress = [&](const mdp::SearchProgress&) {
    if (++calls == 3) throw Abort{};
  };
  o.search.progress_interval_s = 1e-12;
  auto p = ppddl::Planner::from_files(seed("40states"), o);
  EXPECT_THROW(p.solve(1.0), Abort);
  EXPECT_EQ(calls, 3);
}

TEST(SearchProgress, IntervalMustBePositive) {
  mdp::SearchOptions so;
  so.progress = [](const mdp::SearchProgress&) {};
  so.progress_interval_s = 0.0;
  try {
    so.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("progress_interval_s"), std::string::npos) << e.what();
  }
  so.progress = nullptr;  // without a callback the interval is not used
  EXPECT_NO_THROW(so.validate());
}

}  // namespace

TEST(BuildProgress, ReportsTheExplicitBuildWithoutChangingIt) {
  ppddl::PlannerOptions o;
  o.method = ppddl::SolveMethod::Explicit;
  auto plain = ppddl::Planner::from_files(seed("20states"), o);
  const auto expected = plain.solve(1.0);
  ASSERT_TRUE(expected.feasible) << expected.message;
  const mdp::ExplicitMdp* m = plain.explicit_mdp();
  ASSERT_NE(m, nullptr);
  ASSERT_GT(m->num_states(), 1000u);

  std::vector<mdp::BuildProgress> reports;
  o.build_progress = [&](const mdp::BuildProgress& p) { reports.push_back(p); };
  o.build_progress_interval_s = 1e-12;
  auto watched = ppddl::Planner::from_files(seed("20states"), o);
  const auto r = watched.solve(1.0);
  EXPECT_EQ(r.expected_cost, expected.expected_cost);
  EXPECT_EQ(r.plan, expected.plan);
  const mdp::ExplicitMdp* w = watched.explicit_mdp();
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->num_states(), m->num_states());
  EXPECT_EQ(w->num_transitions(), m->num_transitions());
  // One report at each of the build's checks: every 64 states, from the first.
  EXPECT_EQ(reports.size(), (m->num_states() - 1) / 64 + 1);
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const auto& p = reports[i];
    EXPECT_EQ(p.states_built, 64 * i);
    EXPECT_GE(p.states_discovered, p.states_built);
    EXPECT_LE(p.states_discovered, m->num_states());
    EXPECT_LE(p.transitions, m->num_transitions());
    if (i > 0) {
      EXPECT_GE(p.transitions, reports[i - 1].transitions);
      EXPECT_GE(p.elapsed_s, reports[i - 1].elapsed_s);
    }
  }
}

TEST(BuildProgress, AnExceptionFromTheCallbackAbortsTheBuild) {
  struct Abort : std::runtime_error {
    Abort() : std::runtime_error("aborted by the progress callback") {}
  };
  int calls = 0;
  ppddl::PlannerOptions o;
  o.method = ppddl::SolveMethod::Explicit;
  o.build_progress = [&](const mdp::BuildProgress&) {
    if (++calls == 2) throw Abort{};
  };
  o.build_progress_interval_s = 1e-12;
  auto p = ppddl::Planner::from_files(seed("20states"), o);
  EXPECT_THROW(p.solve(1.0), Abort);
  EXPECT_EQ(calls, 2);
  // The planner stays usable: without the callback the same solve succeeds.
  p.set_build_progress(nullptr);
  EXPECT_TRUE(p.solve(1.0).feasible);
  EXPECT_THROW(p.set_build_progress(nullptr, 0.0), std::invalid_argument);
}

TEST(GroundProgress, ReportsGroundingWithoutChangingIt) {
  const auto task = ppddl::parse_files(seed("40states"));
  const auto plain = ppddl::ground(task);
  std::vector<ppddl::GroundProgress> reports;
  ppddl::GroundOptions g;
  g.progress = [&](const ppddl::GroundProgress& p) { reports.push_back(p); };
  g.progress_interval_s = 1e-12;
  const auto watched = ppddl::ground(task, g);
  EXPECT_EQ(watched->stats().ground_actions, plain->stats().ground_actions);
  EXPECT_EQ(watched->stats().relevant_atoms, plain->stats().relevant_atoms);
  EXPECT_EQ(watched->stats().relevant_actions, plain->stats().relevant_actions);
  ASSERT_GT(reports.size(), 3u);
  EXPECT_EQ(reports.front().stage, "instantiating the actions");
  for (std::size_t i = 1; i < reports.size(); ++i) {
    EXPECT_GE(reports[i].ground_actions, reports[i - 1].ground_actions);
    EXPECT_GE(reports[i].elapsed_s, reports[i - 1].elapsed_s);
  }
  bool later_stage = false;
  for (const auto& p : reports) later_stage = later_stage || p.stage != "instantiating the actions";
  EXPECT_TRUE(later_stage) << "the stages after instantiation report too";
  // An exception from the callback aborts grounding; a zero interval is rejected.
  struct Abort : std::runtime_error {
    Abort() : std::runtime_error("aborted by the progress callback") {}
  };
  g.progress = [](const ppddl::GroundProgress&) { throw Abort{}; };
  EXPECT_THROW(ppddl::ground(task, g), Abort);
  g.progress_interval_s = 0;
  EXPECT_THROW(ppddl::ground(task, g), std::invalid_argument);
}
