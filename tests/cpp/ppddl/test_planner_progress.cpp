// PlannerOptions::build_progress and GroundOptions::progress: reports while an explicit build or
// grounding runs change nothing in it, and an exception thrown by the callback aborts it. The
// interval is set far below one state's build or 256 instantiations, so that every check
// reports (no dependence on how fast the machine is). (The search's own reports,
// SearchOptions::progress, are tested in tests/cpp/mdp/test_search_progress.cpp.)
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
