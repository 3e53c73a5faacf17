// The compact representation of ground actions (labels made on demand, flat actions, shared
// preconditions) and the memory budget of grounding.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "test_ground_util.hpp"

namespace riskplan::ppddl {
namespace {

using testing::explore;
using testing::ground_files;

// ?to and ?mark of `jump` appear in its effect only (as ghostTeleport's ?x2 ?y2 in ippc2008
// rectangle-tireworld); `jumpor` is the same action with a precondition that is not a
// conjunction of literals, so it is grounded as a tree where `jump` is flat.
const char* kDomain = R"(
(define (domain teleport)
  (:requirements :typing :negative-preconditions :probabilistic-effects :conditional-effects)
  (:types pos)
  (:predicates (at ?p - pos) (broken) (visited ?p - pos))
  (:action jump
    :parameters (?from ?to ?mark - pos)
    :precondition (and (at ?from) (not (broken)))
    :effect (and (not (at ?from)) (at ?to) (visited ?mark)))
  (:action jumpor
    :parameters (?from ?to ?mark - pos)
    :precondition (and (or (at ?from) (at ?from)) (not (broken)))
    :effect (and (not (at ?from)) (at ?to) (visited ?mark)))
  (:action fix
    :parameters (?p - pos)
    :precondition (and (broken) (at ?p))
    :effect (probabilistic 1/2 (not (broken))))
  (:action break
    :parameters ()
    :precondition (not (broken))
    :effect (probabilistic 1/4 (broken))))
)";

const char* kProblem = R"(
(define (problem three)
  (:domain teleport)
  (:objects a b c - pos)
  (:init (at a))
  (:goal (and (visited a) (visited b) (visited c) (at b))))
)";

std::unique_ptr<GroundModel> teleport(GroundOptions o = {}) {
  return ground(parse_sources({Source{"domain.pddl", kDomain}, Source{"problem.pddl", kProblem}}), o);
}

TEST(GroundCompact, EffectOnlyParametersGroundToEveryBinding) {
  auto m = teleport();
  // jump and jumpor: 3^3 each, fix: 3, break: 1; none is dropped (jump a a m still visits m,
  // which the goal reads)
  EXPECT_EQ(m->stats().ground_actions, 27u + 27u + 3u + 1u);
  EXPECT_EQ(m->stats().relevant_actions, 27u + 27u + 3u + 1u);
  // labels from the problem's objects, in binding order (parameters left to right)
  const std::vector<std::string> objs = {"a", "b", "c"};
  std::vector<std::string> expected;
  for (const std::string schema : {"jump", "jumpor"})
    for (const auto& x : objs)
      for (const auto& y : objs)
        for (const auto& z : objs) expected.push_back("(" + schema + " " + x + " " + y + " " + z + ")");
  for (const auto& x : objs) expected.push_back("(fix " + x + ")");
  expected.push_back("(break)");
  EXPECT_EQ(m->action_names(), expected);

  // in the initial state: jump a * *, jumpor a * * and break
  const auto s0 = m->initial_state();
  ASSERT_EQ(m->num_actions(s0), 9u + 9u + 1u);
  std::vector<mdp::Outcome> out;
  for (std::size_t a = 0; a < m->num_actions(s0); ++a) {
    const std::string label = m->action_label(s0, a);
    EXPECT_EQ(label, expected[m->action_index(s0, a)]);
    EXPECT_EQ(m->known_action_label(s0, a), label);
    m->outcomes(s0, a, out);
    if (label == "(break)") {
      ASSERT_EQ(out.size(), 2u);
      continue;
    }
    ASSERT_EQ(out.size(), 1u) << label;
    EXPECT_EQ(out[0].probability, 1.0);
    EXPECT_EQ(out[0].cost, 1.0);  // no cost in the file: unit costs
    // "(jump a y z)" goes to {(at y), (visited z)}
    const std::string y(1, label[label.size() - 4]), z(1, label[label.size() - 2]);
    std::set<std::string> atoms;
    for (const auto& t : m->true_atoms(out[0].target)) atoms.insert(t);
    EXPECT_EQ(atoms, (std::set<std::string>{"(at " + y + ")", "(visited " + z + ")"})) << label;
  }
}

TEST(GroundCompact, FlatAndTreeActionsHaveTheSameOutcomes) {
  auto m = teleport();
  const auto ex = explore(*m);
  EXPECT_GT(ex.size(), 10u);
  std::size_t compared = 0;
  for (std::size_t s = 0; s < ex.size(); ++s) {
    for (std::size_t a = 0; a < ex.labels[s].size(); ++a) {
      const std::string& l = ex.labels[s][a];
      if (l.rfind("(jump ", 0) != 0) continue;
      const std::string twin = "(jumpor " + l.substr(6);
      const auto it = std::find(ex.labels[s].begin(), ex.labels[s].end(), twin);
      ASSERT_NE(it, ex.labels[s].end()) << twin << " not applicable where " << l << " is";
      const auto& x = ex.actions[s][a];
      const auto& y = ex.actions[s][static_cast<std::size_t>(it - ex.labels[s].begin())];
      ASSERT_EQ(x.size(), y.size()) << l;
      for (std::size_t k = 0; k < x.size(); ++k) {
        EXPECT_EQ(x[k].target, y[k].target) << l;
        EXPECT_EQ(x[k].probability, y[k].probability) << l;
        EXPECT_EQ(x[k].cost, y[k].cost) << l;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 30u);
}

TEST(GroundCompact, ErrorsNameTheGroundAction) {
  // labels are made on demand: the errors that name an action still do, with its arguments
  const std::string dom = R"(
(define (domain d)
  (:requirements :typing :probabilistic-effects)
  (:types pos)
  (:predicates (at ?p - pos) (p1) (p2) (p3))
  (:action go
    :parameters (?from ?to - pos)
    :precondition (at ?from)
    :effect (and (not (at ?from)) (at ?to)
                 (probabilistic 1/999999999999999989 (p1))
                 (probabilistic 1/999999999999999877 (p2))
                 (probabilistic 1/99999999999999997 (p3)))))
)";
  const std::string prob = R"(
(define (problem q) (:domain d) (:objects a b - pos) (:init (at a)) (:goal (and (p1) (p2) (p3)))))";
  auto m = testing::ground_text(dom, prob);
  const auto s0 = m->initial_state();
  ASSERT_EQ(m->num_actions(s0), 2u);
  std::vector<mdp::Outcome> out;
  try {
    m->outcomes(s0, 1, out);  // the product of the three denominators does not fit 128 bits
    FAIL() << "expected std::overflow_error";
  } catch (const std::overflow_error& e) {
    EXPECT_NE(std::string(e.what()).find("overflows 128 bits in (go a b)"), std::string::npos) << e.what();
  }
  const std::string bad = R"(
(define (domain d)
  (:requirements :typing :rewards)
  (:types pos)
  (:predicates (at ?p - pos))
  (:action go
    :parameters (?from ?to - pos)
    :precondition (at ?from)
    :effect (and (not (at ?from)) (at ?to) (decrease (reward) (/ 1 0)))))
)";
  try {
    testing::ground_text(bad, R"((define (problem q) (:domain d) (:objects a b - pos) (:init (at a)) (:goal (at b))))");
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("division by zero (in action (go a a))"), std::string::npos) << e.what();
  }
}

TEST(GroundCompact, MemoryLimitStopsGroundingWithAClearError) {
  GroundOptions o;
  o.memory_limit_bytes = 4u << 20;  // rectangle-tireworld p13 needs ~100 MB (810k ghostTeleport actions)
  try {
    ground_files({"ippc/ippc2008-rectangle-tireworld/domain.pddl",
                  "ippc/ippc2008-rectangle-tireworld/p13-x30-y30-h8-v8-u100-s13.pddl"},
                 o);
    FAIL() << "expected GroundingMemoryExceeded";
  } catch (const GroundingMemoryExceeded& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.limit_bytes, 4u << 20);
    EXPECT_GT(e.estimated_bytes, e.limit_bytes);
    EXPECT_LT(e.estimated_bytes, e.limit_bytes + (1u << 16));  // stopped as soon as it went over
    EXPECT_EQ(e.stage, "instantiating the actions");
    EXPECT_GT(e.ground_actions, 0u);
    EXPECT_NE(what.find("rect-30-30-8-8-13"), std::string::npos) << what;
    EXPECT_NE(what.find("memory limit of 4194304 bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("estimated at " + std::to_string(e.estimated_bytes) + " bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("instantiating the actions"), std::string::npos) << what;
    EXPECT_NE(what.find("memory_limit_bytes"), std::string::npos) << what;
  }
  // it is a GroundingBudgetExceeded, as the time budget
  EXPECT_THROW(ground_files({"ippc/ippc2008-rectangle-tireworld/domain.pddl",
                             "ippc/ippc2008-rectangle-tireworld/p13-x30-y30-h8-v8-u100-s13.pddl"},
                            o),
               GroundingBudgetExceeded);
}

TEST(GroundCompact, MemoryLimitThatIsNotReachedChangesNothing) {
  GroundOptions o;
  o.memory_limit_bytes = 4u << 20;
  auto limited = teleport(o);
  auto unlimited = teleport();
  EXPECT_EQ(limited->action_names(), unlimited->action_names());
  const auto a = explore(*limited), b = explore(*unlimited);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.labels, b.labels);
  auto seed = testing::seed("6states", o);
  EXPECT_EQ(explore(*seed).size(), explore(*testing::seed("6states")).size());
}

TEST(GroundCompact, MemoryLimitIsValidated) {
  GroundOptions o;
  o.memory_limit_bytes = 1000;  // surely a mistake (kB or MB given as bytes)
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_THROW(teleport(o), std::invalid_argument);
  o.memory_limit_bytes = 1u << 20;
  EXPECT_NO_THROW(o.validate());
  o.memory_limit_bytes = 0;
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace riskplan::ppddl
