// The writer prints PPDDL that reads back into a same() AST, with exact numbers.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "riskplan/ppddl/parser.hpp"
#include "riskplan/ppddl/writer.hpp"

using namespace riskplan::ppddl;

namespace {

Atom atom(std::string p, std::vector<std::string> args) {
  Atom a;
  a.predicate = std::move(p);
  for (std::string& s : args) a.args.push_back(Term{std::move(s)});
  return a;
}
Condition cond_atom(std::string p, std::vector<std::string> args) {
  Condition c;
  c.kind = Condition::Kind::Atom;
  c.atom = atom(std::move(p), std::move(args));
  return c;
}
Condition cond(Condition::Kind k, std::vector<Condition> children) {
  Condition c;
  c.kind = k;
  c.children = std::move(children);
  return c;
}
Effect eff_atom(Effect::Kind k, std::string p, std::vector<std::string> args) {
  Effect e;
  e.kind = k;
  e.atom = atom(std::move(p), std::move(args));
  return e;
}
Effect eff(Effect::Kind k, std::vector<Effect> children) {
  Effect e;
  e.kind = k;
  e.children = std::move(children);
  return e;
}
NumericExpr num(std::int64_t n, std::int64_t d = 1) {
  NumericExpr e;
  e.kind = NumericExpr::Kind::Number;
  e.value = Rational{n, d};
  return e;
}
TypedName typed(std::string n, std::vector<std::string> types = {}) { return TypedName{std::move(n), std::move(types), {}}; }

/// A domain built in code (no source locations) using every construct the writer knows.
Domain make_domain() {
  Domain d;
  d.name = "all-features";
  d.requirements = {"typing", "adl", "probabilistic-effects", "rewards", "fluents"};
  d.types = {typed("vehicle"), typed("car", {"vehicle"}), typed("truck", {"vehicle"}), typed("place")};
  d.constants = {typed("depot", {"place"}), typed("anything")};
  d.predicates.push_back(Predicate{"at", {typed("?v", {"vehicle"}), typed("?p", {"place"})}, {}});
  d.predicates.push_back(Predicate{"road", {typed("?a", {"place"}), typed("?b", {"place"})}, {}});
  d.predicates.push_back(Predicate{"flat", {typed("?x", {"car", "truck"})}, {}});
  d.predicates.push_back(Predicate{"broken", {}, {}});
  d.functions.push_back(Predicate{"distance", {typed("?a", {"place"}), typed("?b", {"place"})}, {}});

  Action go;
  go.name = "go";
  go.parameters = {typed("?v", {"car", "truck"}), typed("?from", {"place"}), typed("?to", {"place"}), typed("?o")};
  Condition eq;
  eq.kind = Condition::Kind::Equal;
  eq.terms = {Term{"?from"}, Term{"?to"}};
  Condition ex = cond(Condition::Kind::Exists, {cond_atom("road", {"?x", "?to"})});
  ex.variables = {typed("?x", {"place"})};
  Condition fa = cond(Condition::Kind::Forall, {cond(Condition::Kind::Imply, {cond_atom("at", {"?w", "?to"}), cond_atom("broken", {})})});
  fa.variables = {typed("?w", {"vehicle"})};
  go.precondition = cond(Condition::Kind::And,
                         {cond_atom("at", {"?v", "?from"}), cond(Condition::Kind::Not, {eq}),
                          cond(Condition::Kind::Or, {cond_atom("road", {"?from", "?to"}), ex}), fa,
                          cond(Condition::Kind::Not, {cond_atom("at", {"?v", "depot"})})});
  Effect move = eff(Effect::Kind::And, {eff_atom(Effect::Kind::Delete, "at", {"?v", "?from"}), eff_atom(Effect::Kind::Add, "at", {"?v", "?to"})});
  Effect prob = eff(Effect::Kind::Probabilistic, {move, eff_atom(Effect::Kind::Add, "flat", {"?v"}), eff(Effect::Kind::And, {})});
  prob.probabilities = {Rational{2, 3}, Rational{1, 7}, Rational{0, 1}};
  Effect when = eff(Effect::Kind::When, {eff_atom(Effect::Kind::Add, "broken", {})});
  when.condition = cond_atom("flat", {"?v"});
  Effect all = eff(Effect::Kind::Forall, {eff_atom(Effect::Kind::Delete, "road", {"?y", "?to"})});
  all.variables = {typed("?y", {"place"})};
  Effect cost = eff_atom(Effect::Kind::Decrease, "reward", {});
  NumericExpr dist;
  dist.kind = NumericExpr::Kind::Fluent;
  dist.fluent = atom("distance", {"?from", "?to"});
  NumericExpr neg;
  neg.kind = NumericExpr::Kind::Neg;
  neg.children = {num(-5, 2)};
  NumericExpr sum;
  sum.kind = NumericExpr::Kind::Add;
  sum.children = {dist, neg, num(3)};
  NumericExpr quot;
  quot.kind = NumericExpr::Kind::Div;
  quot.children = {sum, num(4)};
  cost.amount = quot;
  Effect assign = eff_atom(Effect::Kind::Assign, "distance", {"?from", "?to"});
  NumericExpr prod;
  prod.kind = NumericExpr::Kind::Mul;
  NumericExpr diff;
  diff.kind = NumericExpr::Kind::Sub;
  diff.children = {dist, num(1)};
  prod.children = {diff, num(1, 3)};
  assign.amount = prod;
  Effect gain = eff_atom(Effect::Kind::Increase, "reward", {});
  gain.amount = num(1000000007, 3);
  go.effect = eff(Effect::Kind::And, {prob, when, all, cost, assign, gain});
  d.actions.push_back(go);

  Action idle;  // no parameters, no precondition, no effect
  idle.name = "idle";
  idle.precondition.kind = Condition::Kind::True;
  d.actions.push_back(idle);
  return d;
}

Problem make_problem() {
  Problem p;
  p.name = "p1";
  p.domain_name = "all-features";
  p.objects = {typed("c1", {"car"}), typed("c2", {"car"}), typed("t1", {"truck"}), typed("home", {"place"}),
               typed("away", {"place"}), typed("thing")};
  p.init = {atom("at", {"c1", "home"}), atom("road", {"home", "away"}), atom("broken", {})};
  p.init_fluents = {FluentValue{atom("distance", {"home", "away"}), Rational{7, 2}}};
  p.goal = cond(Condition::Kind::And, {cond_atom("at", {"c1", "away"}), cond(Condition::Kind::Not, {cond_atom("flat", {"c1"})})});
  p.goal_reward = Rational{500, 1};
  p.metric.kind = Metric::Kind::MaximizeReward;
  return p;
}

TEST(Writer, RoundTripOfEveryConstruct) {
  const Domain d = make_domain();
  const Problem p = make_problem();
  const std::string dt = write_domain(d);
  const std::string pt = write_problem(p);
  ParsedTask t;
  ASSERT_NO_THROW(t = parse_sources({{"d", dt}, {"p", pt}})) << dt << pt;
  EXPECT_TRUE(same(d, t.domain)) << dt;
  EXPECT_TRUE(same(p, t.problem)) << pt;
  EXPECT_TRUE(t.warnings.empty());
  // An untyped name is written `- object` so it does not take the type of what follows.
  EXPECT_NE(dt.find("anything - object"), std::string::npos) << dt;
  EXPECT_NE(dt.find("?o - object"), std::string::npos) << dt;
  EXPECT_NE(dt.find("(either car truck)"), std::string::npos) << dt;
}

TEST(Writer, RationalsAreExact) {
  const std::string dt = write_domain(make_domain());
  EXPECT_NE(dt.find("2/3 (and (not (at ?v ?from)) (at ?v ?to))"), std::string::npos) << dt;
  EXPECT_NE(dt.find("1/7 (flat ?v)"), std::string::npos) << dt;
  EXPECT_NE(dt.find("(- -5/2)"), std::string::npos) << dt;
  EXPECT_NE(dt.find("(increase (reward) 1000000007/3)"), std::string::npos) << dt;
  const std::string pt = write_problem(make_problem());
  EXPECT_NE(pt.find("(= (distance home away) 7/2)"), std::string::npos) << pt;
  EXPECT_NE(pt.find("(:goal-reward 500)"), std::string::npos) << pt;
  ParsedTask t = parse_sources({{"d", dt}, {"p", pt}});
  EXPECT_EQ(t.domain.actions[0].effect.children[0].probabilities[0], (Rational{2, 3}));
  EXPECT_EQ(t.problem.init_fluents[0].value, (Rational{7, 2}));
}

TEST(Writer, ReadableLayout) {
  const std::string dt = write_domain(make_domain());
  EXPECT_EQ(dt.rfind("(define (domain all-features)\n  (:requirements :typing :adl", 0), 0u) << dt;
  EXPECT_NE(dt.find("\n  (:action go\n    :parameters ("), std::string::npos) << dt;
  EXPECT_NE(dt.find("\n    :precondition\n      (and"), std::string::npos) << dt;
  // Several probabilistic outcomes go on their own lines.
  EXPECT_NE(dt.find("(probabilistic\n"), std::string::npos) << dt;
  // The action without precondition gets none, and an empty effect.
  EXPECT_NE(dt.find("(:action idle\n    :parameters ()\n    :effect\n      (and))"), std::string::npos) << dt;
  for (std::size_t start = 0, end; start < dt.size(); start = end + 1) {
    end = dt.find('\n', start);
    if (end == std::string::npos) end = dt.size();
    EXPECT_LE(end - start, 110u) << dt.substr(start, end - start);
  }
}

TEST(Writer, MetricsAndGoals) {
  const Domain d = make_domain();
  Problem p = make_problem();
  for (Metric::Kind k : {Metric::Kind::None, Metric::Kind::MinimizeTotalCost, Metric::Kind::MaximizeGoalAchieved}) {
    p.metric.kind = k;
    ParsedTask t = parse_sources({{"d", write_domain(d)}, {"p", write_problem(p)}});
    EXPECT_EQ(t.problem.metric.kind, k);
  }
  p.metric.kind = Metric::Kind::Other;
  p.metric.text = "minimize (distance home away)";
  ParsedTask t = parse_sources({{"d", write_domain(d)}, {"p", write_problem(p)}});
  EXPECT_TRUE(same(p, t.problem)) << write_problem(p);
  // No goal at all (Kind::True) and no goal reward.
  p.goal = Condition{};
  p.goal_reward.reset();
  t = parse_sources({{"d", write_domain(d)}, {"p", write_problem(p)}});
  EXPECT_TRUE(same(p, t.problem)) << write_problem(p);
  EXPECT_EQ(write_problem(p).find(":goal"), std::string::npos);
}

TEST(Writer, CommentLinesReadAsNothing) {
  EXPECT_EQ(write_comment("one line"), "; one line\n");
  EXPECT_EQ(write_comment("a\n\n(define (domain x))\n"), "; a\n;\n; (define (domain x))\n;\n");
  EXPECT_EQ(write_comment(""), ";\n");
  const Domain d = make_domain();
  const Problem p = make_problem();
  const std::string header = write_comment("made by a test\n(define (domain other))");
  ParsedTask t = parse_sources({{"d", header + write_domain(d)}, {"p", header + write_problem(p)}});
  EXPECT_TRUE(same(d, t.domain));
  EXPECT_TRUE(same(p, t.problem));
  EXPECT_TRUE(t.warnings.empty());
}

TEST(Writer, LongFormulasAreBrokenAndStillRead) {
  Domain d = make_domain();
  Condition big;
  big.kind = Condition::Kind::And;
  for (int i = 0; i < 60; ++i) big.children.push_back(cond_atom("road", {"?from", "?to"}));
  d.actions[0].precondition = big;
  const std::string dt = write_domain(d);
  ParsedTask t = parse_sources({{"d", dt}, {"p", write_problem(make_problem())}});
  EXPECT_TRUE(same(d, t.domain));
  EXPECT_GT(std::count(dt.begin(), dt.end(), '\n'), 60);
}

}  // namespace
