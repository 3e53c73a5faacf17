// Graph analyses, policy evaluation and the cost distribution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>

#include "helpers.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/graph.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;
using riskplan::mdp::testing::make;
using riskplan::mdp::testing::random_mdp;
using riskplan::mdp::testing::S;

TEST(Graph, SccReverseTopologicalOrder) {
  // 0 -> {1, 2}; 1 <-> 2 (one SCC); 2 -> 3 (goal); 4 unreachable -> 0.
  const auto m = make({S{false, {{{1, 0.5, 1}, {2, 0.5, 1}}}}, S{false, {{{2, 1.0, 1}}}}, S{false, {{{1, 0.5, 1}, {3, 0.5, 1}}}},
                       S{true, {}}, S{false, {{{0, 1.0, 1}}}}});
  const auto scc = strongly_connected_components(m);
  EXPECT_EQ(scc.num_components(), 4u);
  EXPECT_EQ(scc.component[1], scc.component[2]);
  // Successors first: every edge goes to a component with an index <= its own.
  for (StateId s = 0; s < m.num_states(); ++s)
    for (auto t = m.choice_begin[m.state_begin[s]]; t < m.choice_begin[m.state_begin[s + 1]]; ++t)
      EXPECT_LE(scc.component[m.target[t]], scc.component[s]);
  EXPECT_EQ(scc.component[3], 0u);  // the goal comes first
  EXPECT_LT(scc.component[1], scc.component[0]);
  const auto reach = reachable_states(m, 0);
  EXPECT_EQ(reach, (std::vector<std::uint8_t>{1, 1, 1, 1, 0}));
}

TEST(Graph, IterativeTarjanOnAMillionStateCycle) {
  // A single SCC of 10^6 states: a recursive Tarjan would overflow the stack.
  const std::size_t n = 1'000'000;
  ExplicitMdp m;
  for (std::size_t i = 0; i < n; ++i) {
    m.add_state(false);
    m.add_choice({{static_cast<StateId>((i + 1) % n), 1.0, 1.0}});
  }
  const auto scc = strongly_connected_components(m);
  EXPECT_EQ(scc.num_components(), 1u);
  EXPECT_EQ(scc.states.size(), n);
}

TEST(Graph, QualitativeAnalyses) {
  // 0: a -> goal(3) w.p. 1/2, dead(4) w.p. 1/2; b -> 1.  1: -> 2.  2: -> goal.  5: self-loop only.
  // 6: -> 0 or 5 with prob 1/2 (one choice).
  const auto m = make({S{false, {{{3, 0.5, 1}, {4, 0.5, 1}}, {{1, 1.0, 1}}}}, S{false, {{{2, 1.0, 1}}}}, S{false, {{{3, 1.0, 1}}}},
                       S{true, {}}, S{false, {}}, S{false, {{{5, 1.0, 0}}}}, S{false, {{{0, 0.5, 0}, {5, 0.5, 0}}}}});
  EXPECT_EQ(prob0_max(m), (std::vector<std::uint8_t>{0, 0, 0, 0, 1, 1, 0}));
  EXPECT_EQ(prob1_max(m), (std::vector<std::uint8_t>{1, 1, 1, 1, 0, 0, 0}));
  EXPECT_EQ(prob1_min(m), (std::vector<std::uint8_t>{0, 1, 1, 1, 0, 0, 0}));
}

TEST(Graph, Prob0FromComponentsMatchesTheBackwardSearch) {
  // The component pass (one forward Tarjan) against the reverse-graph search, on random models
  // with dead ends and cycles, and the hand-checked model above; a partial decomposition is refused.
  int with_prob0 = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const auto m = random_mdp(seed, 5 + seed % 40, 0, 3, 0.2);
    const auto p0 = prob0_max(m);
    EXPECT_EQ(prob0_max(m, strongly_connected_components(m)), p0) << seed;
    with_prob0 += std::count(p0.begin(), p0.end(), 1) > 0;
  }
  EXPECT_GT(with_prob0, 10);  // the comparison covered models with prob0 states
  const auto m = make({S{false, {{{3, 0.5, 1}, {4, 0.5, 1}}, {{1, 1.0, 1}}}}, S{false, {{{2, 1.0, 1}}}}, S{false, {{{3, 1.0, 1}}}},
                       S{true, {}}, S{false, {}}, S{false, {{{5, 1.0, 0}}}}, S{false, {{{0, 0.5, 0}, {5, 0.5, 0}}}}});
  EXPECT_EQ(prob0_max(m, strongly_connected_components(m)), (std::vector<std::uint8_t>{0, 0, 0, 0, 1, 1, 0}));
  auto partial = strongly_connected_components(m);
  partial.states.pop_back();
  EXPECT_THROW(prob0_max(m, partial), std::invalid_argument);
}

namespace {
// Brute-force distribution of the accumulated cost by path enumeration (acyclic chains).
void enumerate(const ExplicitMdp& m, const Policy& pol, const std::vector<std::uint8_t>& dead, double D, StateId s,
               double c, double p, std::map<double, double>& out) {
  if (m.is_goal(s)) { out[c] += p; return; }
  if (dead[s] || pol[s] < 0) { out[c + D] += p; return; }
  const auto k = m.state_begin[s] + pol[s];
  for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
    enumerate(m, pol, dead, D, m.target[t], c + m.cost[t], p * m.probability[t], out);
}

// The same paths, split into those reaching the goal and those entering a dead end (cost without D).
void enumerate_split(const ExplicitMdp& m, const Policy& pol, const std::vector<std::uint8_t>& dead, StateId s,
                     double c, double p, std::map<double, double>& goal, std::map<double, double>& dead_end) {
  if (m.is_goal(s)) { goal[c] += p; return; }
  if (dead[s] || pol[s] < 0) { dead_end[c] += p; return; }
  const auto k = m.state_begin[s] + pol[s];
  for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
    enumerate_split(m, pol, dead, m.target[t], c + m.cost[t], p * m.probability[t], goal, dead_end);
}

void expect_same(const std::vector<double>& values, const std::vector<double>& probabilities,
                 const std::map<double, double>& brute, std::uint64_t seed) {
  ASSERT_EQ(values.size(), brute.size()) << seed;
  ASSERT_EQ(probabilities.size(), brute.size()) << seed;
  std::size_t i = 0;
  for (auto& [c, p] : brute) {
    EXPECT_NEAR(values[i], c, 1e-12) << seed;
    EXPECT_NEAR(probabilities[i], p, 1e-12) << seed;
    ++i;
  }
}
}  // namespace

TEST(Evaluate, CostDistributionMatchesEnumerationAndMoments) {
  int checked = 0, with_dead_ends = 0;
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    // Forward-only random chains (targets > source) are acyclic: enumerate all paths.
    auto m = random_mdp(seed, 12, 0, 4, 0.15);
    ExplicitMdp a;
    for (StateId s = 0; s < m.num_states(); ++s) {
      a.add_state(m.is_goal(s));
      for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
        std::vector<Outcome> outs;
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
          outs.push_back({std::max<StateId>(m.target[t], s + 1), m.probability[t], m.cost[t]});
        std::map<StateId, Outcome> merged;
        for (auto& o : outs) {
          auto& x = merged[o.target];
          x.target = o.target;
          x.cost = o.cost;
          x.probability += o.probability;
        }
        outs.clear();
        for (auto& [t, o] : merged) outs.push_back(o);
        a.add_choice(outs);
      }
    }
    SolveOptions o;
    o.dead_end_penalty = 20;
    const auto r = solve(a, o);
    const auto dist = cost_distribution(a, r.policy, o, 0.0);
    std::map<double, double> brute;
    enumerate(a, r.policy, prob0_max(a), 20, a.initial, 0, 1, brute);
    ASSERT_EQ(dist.values.size(), brute.size()) << seed;
    std::size_t i = 0;
    double mean = 0, m2 = 0;
    for (auto& [c, p] : brute) {
      EXPECT_NEAR(dist.values[i], c, 1e-12);
      EXPECT_NEAR(dist.probabilities[i], p, 1e-12);
      mean += dist.values[i] * dist.probabilities[i];
      m2 += dist.values[i] * dist.values[i] * dist.probabilities[i];
      ++i;
    }
    const auto ev = evaluate_policy(a, r.policy, 1.0, o);
    EXPECT_NEAR(mean, ev.expected_cost, 1e-9);
    EXPECT_NEAR(m2 - mean * mean, ev.cost_variance, 1e-7);
    EXPECT_NEAR(dist.dead_end_probability, ev.dead_end_probability, 1e-12);
    EXPECT_EQ(dist.truncated_mass, 0.0);
    std::map<double, double> goal, dead_end;
    enumerate_split(a, r.policy, prob0_max(a), a.initial, 0, 1, goal, dead_end);
    expect_same(dist.goal_values, dist.goal_probabilities, goal, seed);
    expect_same(dist.dead_end_values, dist.dead_end_probabilities, dead_end, seed);
    with_dead_ends += !dead_end.empty();
    ++checked;
  }
  EXPECT_EQ(checked, 40);
  EXPECT_GT(with_dead_ends, 5);  // the split was checked on policies that do enter dead ends
}

TEST(Evaluate, CostDistributionOfRetryLoopIsGeometric) {
  // Cost c per try, failure p: P(C = c n) = (1-p) p^(n-1). Truncation leaves mass below tail.
  const double p = 0.5, c = 3;
  const auto m = make({S{false, {{{0, p, c}, {1, 1 - p, c}}}}, S{true, {}}});
  SolveOptions o;
  const Policy pol{0, -1};
  const auto d = cost_distribution(m, pol, o, 1e-12);
  ASSERT_GE(d.values.size(), 30u);
  for (std::size_t n = 1; n <= 30; ++n) {
    EXPECT_DOUBLE_EQ(d.values[n - 1], c * n);
    EXPECT_NEAR(d.probabilities[n - 1], (1 - p) * std::pow(p, n - 1), 1e-15);
  }
  EXPECT_LE(d.truncated_mass, 1e-12);
  EXPECT_GT(d.truncated_mass, 0.0);
  double mean = 0, m2 = 0, mass = 0;
  for (std::size_t i = 0; i < d.values.size(); ++i) {
    mean += d.values[i] * d.probabilities[i];
    m2 += d.values[i] * d.values[i] * d.probabilities[i];
    mass += d.probabilities[i];
  }
  const auto ev = evaluate_policy(m, pol, 0.9, o);
  EXPECT_NEAR(mass + d.truncated_mass, 1.0, 1e-14);
  EXPECT_NEAR(mean, ev.expected_cost, 1e-9);
  EXPECT_NEAR(m2 - mean * mean, ev.cost_variance, 1e-7);  // the truncated tail holds ~n^2 c^2 1e-12
  EXPECT_NEAR(ev.expected_cost, c / (1 - p), 1e-12);
  EXPECT_NEAR(ev.cost_variance, c * c * p / ((1 - p) * (1 - p)), 1e-10);
}

TEST(Evaluate, PolicyLoopingForeverIsADeadEnd) {
  // The policy keeps choosing a zero-cost self-loop at s1: s1 is a dead end of the policy
  // (entered at cost D), although the goal is reachable from it.
  const auto m = make({S{false, {{{1, 0.5, 1.0}, {2, 0.5, 1.0}}}}, S{false, {{{1, 1.0, 0.0}}, {{2, 1.0, 1.0}}}}, S{true, {}}});
  SolveOptions o;
  o.dead_end_penalty = 100;
  const auto ev = evaluate_policy(m, Policy{0, 0, -1}, 1.0, o);
  EXPECT_NEAR(ev.goal_probability, 0.5, 1e-15);
  EXPECT_NEAR(ev.expected_cost, 1 + 0.5 * 100, 1e-12);
  EXPECT_NEAR(ev.cost_variance, 0.25 * 100 * 100, 1e-9);
  const auto ev2 = evaluate_policy(m, Policy{0, 1, -1}, 1.0, o);
  EXPECT_NEAR(ev2.goal_probability, 1.0, 1e-15);
  EXPECT_NEAR(ev2.expected_cost, 1.5, 1e-12);
  EXPECT_THROW(evaluate_policy(m, Policy{0, 2, -1}, 1.0, o), std::invalid_argument);
  EXPECT_THROW(evaluate_policy(m, Policy{0, 1}, 1.0, o), std::invalid_argument);
}

TEST(ExplicitMdp, ValidateNamesEachViolation) {
  // 0: a -> {1: 0.5, 2: 0.5}; 1: -> 2; 2: goal.
  const auto good = make({S{false, {{{1, 0.5, 1}, {2, 0.5, 1}}}}, S{false, {{{2, 1.0, 1}}}}, S{true, {}}});
  EXPECT_NO_THROW(good.validate());
  auto message = [](const ExplicitMdp& m) -> std::string {
    try {
      m.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  auto with = [&](auto change) {
    ExplicitMdp m = good;
    change(m);
    return message(m);
  };
  EXPECT_NE(with([](ExplicitMdp& m) { m.target[1] = 7; }).find("transition 1 targets a state out of range"), std::string::npos);
  EXPECT_NE(with([](ExplicitMdp& m) { m.probability[0] = 0.0; }).find("transition 0 has probability outside (0, 1]"),
            std::string::npos);
  EXPECT_NE(with([](ExplicitMdp& m) { m.probability[2] = 1.5; }).find("transition 2 has probability outside (0, 1]"),
            std::string::npos);
  EXPECT_NE(with([](ExplicitMdp& m) { m.cost[2] = std::numeric_limits<double>::infinity(); }).find("transition 2 has a non-finite cost"), std::string::npos);
  EXPECT_NE(with([](ExplicitMdp& m) { m.cost[0] = std::nan(""); }).find("transition 0 has a non-finite cost"),
            std::string::npos);
  EXPECT_NE(with([](ExplicitMdp& m) { m.probability[1] = 0.4; }).find("choice 0 has probabilities summing to 0.9"),
            std::string::npos);
  EXPECT_NE(with([](ExplicitMdp& m) { m.choice_begin[1] = 0; }).find("choice 0 has no transitions"), std::string::npos);
  EXPECT_NE(with([](ExplicitMdp& m) { m.choice_begin[1] = 5; }).find("choice 0 lies beyond the 3 transitions"),
            std::string::npos);
  EXPECT_EQ(with([](ExplicitMdp&) {}), "");
}
