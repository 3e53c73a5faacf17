// Successor distributions, costs and errors of grounding on small hand-made tasks.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "test_ground_util.hpp"

namespace riskplan::ppddl {
namespace {

using testing::explore;
using testing::ground_text;

// The distribution of the only applicable action with label @p label in the initial state, as
// {sorted true atoms -> (probability, cost)}.
std::map<std::string, std::pair<double, double>> dist(GroundModel& m, const std::string& label) {
  const auto s = m.initial_state();
  std::map<std::string, std::pair<double, double>> out;
  std::vector<mdp::Outcome> outs;
  for (std::size_t a = 0; a < m.num_actions(s); ++a) {
    if (m.action_label(s, a) != label) continue;
    m.outcomes(s, a, outs);
    for (const auto& o : outs) {
      auto atoms = m.true_atoms(o.target);
      std::sort(atoms.begin(), atoms.end());
      std::string key;
      for (const auto& x : atoms) key += (key.empty() ? "" : " ") + x;
      EXPECT_EQ(out.count(key), 0u) << "unmerged successor " << key;
      out[key] = {o.probability, o.cost};
    }
    return out;
  }
  ADD_FAILURE() << "no applicable action " << label;
  return out;
}

std::string domain_with(const std::string& preds, const std::string& actions, const std::string& extra = "") {
  return "(define (domain t) (:requirements :adl :probabilistic-effects :rewards) " + extra + " (:predicates " +
         preds + ") " + actions + ")";
}

std::string problem_with(const std::string& init, const std::string& goal, const std::string& extra = "") {
  return "(define (problem p) (:domain t) " + extra + " (:init " + init + ") (:goal " + goal + "))";
}

TEST(GroundSemantics, IndependentProbabilisticEffectsMultiply) {
  auto m = ground_text(domain_with("(a) (b)", "(:action go :effect (and (probabilistic 1/2 (a)) (probabilistic 1/3 (b))))"),
                       problem_with("", "(and (a) (b))"));
  auto d = dist(*m, "(go)");
  ASSERT_EQ(d.size(), 4u);
  EXPECT_DOUBLE_EQ(d["(a) (b)"].first, 1.0 / 6);
  EXPECT_DOUBLE_EQ(d["(a)"].first, 1.0 / 3);
  EXPECT_DOUBLE_EQ(d["(b)"].first, 1.0 / 6);
  EXPECT_DOUBLE_EQ(d[""].first, 1.0 / 3);
  EXPECT_DOUBLE_EQ(d["(a) (b)"].second, 1.0);  // no costs in the file: unit costs
  EXPECT_TRUE(m->stats().unit_costs);
}

TEST(GroundSemantics, RemainderMassIsNoChange) {
  auto m = ground_text(domain_with("(a) (b) (c)", "(:action go :precondition (c) :effect (probabilistic 0.2 (a) 0.3 (and (b) (not (c)))))"),
                       problem_with("(c)", "(and (a) (b))"));
  auto d = dist(*m, "(go)");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d["(a) (c)"].first, 0.2);
  EXPECT_DOUBLE_EQ(d["(b)"].first, 0.3);
  EXPECT_DOUBLE_EQ(d["(c)"].first, 0.5);  // unchanged: a self-loop outcome
}

TEST(GroundSemantics, EqualSuccessorsAreMerged) {
  auto m = ground_text(domain_with("(a) (b)", "(:action go :effect (probabilistic 1/4 (a) 1/4 (a) 1/2 (b)))"),
                       problem_with("", "(and (a) (b))"));
  auto d = dist(*m, "(go)");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d["(a)"].first, 0.5);
  EXPECT_DOUBLE_EQ(d["(b)"].first, 0.5);
}

TEST(GroundSemantics, ConditionsAreEvaluatedInThePreState) {
  // p is deleted and q added by the same action: (when (p) r) still fires (p held before), and
  // (when (q) s) does not (q did not hold before)
  auto m = ground_text(
      domain_with("(p) (q) (r) (s)", "(:action go :precondition (p) :effect (and (not (p)) (q) (when (p) (r)) (when (q) (s))))"),
      problem_with("(p)", "(and (r) (s) (q) (not (p)))"));
  auto d = dist(*m, "(go)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.begin()->first, "(q) (r)");
}

TEST(GroundSemantics, DeletesBeforeAdds) {
  auto m = ground_text(
      domain_with("(p) (q) (g)", "(:action go :precondition (q) :effect (and (not (p)) (not (q)) (probabilistic 1/2 (p)) (when (q) (q))))"
                                 " (:action fin :precondition (and (p) (q)) :effect (g))"),
      problem_with("(p) (q)", "(and (g) (p) (q))"));
  auto d = dist(*m, "(go)");
  // q deleted and re-added (conditionally, condition true before): stays; p deleted, re-added
  // with probability 1/2
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d["(p) (q)"].first, 0.5);
  EXPECT_DOUBLE_EQ(d["(q)"].first, 0.5);
}

TEST(GroundSemantics, QuantifiersEitherAndEquality) {
  const std::string domain = R"(
(define (domain t)
  (:requirements :adl :probabilistic-effects)
  (:types animal - object cat dog - animal car)
  (:predicates (fed ?a - animal) (washed ?c - car) (pet ?x - animal) (ready))
  (:action feed-all :parameters ()
     :precondition (exists (?c - car) (washed ?c))
     :effect (forall (?a - animal) (fed ?a)))
  (:action wash :parameters (?c - car) :precondition (not (washed ?c)) :effect (washed ?c))
  (:action check :parameters (?x ?y - (either cat dog))
     :precondition (and (not (= ?x ?y)) (forall (?a - animal) (imply (pet ?a) (fed ?a))))
     :effect (ready)))
)";
  const std::string problem = R"(
(define (problem p) (:domain t)
  (:objects tom - cat rex - dog beetle - car)
  (:init (pet tom) (pet rex))
  (:goal (ready)))
)";
  auto m = ground_text(domain, problem);
  auto s0 = m->initial_state();
  std::set<std::string> labels;
  for (std::size_t a = 0; a < m->num_actions(s0); ++a) labels.insert(m->action_label(s0, a));
  EXPECT_EQ(labels, (std::set<std::string>{"(wash beetle)"}));  // feed-all needs a washed car
  auto names = m->action_names();
  std::set<std::string> all(names.begin(), names.end());
  EXPECT_TRUE(all.count("(check tom rex)"));
  EXPECT_TRUE(all.count("(check rex tom)"));
  EXPECT_FALSE(all.count("(check tom tom)"));  // equality folded statically
  EXPECT_FALSE(all.count("(wash tom)"));       // typing
  auto ex = explore(*m);
  auto cost = testing::min_expected_cost(ex);
  EXPECT_DOUBLE_EQ(cost[0], 3.0);  // wash, feed-all, check
  // the forall effect fed both animals, not the car
  std::vector<mdp::Outcome> outs;
  m->outcomes(0, 0, outs);
  ASSERT_EQ(outs.size(), 1u);
  const auto s1 = outs[0].target;
  m->outcomes(s1, 0, outs);
  ASSERT_EQ(m->action_label(s1, 0), "(feed-all)");
  auto atoms = m->true_atoms(outs[0].target);
  EXPECT_EQ(std::set<std::string>(atoms.begin(), atoms.end()),
            (std::set<std::string>{"(fed tom)", "(fed rex)", "(washed beetle)"}));
}

TEST(GroundSemantics, GoalStatesAreAbsorbingAndDeadEndsHaveNoActions) {
  auto m = ground_text(domain_with("(a) (b) (dead)", "(:action go :precondition (not (dead)) :effect (probabilistic 1/2 (a) 1/2 (dead)))"),
                       problem_with("", "(a)"));
  auto ex = explore(*m);
  ASSERT_EQ(ex.size(), 3u);
  std::size_t goals = 0, dead = 0;
  for (mdp::StateId s = 0; s < ex.size(); ++s) {
    if (ex.goal[s]) {
      ++goals;
      EXPECT_EQ(m->num_actions(s), 0u);
    } else if (ex.actions[s].empty()) {
      ++dead;
      EXPECT_EQ(m->state_label(s), "(dead)");
    }
  }
  EXPECT_EQ(goals, 1u);
  EXPECT_EQ(dead, 1u);
  // goal true initially: the initial state is absorbing
  auto g = ground_text(domain_with("(a) (dead)", "(:action go :precondition (not (dead)) :effect (dead))"),
                       problem_with("(a)", "(a)"));
  EXPECT_TRUE(g->is_goal(g->initial_state()));
  EXPECT_EQ(g->num_actions(0), 0u);
}

TEST(GroundSemantics, RewardsGiveOutcomeDependentCosts) {
  auto m = ground_text(
      domain_with("(a) (b)",
                  "(:action go :precondition (not (a)) :effect (and (a) (decrease (reward) 3) "
                  "(probabilistic 1/4 (and (b) (increase (reward) 1)))))"),
      problem_with("", "(and (a) (b))", "") + "");
  auto d = dist(*m, "(go)");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d["(a) (b)"].first, 0.25);
  EXPECT_DOUBLE_EQ(d["(a) (b)"].second, 2.0);  // -(-3 + 1)
  EXPECT_DOUBLE_EQ(d["(a)"].second, 3.0);
  EXPECT_TRUE(m->stats().reward_costs);
  EXPECT_FALSE(m->stats().unit_costs);
  GroundOptions unit;
  unit.costs = CostModel::Unit;
  auto u = ground_text(domain_with("(a) (b)",
                                   "(:action go :precondition (not (a)) :effect (and (a) (decrease (reward) 3) "
                                   "(probabilistic 1/4 (and (b) (increase (reward) 1)))))"),
                       problem_with("", "(and (a) (b))"), unit);
  for (const auto& [k, v] : dist(*u, "(go)")) EXPECT_DOUBLE_EQ(v.second, 1.0) << k;
}

TEST(GroundSemantics, MinTransitionCostIsTheCheapestOutcome) {
  // go: 3, or 3 - 1 = 2 on its 1/4 branch; pay: 4, or 5 where (a) holds. A search bounds
  // unevaluated states by the cheapest (mdp::ImplicitModel::min_transition_cost).
  const std::string d = domain_with("(a) (b) (c)",
                                    "(:action go :precondition (not (a)) :effect (and (a) (decrease (reward) 3) "
                                    "(probabilistic 1/4 (and (b) (increase (reward) 1)))))"
                                    " (:action pay :effect (and (c) (decrease (reward) 4) (when (a) (decrease (reward) 1))))");
  auto m = ground_text(d, problem_with("", "(and (a) (b) (c))"));
  EXPECT_DOUBLE_EQ(m->min_transition_cost(), 2.0);
  // Every outcome of the explored model costs at least that, and one costs exactly that.
  const auto ex = testing::explore(*m);
  double cheapest = 1e300;
  for (const auto& state : ex.actions)
    for (const auto& outcomes : state)
      for (const auto& o : outcomes) {
        EXPECT_GE(o.cost, 2.0);
        cheapest = std::min(cheapest, o.cost);
      }
  EXPECT_DOUBLE_EQ(cheapest, 2.0);
  GroundOptions unit;
  unit.costs = CostModel::Unit;
  EXPECT_DOUBLE_EQ(ground_text(d, problem_with("", "(and (a) (b) (c))"), unit)->min_transition_cost(), 1.0);
  // A reward larger than the cost: negative.
  auto r = ground_text(domain_with("(a) (b)", "(:action go :precondition (not (a)) :effect (and (a) (decrease (reward) 3) "
                                              "(probabilistic 1/4 (and (b) (increase (reward) 5)))))"),
                       problem_with("", "(and (a) (b))"));
  EXPECT_DOUBLE_EQ(r->min_transition_cost(), -2.0);
}

TEST(GroundSemantics, SameSuccessorDifferentCostsStaySeparate) {
  auto m = ground_text(domain_with("(a)", "(:action go :effect (and (a) (probabilistic 1/2 (decrease (reward) 1) 1/2 (decrease (reward) 5))))"),
                       problem_with("", "(a)"));
  const auto s = m->initial_state();
  std::vector<mdp::Outcome> outs;
  m->outcomes(s, 0, outs);
  ASSERT_EQ(outs.size(), 2u);
  EXPECT_EQ(outs[0].target, outs[1].target);
  EXPECT_DOUBLE_EQ(outs[0].probability + outs[1].probability, 1.0);
  EXPECT_DOUBLE_EQ(outs[0].cost + outs[1].cost, 6.0);
}

TEST(GroundSemantics, TotalCostMetricAndGoalReward) {
  const std::string domain = R"(
(define (domain t) (:requirements :strips :action-costs :rewards)
  (:predicates (a) (b))
  (:functions (total-cost) (price))
  (:action buy :parameters () :precondition () :effect (and (a) (increase (total-cost) (price)) (decrease (reward) 100))))
)";
  auto m = ground_text(domain, "(define (problem p) (:domain t) (:init (= (price) 7)) (:goal (a)) (:goal-reward 50) "
                               "(:metric minimize (total-cost)))");
  EXPECT_TRUE(m->stats().total_cost_costs);
  EXPECT_DOUBLE_EQ(m->stats().goal_reward, 50.0);
  auto d = dist(*m, "(buy)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_DOUBLE_EQ(d.begin()->second.second, 7.0);  // goal reward not in the transition cost
}

TEST(GroundSemantics, RelevanceDropsUnreadAtomsAndUselessActions) {
  const std::string d = domain_with("(a) (log) (g)",
                                    "(:action write :effect (log)) (:action go :precondition (not (a)) :effect (and (a) (log)))"
                                    " (:action finish :precondition (a) :effect (g))");
  auto with = ground_text(d, problem_with("", "(g)"));
  EXPECT_EQ(with->atom_names(), (std::vector<std::string>{"(a)", "(g)"}));
  EXPECT_EQ(with->stats().relevant_actions, 2u);  // write only changes (log), which nothing reads
  EXPECT_EQ(with->stats().ground_actions, 3u);
  GroundOptions off;
  off.relevance_analysis = false;
  auto without = ground_text(d, problem_with("", "(g)"), off);
  EXPECT_EQ(without->atom_names().size(), 3u);
  EXPECT_EQ(without->stats().relevant_actions, 3u);
  EXPECT_EQ(testing::count_states(*with), 3u);
  EXPECT_EQ(testing::count_states(*without), 4u);  // {}, {log}, {a log}, {a log g}
}

// ---- errors ---------------------------------------------------------------------------------

Domain tiny_domain() {
  Domain d;
  d.name = "t";
  Predicate p;
  p.name = "p";
  p.parameters.push_back(TypedName{"?x", {}, {}});
  d.predicates.push_back(p);
  return d;
}

TEST(GroundErrors, UnboundVariableNamesTheAction) {
  Domain d = tiny_domain();
  Action a;
  a.name = "bad";
  a.effect.kind = Effect::Kind::Add;
  a.effect.atom.predicate = "p";
  a.effect.atom.args.push_back(Term{"?y"});
  d.actions.push_back(a);
  Problem pr;
  pr.name = "x";
  pr.objects.push_back(TypedName{"o", {}, {}});
  pr.goal.kind = Condition::Kind::Atom;
  pr.goal.atom.predicate = "p";
  pr.goal.atom.args.push_back(Term{"o"});
  try {
    ground(d, pr);
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("?y"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(bad)"), std::string::npos) << e.what();
  }
}

TEST(GroundErrors, RationalOverflowThrows) {
  // 20 independent effects with probabilities 1/p for distinct large primes overflow 128 bits
  Domain d;
  d.name = "t";
  Action a;
  a.name = "many";
  const std::int64_t primes[] = {1000003, 1000033, 1000037, 1000039, 1000081, 1000099, 1000117, 1000121,
                                 1000133, 1000151, 1000159, 1000171, 1000183, 1000187, 1000193, 1000199};
  Condition goal;
  goal.kind = Condition::Kind::And;
  for (std::size_t i = 0; i < std::size(primes); ++i) {
    Predicate p;
    p.name = "q" + std::to_string(i);
    d.predicates.push_back(p);
    Effect add;
    add.kind = Effect::Kind::Add;
    add.atom.predicate = p.name;
    Effect prob;
    prob.kind = Effect::Kind::Probabilistic;
    prob.children.push_back(add);
    prob.probabilities.push_back(Rational{1, primes[i]});
    a.effect.children.push_back(prob);
    Condition c;
    c.kind = Condition::Kind::Atom;
    c.atom.predicate = p.name;
    goal.children.push_back(c);
  }
  d.actions.push_back(a);
  Problem pr;
  pr.name = "x";
  pr.goal = goal;
  auto m = ground(d, pr);
  std::vector<mdp::Outcome> outs;
  const auto s = m->initial_state();
  ASSERT_EQ(m->num_actions(s), 1u);
  try {
    m->outcomes(s, 0, outs);
    FAIL() << "expected overflow";
  } catch (const std::overflow_error& e) {
    EXPECT_NE(std::string(e.what()).find("(many)"), std::string::npos) << e.what();
  }
}

TEST(GroundErrors, ProbabilitiesAboveOneAndBadOptions) {
  Domain d = tiny_domain();
  Action a;
  a.name = "over";
  Effect add;
  add.kind = Effect::Kind::Add;
  add.atom.predicate = "p";
  add.atom.args.push_back(Term{"o"});
  a.effect.kind = Effect::Kind::Probabilistic;
  a.effect.children = {add, add};
  a.effect.probabilities = {Rational{2, 3}, Rational{1, 2}};
  d.actions.push_back(a);
  Problem pr;
  pr.name = "x";
  pr.objects.push_back(TypedName{"o", {}, {}});
  pr.goal.kind = Condition::Kind::Atom;
  pr.goal.atom = add.atom;
  EXPECT_THROW(ground(d, pr), ParseError);
  GroundOptions bad;
  bad.state_limit = 0;
  try {
    bad.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("state_limit"), std::string::npos);
  }
}

}  // namespace
}  // namespace riskplan::ppddl
