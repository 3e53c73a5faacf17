// Anytime results of heuristic search: a search stopped by its budget returns its incumbent with
// a sound lower bound, an exact upper bound when the incumbent stays in the envelope, and seeded
// Monte Carlo estimates otherwise. The stops here come from SearchOptions::expansion_limit, so
// every outcome is deterministic (no wall clock).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "helpers.hpp"
#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;
using riskplan::mdp::testing::random_mdp;

namespace {

using Discovered = riskplan::mdp::testing::DiscoveryView;

/// A corridor 0 -> 1 -> ... -> n (goal), generated on demand. In each state: "safe" moves on with
/// probability p (else stays) at cost 1; "risky" moves on at cost 1 but falls into a dead end
/// (state n + 1, without actions) with probability 0.1. Safe everywhere is optimal: E[C] = n / p.
class Corridor : public ImplicitModel {
 public:
  Corridor(int n, double p) : n_(static_cast<StateId>(n)), p_(p) {}
  StateId initial_state() override { return 0; }
  bool is_goal(StateId s) override { return s == n_; }
  std::size_t num_actions(StateId s) override { return s >= n_ ? 0 : 2; }
  void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) override {
    if (a == 0) out = {{s + 1, p_, 1.0}, {s, 1 - p_, 1.0}};
    else out = {{s + 1, 0.9, 1.0}, {n_ + 1, 0.1, 1.0}};
  }
  std::string action_label(StateId, std::size_t a) override { return a == 0 ? "safe" : "risky"; }
  std::string state_label(StateId s) override { return std::to_string(s); }
  std::size_t num_states() const override { return static_cast<std::size_t>(n_) + 2; }
  /// Admissible: the distance to the goal; +infinity at the dead end.
  double h(StateId s) const { return s > n_ ? INFINITY : static_cast<double>(n_ - s); }

 private:
  StateId n_;
  double p_;
};

SearchOptions anytime_options(std::size_t expansion_limit, std::size_t rollouts, std::uint64_t seed = 1,
                              std::size_t completion_limit = 100'000) {
  SearchOptions so;
  so.completion_limit = completion_limit;
  so.anytime = true;
  so.expansion_limit = expansion_limit;
  so.rollouts = rollouts;
  so.rollout_horizon = 2000;
  so.seed = seed;
  return so;
}

/// The result's policy as a policy of the explicit model behind @p v (-1 elsewhere).
Policy explicit_policy(const SearchResult& r, const Discovered& v, const ExplicitMdp& m) {
  Policy p(m.num_states(), -1);
  for (std::size_t i = 0; i < r.chain_states.size(); ++i)
    if (r.policy_by_chain_state[i] >= 0) p[v.original(r.chain_states[i])] = r.policy_by_chain_state[i];
  return p;
}

}  // namespace

TEST(AnytimeSearch, WithoutAnytimeTheExpansionLimitThrows) {
  Corridor c(30, 0.5);
  SearchOptions so;
  so.expansion_limit = 3;
  try {
    search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, so);
    FAIL() << "expected SearchBudgetExceeded";
  } catch (const SearchBudgetExceeded& e) {
    EXPECT_EQ(e.stopped_by, StopReason::ExpansionLimit);
    EXPECT_EQ(e.expansion_limit, 3u);
    EXPECT_EQ(e.states_expanded, 3u);
    EXPECT_EQ(e.limit_s, 0.0);
    EXPECT_GE(e.lower_bound, 30.0);  // h(s0) = 30, and values only rise
    EXPECT_NE(std::string(e.what()).find("expansion limit of 3"), std::string::npos) << e.what();
  }
  // A limit the search does not reach changes nothing.
  so.expansion_limit = 1000;
  const auto r = search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, so);
  EXPECT_EQ(r.status, SearchStatus::Solved);
  EXPECT_NEAR(r.upper_bound, 60.0, 1e-9);
  EXPECT_EQ(r.estimate.runs, 0u);
}

/// The corridor's optimal value: E[C] = n / p and, at gamma < 1, CE = n ln(p e^l / (1 - (1 - p)
/// e^l)) / l (the cost is a sum of n geometric step counts).
double corridor_value(int n, double p, double gamma) {
  const double lam = -std::log(gamma);
  return gamma == 1.0 ? n / p : n * std::log(p * std::exp(lam) / (1 - (1 - p) * std::exp(lam))) / lam;
}

namespace {
/// A fresh Corridor(n, p) searched at @p gamma with its exact heuristic and options @p so.
SearchResult search_corridor(int n, double p, double gamma, const SearchOptions& so) {
  Corridor c(n, p);
  SolveOptions o;
  o.gamma = gamma;
  return search(c, [&](StateId s) { return c.h(s); }, o, so);
}
}  // namespace

// The incumbent leaves the envelope and its closure is not completed (completion_limit = 0): no
// upper bound, the figures are NaN, and the rollouts (one-step lookahead outside the envelope)
// estimate the analytic values.
TEST(AnytimeSearch, EstimateOutsideTheEnvelopeMatchesTheAnalyticValues) {
  const int n = 40;
  const double p = 0.5;
  for (const double gamma : {1.0, 0.9}) {
    const auto r = search_corridor(n, p, gamma, anytime_options(5, 400, 1, 0));
    const double exact = corridor_value(n, p, gamma);
    EXPECT_EQ(r.status, SearchStatus::Estimated) << r.message;
    EXPECT_EQ(r.stopped_by, StopReason::ExpansionLimit);
    EXPECT_EQ(r.states_expanded, 5u);
    EXPECT_TRUE(std::isinf(r.upper_bound));
    EXPECT_TRUE(std::isnan(r.goal_probability) && std::isnan(r.expected_cost));
    EXPECT_LE(r.lower_bound, exact);
    EXPECT_GE(r.lower_bound, n);  // h(s0)
    const RolloutEstimate& e = r.estimate;
    ASSERT_EQ(e.runs, 400u);
    EXPECT_EQ(e.goal_runs, 400u);  // the lookahead never takes the risky action (101 > 1 + h)
    EXPECT_EQ(e.truncated_runs, 0u);
    EXPECT_EQ(e.runs_leaving_envelope, 400u);
    EXPECT_GT(e.online_expansions, 30u);
    EXPECT_EQ(e.goal_probability, 1.0);
    EXPECT_LT(e.goal_probability_ci.low, 1.0);
    EXPECT_NEAR(e.goal_probability_ci.high, 1.0, 1e-12);
    EXPECT_LE(e.certainty_equivalent_ci.low, exact) << gamma;
    EXPECT_GE(e.certainty_equivalent_ci.high, exact) << gamma;
    EXPECT_LE(e.expected_cost_ci.low, n / p);
    EXPECT_GE(e.expected_cost_ci.high, n / p);
    EXPECT_LE(r.lower_bound, e.certainty_equivalent_ci.high);
    // Sample sd of the cost: sqrt(n (1 - p)) / p = 8.94.
    EXPECT_NEAR(e.cost_std, std::sqrt(n * (1 - p)) / p, 1.0);
    EXPECT_NE(r.message.find("not bounded"), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("estimated by 400 rollouts"), std::string::npos) << r.message;
    // The nominal path was decided on the way: the chain reaches the goal, all "safe".
    EXPECT_EQ(r.undetermined_chain_states, 0u);
    ASSERT_EQ(r.chain.num_states(), static_cast<std::size_t>(n + 1));
    for (std::size_t i = 0; i < r.chain.num_states(); ++i)
      if (r.chain.num_choices(static_cast<StateId>(i)) > 0) EXPECT_EQ(r.plan_labels_by_chain_state[i], "safe");
  }
}

// The same stop with the closure completed by the lookahead: the incumbent (safe everywhere) is
// evaluated exactly, so its upper bound is the analytic optimum and the figures are exact.
TEST(AnytimeSearch, CompletedClosureIsEvaluatedExactly) {
  const int n = 40;
  const double p = 0.5;
  for (const double gamma : {1.0, 0.9}) {
    const auto r = search_corridor(n, p, gamma, anytime_options(5, 200));
    const double exact = corridor_value(n, p, gamma);
    EXPECT_EQ(r.status, SearchStatus::Bounded) << r.message;
    EXPECT_NEAR(r.upper_bound, exact, 1e-9 * exact);
    EXPECT_NEAR(r.certainty_equivalent, exact, 1e-9 * exact);
    EXPECT_NEAR(r.expected_cost, n / p, 1e-9 * n / p);
    EXPECT_NEAR(r.cost_variance, n * (1 - p) / (p * p), 1e-6);
    EXPECT_EQ(r.goal_probability, 1.0);
    EXPECT_LT(r.lower_bound, r.upper_bound);
    EXPECT_EQ(r.undetermined_chain_states, 0u);
    EXPECT_NE(r.message.find("bounded with gap"), std::string::npos) << r.message;
    EXPECT_LE(r.estimate.certainty_equivalent_ci.low, exact);
    EXPECT_GE(r.estimate.certainty_equivalent_ci.high, exact);
    // Without rollouts the bound is the same: the evaluation does not depend on them.
    const auto b = search_corridor(n, p, gamma, anytime_options(5, 0));
    EXPECT_EQ(b.status, SearchStatus::Bounded);
    EXPECT_EQ(b.upper_bound, r.upper_bound);
    EXPECT_EQ(b.estimate.runs, 0u);
  }
}

TEST(AnytimeSearch, SameSeedSameEstimate) {
  auto run = [](std::uint64_t seed, std::size_t rollouts) {
    Corridor c(25, 0.6);
    return search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, anytime_options(4, rollouts, seed));
  };
  const auto a = run(7, 300), b = run(7, 300), other = run(8, 300);
  EXPECT_EQ(a.estimate.expected_cost, b.estimate.expected_cost);
  EXPECT_EQ(a.estimate.cost_std, b.estimate.cost_std);
  EXPECT_EQ(a.estimate.expected_cost_ci.low, b.estimate.expected_cost_ci.low);
  EXPECT_EQ(a.message, b.message);
  EXPECT_NE(a.estimate.expected_cost, other.estimate.expected_cost);
  EXPECT_EQ(a.lower_bound, other.lower_bound);  // the search itself does not depend on the seed
  // No rollouts and no closure completion: nothing but the lower bound.
  Corridor c(25, 0.6);
  const auto none = search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, anytime_options(4, 0, 7, 0));
  EXPECT_EQ(none.status, SearchStatus::Unevaluated);
  EXPECT_EQ(none.estimate.runs, 0u);
  EXPECT_EQ(none.lower_bound, a.lower_bound);
  EXPECT_NE(none.message.find("no rollouts"), std::string::npos) << none.message;
}

// Over random models, gammas, heuristics and expansion limits: the lower bound is sound; a
// bounded incumbent's upper bound is the exact value of its policy on the full explicit model
// (evaluated independently) and at least the optimum; the rollout intervals cover the exact
// values of bounded incumbents, and of estimated incumbents whose policy is complete, about as
// often as 95% intervals should.
TEST(AnytimeSearch, BoundsAreSoundAndEstimatesCoverTheExactValues) {
  int bounded = 0, estimated = 0, solved = 0, checked_ci = 0, covered_cost = 0, covered_goal = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const auto m = random_mdp(seed, 40, 0, 4);
    for (const double g : {1.0, 0.85}) {
      SolveOptions o;
      o.gamma = g;
      o.dead_end_penalty = 30;
      o.find_min_gamma = false;
      const auto exact = solve(m, o);
      if (!exact.feasible) continue;
      SolveOptions o1 = o;
      o1.gamma = 1.0;
      const auto neutral = solve(m, o1);
      const auto maxp = max_goal_probability(m);
      for (const bool informed : {false, true}) {
        for (const std::size_t limit : {2, 5, 9}) {
          const std::size_t completion = limit == 5 ? 0 : 100'000;  // estimated / completed closures
          Discovered v(m);
          Heuristic h = [&](StateId s) {
            const StateId x = v.original(s);
            if (!informed) return 0.0;
            return maxp.value[x] == 0 && !m.is_goal(x) ? INFINITY : 0.5 * neutral.value[x];
          };
          const auto r = search(v, h, o, anytime_options(limit, 300, seed, completion));
          const double opt_value = exact.value_at_initial;
          EXPECT_LE(r.lower_bound, opt_value + 1e-7) << seed << " g" << g << " limit " << limit;
          if (r.stopped_by == StopReason::None) continue;  // finished within the limit
          const Policy pol = explicit_policy(r, v, m);
          const bool complete = r.undetermined_chain_states == 0;
          if (r.status == SearchStatus::Bounded || r.status == SearchStatus::Solved) {
            (r.status == SearchStatus::Bounded ? bounded : solved)++;
            const auto ev = evaluate_policy(m, pol, g, o);
            const double value = g == 1.0 ? ev.expected_cost : ev.certainty_equivalent;
            EXPECT_NEAR(r.upper_bound, value, 1e-7 * std::max(1.0, value)) << seed << " g" << g;
            EXPECT_GE(r.upper_bound, opt_value - 1e-7) << seed << " g" << g;
            EXPECT_LE(r.lower_bound, r.upper_bound + 1e-9);
            EXPECT_NEAR(r.goal_probability, ev.goal_probability, 1e-9);
            EXPECT_NE(r.message.find(r.status == SearchStatus::Bounded ? "bounded with gap" : "certified at the stop"),
                      std::string::npos)
                << r.message;
          } else {
            ASSERT_EQ(r.status, SearchStatus::Estimated);
            ++estimated;
            EXPECT_TRUE(std::isinf(r.upper_bound));
          }
          const RolloutEstimate& e = r.estimate;
          ASSERT_EQ(e.runs, 300u);
          if (!complete || e.truncated_runs > 0) continue;  // exact value unknown, or loops
          // The replanner's runs follow a plan-following policy; its chain is only the nominal
          // execution, whose exact value is not the estimate's (test_search_replan.cpp).
          if (e.policy != "greedy") continue;
          const auto ev = evaluate_policy(m, pol, g, o);
          ++checked_ci;
          covered_cost += e.expected_cost_ci.low <= ev.expected_cost && ev.expected_cost <= e.expected_cost_ci.high;
          covered_goal += e.goal_probability_ci.low <= ev.goal_probability + 1e-12 &&
                          ev.goal_probability <= e.goal_probability_ci.high + 1e-12;
        }
      }
    }
  }
  EXPECT_GT(bounded, 10);
  EXPECT_GT(estimated, 10);
  EXPECT_GT(checked_ci, 50);
  EXPECT_GE(covered_cost, 0.85 * checked_ci) << covered_cost << " of " << checked_ci << "; solved " << solved;
  EXPECT_GE(covered_goal, 0.85 * checked_ci) << covered_goal << " of " << checked_ci;
}

TEST(AnytimeSearch, InvalidRolloutOptionsAreRejected) {
  Corridor c(5, 0.5);
  SearchOptions so = anytime_options(2, 10);
  so.rollout_horizon = 0;
  try {
    search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, so);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rollout_horizon"), std::string::npos);
  }
  so.rollout_horizon = 10;
  so.incumbent_time_limit_s = -1;
  EXPECT_THROW(search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, so), std::invalid_argument);
  so.incumbent_time_limit_s = 0;
  so.rollouts = 0;
  so.rollout_horizon = 0;  // irrelevant without rollouts
  EXPECT_NO_THROW(search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, so));
}

// An incumbent budget already spent at the stop: nothing after it runs (no completion, no run),
// the result says so and keeps its sound lower bound.
TEST(AnytimeSearch, SpentIncumbentBudgetLeavesTheLowerBound) {
  Corridor c(40, 0.5);
  SearchOptions so = anytime_options(5, 100);
  so.incumbent_time_limit_s = 1e-9;
  const auto r = search(c, [&](StateId s) { return c.h(s); }, SolveOptions{}, so);
  EXPECT_EQ(r.status, SearchStatus::Unevaluated) << r.message;
  EXPECT_EQ(r.estimate.runs, 0u);
  EXPECT_TRUE(r.estimate.time_limited);
  EXPECT_TRUE(std::isinf(r.upper_bound));
  EXPECT_GE(r.lower_bound, 40.0);
  EXPECT_LE(r.lower_bound, 80.0);
  EXPECT_NE(r.message.find("a quarter of incumbent_time_limit_s used up"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("no rollout finished"), std::string::npos) << r.message;
}

// A stop whose incumbent stays inside the envelope. s0: A = 1 to a1 or a2 (1/2 each), each of
// which reaches the goal at 10 (A: 11 in all); B = 5 straight to the goal. With h = 0 the second
// pass expands a1 (its value becomes 10) and stops before a2: greedy on the values then, s0
// takes B (Q = 5 < 1 + 10/2), whose closure {s0, goal} is expanded, so the incumbent is
// evaluated exactly without any lookahead: the explicit solver's optimum 5.
TEST(AnytimeSearch, ClosureInsideTheEnvelopeIsBoundedByTheExplicitOptimum) {
  using riskplan::mdp::testing::make;
  using riskplan::mdp::testing::S;
  const auto m = make({S{false, {{{1, 0.5, 1.0}, {2, 0.5, 1.0}}, {{3, 1.0, 5.0}}}}, S{false, {{{3, 1.0, 10.0}}}},
                       S{false, {{{3, 1.0, 10.0}}}}, S{true, {}}});
  const auto exact = solve(m, SolveOptions{});
  Discovered v(m);
  const auto r = search(v, [](StateId) { return 0.0; }, SolveOptions{}, anytime_options(2, 50, 1, 0));
  EXPECT_EQ(r.status, SearchStatus::Bounded) << r.message;
  EXPECT_EQ(r.states_expanded, 2u);
  EXPECT_NE(r.message.find("stays inside the envelope"), std::string::npos) << r.message;
  EXPECT_DOUBLE_EQ(exact.value_at_initial, 5.0);
  EXPECT_DOUBLE_EQ(r.upper_bound, exact.value_at_initial);
  EXPECT_LE(r.lower_bound, r.upper_bound);
  EXPECT_GE(r.lower_bound, 1.0);  // the backed-up value of s0 before the stop
  EXPECT_EQ(r.plan_labels_by_chain_state[0], "a1@0");  // B, from the start (explicit state 0)
  EXPECT_EQ(r.estimate.runs_leaving_envelope, 0u);
  EXPECT_EQ(r.estimate.online_expansions, 0u);
  EXPECT_EQ(r.estimate.expected_cost, 5.0);
  EXPECT_EQ(r.estimate.goal_runs, 50u);
}

TEST(AnytimeSearch, LookaheadValuesOnlyTheChoicesThatCanWin) {
  // 0 -> 1 at cost 1; from 1, 40 unit-cost moves into states that need 5 more and a last one
  // into the goal. Stopped after expanding 0, the incumbent decides state 1 by lookahead: with
  // the model's cheapest step (1) bounding every non-goal successor, the goal's move (Q = 1) is
  // proven best with no heuristic evaluated in the fan; without it (floor 0) every move ties at
  // the bound Q >= 1 and each fan state is valued. Both choose the same move.
  constexpr int kFan = 40;
  std::vector<riskplan::mdp::testing::S> st(kFan + 3);
  const StateId goal = kFan + 2;
  st[0].choices.push_back({{1, 1.0, 1.0}});
  for (int k = 0; k < kFan; ++k) st[1].choices.push_back({{static_cast<StateId>(k + 2), 1.0, 1.0}});
  st[1].choices.push_back({{goal, 1.0, 1.0}});
  for (int k = 2; k < kFan + 2; ++k) st[k].choices.push_back({{goal, 1.0, 5.0}});
  st[goal].goal = true;
  const auto m = riskplan::mdp::testing::make(st);
  int calls_with = 0, calls_without = 0;
  for (double floor : {1.0, 0.0}) {
    riskplan::mdp::testing::FlooredView v(m, floor);
    int& calls = floor > 0 ? calls_with : calls_without;
    Heuristic h = [&](StateId s) {
      ++calls;
      const StateId o = v.original(s);
      return o == 0 ? 2.0 : o == 1 ? 1.0 : 5.0;  // exact
    };
    SolveOptions opt;
    opt.find_min_gamma = false;
    const auto r = search(v, h, opt, anytime_options(1, 0));
    EXPECT_EQ(r.stopped_by, StopReason::ExpansionLimit) << r.message;
    EXPECT_TRUE(r.status == SearchStatus::Solved || r.status == SearchStatus::Bounded) << r.message;
    EXPECT_DOUBLE_EQ(r.upper_bound, 2.0);
    bool decided = false;
    for (std::size_t i = 0; i < r.chain_states.size(); ++i)
      if (v.original(r.chain_states[i]) == 1) {
        EXPECT_EQ(r.plan_labels_by_chain_state[i], "a" + std::to_string(kFan) + "@1");
        decided = true;
      }
    EXPECT_TRUE(decided);
  }
  EXPECT_LE(calls_with, 3);  // states 0 and 1 (1 twice: the search's value and the lookahead's h)
  EXPECT_GE(calls_without, kFan);
}

TEST(AnytimeSearch, LowerBoundHoldsWhereUncheckedStatesAreDead) {
  // From the start, "risky" (cost 1) reaches the goal or, with probability 1/2, a 20-state cycle
  // of cost-1 steps that never reaches it; "safe" reaches the goal at cost 6. With the dead-end
  // penalty D = 5 the cycle's states are dead (terminal at 5), so risky is optimal: 1 + 5/2 =
  // 3.5. With h = 0 the search walks into the cycle, whose values grow past D by the steps it
  // has expanded (they are checked for dead ends only once the search would complete), so after
  // 8 or 10 expansions its own value of the start is min(6, 1 + (steps)/2) > 3.5. The reported
  // lower bound must still hold: the values capped at D give exactly 3.5.
  std::vector<riskplan::mdp::testing::S> st(23);
  const StateId goal = 22;
  st[0].choices.push_back({{goal, 0.5, 1.0}, {2, 0.5, 1.0}});  // risky
  st[0].choices.push_back({{goal, 1.0, 6.0}});                 // safe
  for (StateId i = 2; i < 22; ++i) st[i].choices.push_back({{i + 1 < 22 ? i + 1 : StateId{2}, 1.0, 1.0}});
  st[goal].goal = true;
  const auto m = riskplan::mdp::testing::make(st);
  SolveOptions opt;
  opt.dead_end_penalty = 5;
  opt.find_min_gamma = false;
  const auto exact = solve(m, opt);
  ASSERT_DOUBLE_EQ(exact.value_at_initial, 3.5);
  for (std::size_t limit : {6u, 8u, 10u}) {
    Discovered v(m);
    Heuristic h = [](StateId) { return 0.0; };
    const auto r = search(v, h, opt, anytime_options(limit, 0));
    ASSERT_EQ(r.stopped_by, StopReason::ExpansionLimit) << limit << ": " << r.message;
    EXPECT_LE(r.lower_bound, exact.value_at_initial + 1e-9) << limit << ": " << r.message;
    if (limit >= 8) {  // the cycle's values are above D at the stop
      EXPECT_NEAR(r.lower_bound, 3.5, 1e-9) << r.message;
      EXPECT_NE(r.message.find("capped at the penalty"), std::string::npos) << r.message;
    }
    if (std::isfinite(r.upper_bound)) EXPECT_GE(r.upper_bound, exact.value_at_initial - 1e-9) << r.message;
  }
  // Without the anytime result the budget error carries the same sound bound.
  Discovered v(m);
  Heuristic h = [](StateId) { return 0.0; };
  SearchOptions so = anytime_options(10, 0);
  so.anytime = false;
  try {
    search(v, h, opt, so);
    FAIL() << "the expansion limit must stop the search";
  } catch (const SearchBudgetExceeded& e) {
    EXPECT_LE(e.lower_bound, exact.value_at_initial + 1e-9) << e.what();
  }
}
