// SearchOptions::progress: reports while a search runs, change nothing in it, and an exception
// thrown by the callback aborts the search. The interval is set far below one heuristic
// evaluation, so that every check reports (no dependence on how fast the machine is).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "riskplan/ppddl/planner.hpp"

namespace {

namespace mdp = riskplan::mdp;
namespace ppddl = riskplan::ppddl;

std::vector<std::string> seed(const std::string& name) {
  const std::string d = std::string(RISKPLAN_SHARED_DATA_DIR) + "/seed-ppddl/" + name;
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
