// The outcome computations of GroundModel that bypass the general effect evaluation: a
// deterministic effect tree (one outcome, masks and costs straight from the tree), a root `when`
// whose condition is false (a self-loop at the base cost), and an effect whose distribution does
// not depend on the state (entries computed once per action, applied to every state). Each is
// checked against distributions derived by hand, in several states so that a cached entry list
// is reused on another state.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "test_ground_util.hpp"

namespace riskplan::ppddl {
namespace {

using testing::ground_text;

// {sorted true atoms of the target -> (probability, cost)} of action @p label in state @p s.
std::map<std::string, std::pair<double, double>> dist(GroundModel& m, mdp::StateId s, const std::string& label) {
  std::map<std::string, std::pair<double, double>> out;
  std::vector<mdp::Outcome> outs;
  for (std::size_t a = 0; a < m.num_actions(s); ++a) {
    if (m.action_label(s, a) != label) continue;
    m.outcomes(s, a, outs);
    for (const auto& o : outs) {
      EXPECT_EQ(out.count(m.state_label(o.target)), 0u) << "unmerged successor";
      out[m.state_label(o.target)] = {o.probability, o.cost};
    }
    return out;
  }
  ADD_FAILURE() << "no applicable action " << label << " in state " << m.state_label(s);
  return out;
}

// The state reached from @p s by the only outcome of the deterministic action @p label.
mdp::StateId step(GroundModel& m, mdp::StateId s, const std::string& label) {
  std::vector<mdp::Outcome> outs;
  for (std::size_t a = 0; a < m.num_actions(s); ++a)
    if (m.action_label(s, a) == label) {
      m.outcomes(s, a, outs);
      EXPECT_EQ(outs.size(), 1u);
      return outs.at(0).target;
    }
  ADD_FAILURE() << "no applicable action " << label;
  return s;
}

const char* kDomain = R"(
(define (domain t)
  (:requirements :adl :probabilistic-effects)
  (:predicates (a) (b) (c) (held) (lucky) (g))
  (:action det
    :effect (and (when (a) (and (b) (increase (total-cost) 0.1)))
                 (when (not (a)) (a))
                 (increase (total-cost) 0.2)
                 (when (b) (and (c) (not (a)) (increase (total-cost) 0.3)))))
  (:action grab
    :effect (when (and (a) (not (held)))
              (and (increase (total-cost) 2)
                   (probabilistic 1/4 (held) 1/4 (held) 1/2 (and (held) (lucky))))))
  (:action finish :precondition (and (held) (c) (lucky)) :effect (and (g) (increase (total-cost) 1))))
)";
const char* kProblem = "(define (problem p) (:domain t) (:init) (:goal (g)) (:metric minimize (total-cost)))";

TEST(GroundOutcomePaths, DeterministicTreeSumsCostsInEffectOrder) {
  auto m = ground_text(kDomain, kProblem);
  const auto s0 = m->initial_state();
  // {}: only (when (not (a)) (a)) fires
  auto d = dist(*m, s0, "(det)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.begin()->first, "(a)");
  EXPECT_EQ(d.begin()->second.first, 1.0);
  EXPECT_EQ(d.begin()->second.second, 0.0 + 0.0 + 0.0 + 0.2 + 0.0);
  // {a}: the first when fires (b, +0.1); conditions read the state before the action
  const auto s1 = step(*m, s0, "(det)");
  d = dist(*m, s1, "(det)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.begin()->first, "(a) (b)");
  EXPECT_EQ(d.begin()->second.second, 0.0 + 0.1 + 0.0 + 0.2 + 0.0);
  // {a, b}: first and last whens fire; the last deletes a (the first adds nothing new)
  const auto s2 = step(*m, s1, "(det)");
  d = dist(*m, s2, "(det)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.begin()->first, "(b) (c)");
  EXPECT_EQ(d.begin()->second.second, 0.0 + 0.1 + 0.0 + 0.2 + 0.3);
  // {b, c}: the second when re-adds a, the last deletes it: deletes come first, a ends true
  const auto s3 = step(*m, s2, "(det)");
  d = dist(*m, s3, "(det)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.begin()->first, "(a) (b) (c)");
  EXPECT_EQ(d.begin()->second.second, 0.0 + 0.0 + 0.0 + 0.2 + 0.3);
}

TEST(GroundOutcomePaths, FalseRootWhenIsASelfLoopAndTheCachedDistributionFollowsTheState) {
  auto m = ground_text(kDomain, kProblem);
  const auto s0 = m->initial_state();
  // (a) false: grab changes nothing, at no cost (costs come from the file)
  auto d = dist(*m, s0, "(grab)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.begin()->first, "");
  EXPECT_EQ(d.begin()->second, std::make_pair(1.0, 0.0));
  // {a}: the body's distribution, with the two (held) branches merged
  const auto s1 = step(*m, s0, "(det)");
  d = dist(*m, s1, "(grab)");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d["(a) (held)"], std::make_pair(0.5, 2.0));
  EXPECT_EQ(d["(a) (held) (lucky)"], std::make_pair(0.5, 2.0));
  // {a, b} and {a, b, c}: the same distribution applied to other states
  const auto s2 = step(*m, s1, "(det)");
  d = dist(*m, s2, "(grab)");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d["(a) (b) (held)"], std::make_pair(0.5, 2.0));
  EXPECT_EQ(d["(a) (b) (held) (lucky)"], std::make_pair(0.5, 2.0));
  const auto s4 = step(*m, step(*m, s2, "(det)"), "(det)");
  ASSERT_EQ(m->state_label(s4), "(a) (b) (c)");
  d = dist(*m, s4, "(grab)");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d["(a) (b) (c) (held)"], std::make_pair(0.5, 2.0));
  EXPECT_EQ(d["(a) (b) (c) (held) (lucky)"], std::make_pair(0.5, 2.0));
  // asked again: the same successors (no new state)
  const auto before = m->num_states();
  EXPECT_EQ(dist(*m, s4, "(grab)"), d);
  EXPECT_EQ(m->num_states(), before);
}

TEST(GroundOutcomePaths, HeldStateSelfLoops) {
  auto m = ground_text(kDomain, kProblem);
  auto s = step(*m, m->initial_state(), "(det)");  // {a}
  std::vector<mdp::Outcome> outs;
  for (std::size_t a = 0; a < m->num_actions(s); ++a)
    if (m->action_label(s, a) == "(grab)") {
      m->outcomes(s, a, outs);
      ASSERT_EQ(outs.size(), 2u);
      s = outs[0].target;  // {a, held} (lucky or not)
    }
  auto d = dist(*m, s, "(grab)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.begin()->first, m->state_label(s));
  EXPECT_EQ(d.begin()->second, std::make_pair(1.0, 0.0));
}

}  // namespace
}  // namespace riskplan::ppddl
