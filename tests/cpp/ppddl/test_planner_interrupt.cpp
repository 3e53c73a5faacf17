// SolveOptions::interrupt (Planner::set_interrupt): an interrupt that returns changes nothing in
// an explicit solve, a search or a sweep; one that throws ends each of them with its exception,
// also a sweep spread over several threads (the other threads' solves end too and their
// cancellation is not what is reported). The first poll of a solve always calls the interrupt,
// so none of this depends on how fast the machine is.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "riskplan/mdp/solve.hpp"
#include "riskplan/ppddl/planner.hpp"

namespace {

namespace mdp = riskplan::mdp;
namespace ppddl = riskplan::ppddl;

std::vector<std::string> seed(const std::string& name) {
  const std::string d = std::string(RISKPLAN_DATA_DIR) + "/seed-ppddl/" + name;
  return {d + "/SonarAUVDomain.pddl", d + "/SonarAUVProblem.pddl"};
}

struct Interrupted {};

ppddl::PlannerOptions with_method(ppddl::SolveMethod method) {
  ppddl::PlannerOptions o;
  o.method = method;
  o.search.time_limit_s = 60;  // a regression fails here instead of hanging the suite
  o.threads = 2;
  return o;
}

const std::vector<double> kGammas = {1.0, 0.95, 0.9, 0.85, 0.8, 0.75, 0.7, 0.65, 0.6, 0.55,
                                     0.5, 0.45, 0.4, 0.35, 0.3, 0.25, 0.2, 0.15, 0.1, 0.05};

}  // namespace

TEST(PlannerInterrupt, AReturningInterruptChangesNothing) {
  for (const auto method : {ppddl::SolveMethod::Explicit, ppddl::SolveMethod::Search}) {
    auto plain = ppddl::Planner::from_files(seed("20states"), with_method(method));
    auto watched = ppddl::Planner::from_files(seed("20states"), with_method(method));
    std::size_t calls = 0;
    watched.set_interrupt([&] { ++calls; });
    for (const double g : {1.0, 0.8}) {
      const auto a = plain.solve(g);
      const auto b = watched.solve(g);
      ASSERT_TRUE(a.feasible) << a.message;
      EXPECT_EQ(b.expected_cost, a.expected_cost);
      EXPECT_EQ(b.lower_bound, a.lower_bound);
      EXPECT_EQ(b.upper_bound, a.upper_bound);
      EXPECT_EQ(b.plan, a.plan);
    }
    EXPECT_GE(calls, 2u) << "at least the first poll of each solve";
    // Search sweeps one gamma after another: a few suffice (and keep the test fast).
    const std::vector<double> gammas = method == ppddl::SolveMethod::Explicit ? kGammas : std::vector<double>{1.0, 0.6};
    const auto sa = plain.sweep(gammas);
    const auto sb = watched.sweep(gammas);
    ASSERT_EQ(sb.candidates.size(), sa.candidates.size());
    for (std::size_t i = 0; i < sa.candidates.size(); ++i) {
      EXPECT_EQ(sb.candidates[i].gammas, sa.candidates[i].gammas);
      EXPECT_EQ(sb.candidates[i].plan, sa.candidates[i].plan);
    }
    EXPECT_EQ(sb.infeasible_gammas, sa.infeasible_gammas);
  }
}

TEST(PlannerInterrupt, AThrowingInterruptEndsSolveAndSweep) {
  for (const auto method : {ppddl::SolveMethod::Explicit, ppddl::SolveMethod::Search}) {
    auto p = ppddl::Planner::from_files(seed("20states"), with_method(method));
    p.set_interrupt([] { throw Interrupted{}; });
    EXPECT_THROW(p.solve(0.8), Interrupted);
    // Two threads share the explicit sweep: the calling thread's exception is the one reported.
    EXPECT_THROW(p.sweep(kGammas), Interrupted);
    // Cleared, the planner solves again as before.
    p.set_interrupt(nullptr);
    EXPECT_TRUE(p.solve(0.8).feasible);
  }
}

TEST(PlannerInterrupt, AnInterruptThrowingLaterEndsTheSweepThere) {
  // The interrupt throws on its 3rd call: the sweep has started solving, and still ends with it.
  auto p = ppddl::Planner::from_files(seed("20states"), with_method(ppddl::SolveMethod::Explicit));
  std::size_t calls = 0;
  p.set_interrupt([&] {
    if (++calls == 3) throw Interrupted{};
  });
  EXPECT_THROW(p.sweep(kGammas), Interrupted);
  EXPECT_EQ(calls, 3u);
}

TEST(SolveInterrupt, ExplicitSolveCallsAndObeysIt) {
  auto p = ppddl::Planner::from_files(seed("20states"), with_method(ppddl::SolveMethod::Explicit));
  const mdp::ExplicitMdp* m = p.explicit_mdp();
  ASSERT_NE(m, nullptr);
  mdp::SolveOptions o;
  o.gamma = 0.7;
  const auto expected = mdp::solve(*m, o);
  std::size_t calls = 0;
  o.interrupt = [&] { ++calls; };
  const auto r = mdp::solve(*m, o);
  EXPECT_GE(calls, 1u);
  EXPECT_EQ(r.value, expected.value);
  EXPECT_EQ(r.policy, expected.policy);
  o.interrupt = [] { throw Interrupted{}; };
  EXPECT_THROW(mdp::solve(*m, o), Interrupted);
}
