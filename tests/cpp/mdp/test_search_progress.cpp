// SearchOptions::progress: reports while a search runs, and after an anytime stop while the
// lookahead and the runs go on, change nothing in it, and an exception thrown by the callback
// aborts it. The interval is set far below one heuristic evaluation (one state's expansion), so
// that every check reports (no dependence on how fast the machine is). The model is the paper's
// 40states problem (a PPDDL fixture, ppddl_fixture.hpp).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "ppddl_fixture.hpp"

namespace {

using namespace riskplan::mdp;
using riskplan::mdp::testing::ground_seed;
using riskplan::mdp::testing::nominal_plan;
using riskplan::mdp::testing::search_lmcut;

SearchOptions search_options() {
  SearchOptions so;
  so.time_limit_s = 60;  // a regression fails here instead of hanging the suite
  return so;
}

SolveOptions at_gamma(double gamma) {
  SolveOptions opt;
  opt.gamma = gamma;
  return opt;
}

TEST(SearchProgress, ReportsTheCourseOfTheSearchWithoutChangingIt) {
  for (const double gamma : {1.0, 0.9}) {
    const auto expected = search_lmcut(*ground_seed("40states"), at_gamma(gamma), search_options());
    ASSERT_TRUE(expected.feasible) << expected.message;

    std::vector<SearchProgress> reports;
    auto so = search_options();
    so.progress = [&](const SearchProgress& p) { reports.push_back(p); };
    so.progress_interval_s = 1e-12;
    const auto r = search_lmcut(*ground_seed("40states"), at_gamma(gamma), so);
    ASSERT_TRUE(r.feasible) << r.message;
    // Identical search: the same expansions, values, policy.
    EXPECT_EQ(r.states_expanded, expected.states_expanded);
    EXPECT_EQ(r.lower_bound, expected.lower_bound);
    EXPECT_EQ(r.upper_bound, expected.upper_bound);
    EXPECT_EQ(r.chain_states, expected.chain_states);
    EXPECT_EQ(r.policy_by_chain_state, expected.policy_by_chain_state);
    EXPECT_EQ(nominal_plan(r), nominal_plan(expected));

    ASSERT_GT(reports.size(), 10u) << "gamma " << gamma;
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const auto& p = reports[i];
      EXPECT_LE(p.states_expanded, r.states_expanded);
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

SearchOptions stopped() {
  auto so = search_options();
  so.anytime = true;
  so.expansion_limit = 8;
  so.rollouts = 40;
  so.rollout_horizon = 500;
  so.seed = 3;
  return so;
}

// After an anytime stop the lookahead and the runs report too (they take minutes on ippc2008
// schedule p15), in phase order, with the runs counted, and the result is the same.
TEST(SearchProgress, ReportsTheLookaheadAndTheRunsAfterAStop) {
  const auto expected = search_lmcut(*ground_seed("40states"), at_gamma(1.0), stopped());
  // Bounded: the lookahead completed the incumbent's closure (89 states), then the runs.
  ASSERT_EQ(expected.status, SearchStatus::Bounded) << expected.message;
  ASSERT_EQ(expected.estimate.runs, 40u);
  ASSERT_GT(expected.estimate.online_expansions, 0u) << "the runs must leave the envelope for this test";

  std::vector<SearchProgress> reports;
  auto so = stopped();
  so.progress = [&](const SearchProgress& p) { reports.push_back(p); };
  so.progress_interval_s = 1e-12;
  const auto r = search_lmcut(*ground_seed("40states"), at_gamma(1.0), so);
  EXPECT_EQ(r.status, expected.status);
  EXPECT_EQ(r.estimate.runs, expected.estimate.runs);
  EXPECT_EQ(r.estimate.expected_cost, expected.estimate.expected_cost);
  EXPECT_EQ(r.estimate.goal_runs, expected.estimate.goal_runs);
  EXPECT_EQ(r.estimate.online_expansions, expected.estimate.online_expansions);
  EXPECT_EQ(nominal_plan(r), nominal_plan(expected));

  std::size_t in_phase[3] = {0, 0, 0};
  for (std::size_t i = 0; i < reports.size(); ++i) {
    const auto& p = reports[i];
    ++in_phase[static_cast<int>(p.phase)];
    EXPECT_LE(p.lookahead_expansions, r.estimate.online_expansions) << "report " << i;
    if (p.phase == SearchPhase::Search) {
      EXPECT_EQ(p.lookahead_expansions, 0u);
      EXPECT_LE(p.states_expanded, 8u);
    }
    if (p.phase == SearchPhase::Rollouts) {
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
  EXPECT_EQ(reports.back().phase, SearchPhase::Rollouts);
  EXPECT_EQ(reports.back().runs_done, 39u);
}

struct Abort : std::runtime_error {
  Abort() : std::runtime_error("aborted by the progress callback") {}
};

TEST(SearchProgress, AnExceptionFromTheCallbackAbortsTheRuns) {
  auto so = stopped();
  std::size_t runs_seen = 0;
  so.progress = [&](const SearchProgress& p) {
    if (p.phase == SearchPhase::Rollouts && p.runs_done == 5) {
      runs_seen = p.runs_done;
      throw Abort{};
    }
  };
  so.progress_interval_s = 1e-12;
  EXPECT_THROW(search_lmcut(*ground_seed("40states"), at_gamma(1.0), so), Abort);
  EXPECT_EQ(runs_seen, 5u);
}

TEST(SearchProgress, AnExceptionFromTheCallbackAbortsTheSearch) {
  int calls = 0;
  auto so = search_options();
  so.progress = [&](const SearchProgress&) {
    if (++calls == 3) throw Abort{};
  };
  so.progress_interval_s = 1e-12;
  EXPECT_THROW(search_lmcut(*ground_seed("40states"), at_gamma(1.0), so), Abort);
  EXPECT_EQ(calls, 3);
}

TEST(SearchProgress, IntervalMustBePositive) {
  SearchOptions so;
  so.progress = [](const SearchProgress&) {};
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
