// Interchangeable objects (GroundModel::interchangeable_objects), the orbit keys of states
// (canonical_key) and their use by the replanner's plan search (SearchOptions::replan_symmetry).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <algorithm>
#include <numeric>
#include <set>

#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"
#include "test_ground_util.hpp"

namespace riskplan::ppddl {
namespace {

using testing::ground_text;

// Four balls on a table go into a box one at a time; a pick fails (the ball stays) with
// probability 1/5. Nothing in the domain or the goal names a ball.
const char* kBalls = R"(
(define (domain balls)
  (:requirements :typing :probabilistic-effects :universal-preconditions)
  (:types ball)
  (:predicates (on-table ?b - ball) (holding ?b - ball) (in-box ?b - ball) (handempty) (heavy ?b - ball)
               (next ?a ?b - ball))
  (:action pick :parameters (?b - ball)
    :precondition (and (on-table ?b) (handempty))
    :effect (probabilistic 4/5 (and (holding ?b) (not (on-table ?b)) (not (handempty)))))
  (:action drop :parameters (?b - ball)
    :precondition (holding ?b)
    :effect (and (in-box ?b) (handempty) (not (holding ?b)))))
)";

std::string problem(const std::string& extra_init, const std::string& goal) {
  return "(define (problem four) (:domain balls) (:objects b1 b2 b3 b4 - ball)\n"
         "  (:init (handempty) (on-table b1) (on-table b2) (on-table b3) (on-table b4) " +
         extra_init + ")\n  (:goal " + goal + "))";
}
const std::string kAll = "(forall (?b - ball) (in-box ?b))";

using Classes = std::vector<std::vector<std::string>>;

TEST(Symmetry, InterchangeableObjectsFollowTheTask) {
  EXPECT_EQ(ground_text(kBalls, problem("", kAll))->interchangeable_objects(), (Classes{{"b1", "b2", "b3", "b4"}}));
  // Named by the goal: fixed.
  EXPECT_EQ(ground_text(kBalls, problem("", "(and (in-box b1) (in-box b2))"))->interchangeable_objects(),
            (Classes{{"b3", "b4"}}));
  // A different initial fact sets b4 apart (a class of one is no class).
  EXPECT_EQ(ground_text(kBalls, problem("(heavy b4)", kAll))->interchangeable_objects(), (Classes{{"b1", "b2", "b3"}}));
  // A fact naming two balls: both are out (swapping one of them would change it).
  EXPECT_EQ(ground_text(kBalls, problem("(next b1 b2)", kAll))->interchangeable_objects(), (Classes{{"b3", "b4"}}));
}

TEST(Symmetry, OrbitKeysAreEqualExactlyForRenamedStates) {
  auto m = ground_text(kBalls, problem("", kAll));
  const auto s0 = m->initial_state();
  // The successors of picking b1 and b2 (holding b1 / holding b2) are one orbit; the initial
  // state and the state after a failed pick (the same state) another.
  std::vector<mdp::Outcome> out;
  std::vector<mdp::StateId> held;
  for (std::size_t a = 0; a < m->num_actions(s0); ++a) {
    m->outcomes(s0, a, out);
    for (const auto& o : out)
      if (o.target != s0) held.push_back(o.target);
  }
  ASSERT_EQ(held.size(), 4u);
  std::vector<std::uint64_t> k0, k1, k2;
  ASSERT_TRUE(m->canonical_key(s0, k0));
  ASSERT_TRUE(m->canonical_key(held[0], k1));
  for (std::size_t i = 1; i < held.size(); ++i) {
    ASSERT_TRUE(m->canonical_key(held[i], k2));
    EXPECT_EQ(k1, k2) << m->state_label(held[0]) << " / " << m->state_label(held[i]);
  }
  EXPECT_NE(k0, k1);
  // One ball in the box and another held differs from two balls in the box.
  m->outcomes(held[0], 0, out);  // drop the held ball
  const auto one_in = out.at(0).target;
  ASSERT_TRUE(m->canonical_key(one_in, k2));
  EXPECT_NE(k2, k1);
  EXPECT_NE(k2, k0);
  // No interchangeable objects: no key.
  auto fixed = ground_text(kBalls, problem("(next b1 b2) (next b3 b4)", kAll));
  EXPECT_TRUE(fixed->interchangeable_objects().empty());
  EXPECT_FALSE(fixed->canonical_key(fixed->initial_state(), k0));
}

// The replanner's plan search keeps one state per orbit: fewer expansions, the same policy
// figures (each ball costs 1/0.8 picks and a drop: E[C] = 4 x 2.25 = 9). Guided by h = 0 (FF
// leads it straight to the goal), the search from the start takes the picks in order: picking
// b2 after b1 makes a state of the orbit it has.
TEST(Symmetry, ReplanningSearchesOneStatePerOrbit) {
  mdp::RolloutEstimate e[2];
  for (int sym = 0; sym < 2; ++sym) {
    auto m = ground_text(kBalls, problem("", kAll));
    const mdp::Heuristic h = [](mdp::StateId) { return 0.0; };
    mdp::SearchOptions so;
    so.rollouts = 400;
    so.seed = 3;
    so.replan_symmetry = sym == 1;
    e[sym] = mdp::estimate_by_replanning(*m, h, mdp::SolveOptions{}, so).estimate;
  }
  ASSERT_EQ(e[0].goal_runs, 400u);
  ASSERT_EQ(e[1].goal_runs, 400u);
  EXPECT_EQ(e[0].replan_symmetric_skips, 0u);
  EXPECT_GT(e[1].replan_symmetric_skips, 0u);
  EXPECT_LT(e[1].replan_expansions, e[0].replan_expansions);
  for (const auto& x : e) {
    EXPECT_LE(x.expected_cost_ci.low, 9.0);
    EXPECT_GE(x.expected_cost_ci.high, 9.0);
  }
}

// LM-cut computes one value per orbit and gives it to every symmetric state (GroundModel's
// heuristics share values along canonical_key), and stays admissible. The states are valued
// from the farthest from the goal to the nearest, so that a key joining states of different
// distances would give a near state a far one's value, above its optimum.
TEST(Symmetry, HeuristicValuesAreComputedOncePerOrbit) {
  for (const bool gamma_form : {false, true}) {
    auto m = ground_text(kBalls, problem("", kAll));
    std::vector<mdp::StateId> ids;
    const mdp::ExplicitMdp x = mdp::build_explicit(*m, 1000, false, &ids);
    mdp::SolveOptions so;
    so.epsilon = 1e-9;
    const mdp::SolveResult opt = mdp::solve(x, so);
    std::vector<std::size_t> order(x.num_states());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return opt.value[a] > opt.value[b]; });
    const mdp::Heuristic h = gamma_form ? m->heuristic(HeuristicKind::LmCut, 1.0) : m->heuristic(HeuristicKind::LmCut);
    const auto* bounded = h.target<mdp::BoundedHeuristic>();
    ASSERT_NE(bounded, nullptr);
    std::set<std::vector<std::uint64_t>> orbits;
    std::vector<std::uint64_t> key;
    std::vector<double> first_of_orbit;
    std::vector<std::vector<std::uint64_t>> seen;
    for (const std::size_t i : order) {
      const double v = h(ids[i]);
      EXPECT_LE(v, opt.value[i] + 1e-9) << m->state_label(ids[i]);
      ASSERT_TRUE(m->canonical_key(ids[i], key));
      const auto at = std::find(seen.begin(), seen.end(), key);
      if (at == seen.end()) {
        seen.push_back(key);
        first_of_orbit.push_back(v);
      } else {
        EXPECT_EQ(v, first_of_orbit[static_cast<std::size_t>(at - seen.begin())]) << m->state_label(ids[i]);
      }
    }
    // An orbit per (balls on the table, held, in the box) with at most one held: 5 + 4 = 9, of
    // 48 states.
    EXPECT_EQ(seen.size(), 9u);
    EXPECT_EQ(x.num_states(), 48u);
    EXPECT_EQ(bounded->impl->computed_values(), seen.size());
  }
}

}  // namespace
}  // namespace riskplan::ppddl
