// Sloppy input of the real files that must be read (with a warning), exact numbers, the lexer.

#include <gtest/gtest.h>

#include <string>

#include "riskplan/ppddl/parser.hpp"
#include "test_parser_util.hpp"

using namespace riskplan::ppddl;
using riskplan::ppddl::testing::count_warnings;
using riskplan::ppddl::testing::position_of;

namespace {

const std::string kSonarDomain = R"((define (domain sonarAUV)
    (:requirements :typing :strips :probabilistic-effects :typing)
    (:types
        waypoint robot robotPart - object
        sonar0 sonar1- robotPart
    )
    (:predicates (at ?auv - robot ?wp - waypoint) (outOfRangeSonar0 ?part - sonar0) (inspected ?wp - waypoint))
    (:action obstacle-avoidance
        :parameters (?AUV - robot ?wp - waypoint)
        :precondition (and (at ?auv ?wp) (not (outOfRangeSonar0 SSSsonar0)))
        :effect (probabilistic 0.9 (inspected ?wp))))
)";

const std::string kSonarProblem = R"((define (problem P)
    (:domain SONARauv)
    (:objects auv - robot SSSsonar0 - sonar0 a b - waypoint)
    (:init (at auv a) (AT auv a))
    (:goal
        (at auv b)
        (inspected a)
    ))
)";

TEST(ParserQuirks, SonarSeedQuirks) {
  ParsedTask t = parse_sources({{"d.pddl", kSonarDomain}, {"p.pddl", kSonarProblem}});
  // `sonar1- robotPart` is `sonar1 - robotPart`.
  ASSERT_EQ(t.domain.types.size(), 5u);
  EXPECT_EQ(t.domain.types[3].name, "sonar0");
  EXPECT_EQ(t.domain.types[3].types, std::vector<std::string>{"robotpart"});
  EXPECT_EQ(t.domain.types[4].name, "sonar1");
  EXPECT_EQ(t.domain.types[4].types, std::vector<std::string>{"robotpart"});
  EXPECT_TRUE(t.domain.types[0].types.empty());  // `- object` is stored as no type
  ASSERT_EQ(count_warnings(t, "missing space before '-' in 'sonar1-'"), 1u);
  for (const Diagnostic& d : t.warnings) {
    if (d.message.find("sonar1-") != std::string::npos) {
      EXPECT_EQ(d.location.file, "d.pddl");
      EXPECT_EQ(d.location.line, 5);
      EXPECT_EQ(d.location.column, 16);
      EXPECT_EQ(d.str().rfind("d.pddl:5:16: warning: missing space", 0), 0u) << d.str();
    }
  }
  // The constant used in the domain is only a problem object: accepted, warned once.
  EXPECT_EQ(count_warnings(t, "constant 'ssssonar0' is not declared in the domain"), 1u);
  // The goal lists two formulas without `and`: their conjunction, not just the first.
  ASSERT_EQ(t.problem.goal.kind, Condition::Kind::And);
  ASSERT_EQ(t.problem.goal.children.size(), 2u);
  EXPECT_EQ(t.problem.goal.children[0].atom.predicate, "at");
  EXPECT_EQ(t.problem.goal.children[1].atom.predicate, "inspected");
  EXPECT_EQ(count_warnings(t, "':goal' lists 2 formulas without 'and'"), 1u);
  // Duplicate requirement flags, case-insensitive duplicate init atoms.
  EXPECT_EQ(t.domain.requirements, (std::vector<std::string>{"typing", "strips", "probabilistic-effects"}));
  EXPECT_EQ(count_warnings(t, "duplicate requirement ':typing'"), 1u);
  EXPECT_EQ(t.problem.init.size(), 1u);
  EXPECT_EQ(count_warnings(t, "duplicate atom '(at auv a)'"), 1u);
  // Names are lower-cased; `?AUV` declared and `?auv` used is one variable.
  EXPECT_EQ(t.domain.name, "sonarauv");
  EXPECT_EQ(t.problem.domain_name, "sonarauv");
  EXPECT_EQ(t.domain.actions[0].parameters[0].name, "?auv");
  EXPECT_EQ(t.domain.predicates[1].name, "outofrangesonar0");
  EXPECT_EQ(t.problem.objects[1].name, "ssssonar0");
  // 0.9 is exact.
  EXPECT_EQ(t.domain.actions[0].effect.probabilities.at(0), (Rational{9, 10}));
  EXPECT_EQ(t.warnings.size(), 5u);
}

// `?x -type` (no space after the dash) is `?x - type`, as mdpsim reads it, in every typed list:
// types, constants, objects, predicate and action parameters, quantified variables.
TEST(ParserQuirks, DashGluedToTheType) {
  const std::string glued = R"((define (domain d)
  (:types zone -object place)
  (:constants base -zone)
  (:predicates (at ?z -zone) (near ?a ?b -place))
  (:action go
    :parameters (?from -zone ?to -zone)
    :precondition (and (at ?from) (forall (?p -place) (near ?p ?p)))
    :effect (and (not (at ?from)) (at ?to))))
(define (problem p) (:domain d) (:objects z1 z2 -zone q -place) (:init (at z1) (near q q)) (:goal (at base)))
)";
  std::string spaced = glued;
  for (std::size_t at = spaced.find(" -"); at != std::string::npos; at = spaced.find(" -", at + 3)) spaced.insert(at + 2, " ");
  const ParsedTask a = parse_sources({{"glued.pddl", glued}});
  const ParsedTask b = parse_sources({{"spaced.pddl", spaced}});
  EXPECT_TRUE(same(a.domain, b.domain));
  EXPECT_TRUE(same(a.problem, b.problem));
  EXPECT_TRUE(b.warnings.empty());
  ASSERT_EQ(a.domain.actions.size(), 1u);
  EXPECT_EQ(a.domain.actions[0].parameters[1].types, std::vector<std::string>{"zone"});
  EXPECT_EQ(a.domain.constants[0].types, std::vector<std::string>{"zone"});
  EXPECT_TRUE(a.domain.types[0].types.empty());  // `zone -object`: object, stored as no type
  EXPECT_EQ(a.problem.objects[2].types, std::vector<std::string>{"place"});
  // one warning per glued dash, at the glued token
  EXPECT_EQ(count_warnings(a, "missing space after '-'"), 9u);
  EXPECT_EQ(count_warnings(a, "missing space after '-' in '-zone'; read as '- zone'"), 5u);
  const auto [line, column] = position_of(glued, "-object");
  bool found = false;
  for (const Diagnostic& d : a.warnings) {
    if (d.message.find("'-object'") == std::string::npos) continue;
    found = true;
    EXPECT_EQ(d.location.line, line);
    EXPECT_EQ(d.location.column, column);
  }
  EXPECT_TRUE(found);
}

TEST(ParserQuirks, ZeroAryAtomWithoutParentheses) {
  const std::string d = R"((define (domain w)
  (:predicates (dead) (p))
  (:action die :precondition (not dead) :effect (and dead (not p))))
)";
  const std::string p = "(define (problem q) (:domain w) (:init p) (:goal (dead)))";
  ParsedTask t = parse_sources({{"d", d}, {"p", p}});
  const Action& a = t.domain.actions.at(0);
  EXPECT_TRUE(a.parameters.empty());
  ASSERT_EQ(a.precondition.kind, Condition::Kind::Not);
  EXPECT_EQ(a.precondition.children.at(0).kind, Condition::Kind::Atom);
  EXPECT_EQ(a.precondition.children.at(0).atom.predicate, "dead");
  ASSERT_EQ(a.effect.children.size(), 2u);
  EXPECT_EQ(a.effect.children[0].kind, Effect::Kind::Add);
  EXPECT_EQ(a.effect.children[0].atom.predicate, "dead");
  EXPECT_TRUE(a.effect.children[0].atom.args.empty());
  EXPECT_EQ(a.effect.children[1].kind, Effect::Kind::Delete);
  EXPECT_EQ(a.effect.children[1].atom.predicate, "p");
  ASSERT_EQ(t.problem.init.size(), 1u);
  EXPECT_EQ(t.problem.init[0].predicate, "p");
  EXPECT_EQ(count_warnings(t, "0-ary atom 'dead' written without parentheses"), 2u);
  EXPECT_EQ(count_warnings(t, "0-ary atom 'p' written without parentheses"), 2u);
  const auto [line, column] = position_of(d, "dead) :effect");
  bool found = false;
  for (const Diagnostic& w : t.warnings) found |= w.location.line == line && w.location.column == column;
  EXPECT_TRUE(found);
}

TEST(ParserQuirks, DomainAndProblemInOneFileEitherOrder) {
  const std::string d = "(define (domain w) (:predicates (p)) (:action a :effect (p)))\n";
  const std::string p = "(define (problem q) (:domain w) (:init) (:goal (p)))\n";
  ParsedTask t1 = parse_sources({{"both", d + p}});
  ParsedTask t2 = parse_sources({{"both", p + d}});
  EXPECT_TRUE(same(t1.domain, t2.domain));
  EXPECT_TRUE(same(t1.problem, t2.problem));
  EXPECT_EQ(t2.domain.location.line, 2);
  EXPECT_TRUE(t1.warnings.empty());
  // An action with neither parameters nor precondition: precondition True, no warning.
  EXPECT_EQ(t1.domain.actions[0].precondition.kind, Condition::Kind::True);
  EXPECT_TRUE(t1.problem.init.empty());
}

TEST(ParserQuirks, RewardsCostsAndMetrics) {
  const std::string d = R"((define (domain r)
  (:requirements :rewards :fluents :action-costs :rewards)
  (:types loc)
  (:predicates (at ?l - loc))
  (:functions (distance ?a ?b - loc) (total-cost) - number)
  (:action go :parameters (?a ?b - loc) :precondition (at ?a)
    :effect (and (not (at ?a)) (at ?b)
                 (increase (total-cost) (+ (distance ?a ?b) (* 2 (- 1/2))))
                 (decrease reward 10)
                 (increase (reward) (/ (distance ?a ?b) 4))
                 (decrease (reward) (- (distance ?b ?a) 3)))))
)";
  const std::string p = R"((define (problem q) (:domain r) (:objects x y - loc)
  (:init (at x) (= (distance x y) 5) (= (distance y x) 2.5) (= (total-cost) 0))
  (:goal (at y)) (:goal-reward 100/1000) (:metric minimize (total-cost))))";
  ParsedTask t = parse_sources({{"d", d}, {"p", p}});
  EXPECT_EQ(t.domain.requirements, (std::vector<std::string>{"rewards", "fluents", "action-costs"}));
  ASSERT_EQ(t.domain.functions.size(), 2u);
  const Effect& e = t.domain.actions[0].effect;
  ASSERT_EQ(e.children.size(), 6u);
  const Effect& cost = e.children[2];
  EXPECT_EQ(cost.kind, Effect::Kind::Increase);
  EXPECT_EQ(cost.atom.predicate, "total-cost");
  ASSERT_EQ(cost.amount.kind, NumericExpr::Kind::Add);
  EXPECT_EQ(cost.amount.children[0].kind, NumericExpr::Kind::Fluent);
  EXPECT_EQ(cost.amount.children[0].fluent.args, (std::vector<Term>{{"?a"}, {"?b"}}));
  ASSERT_EQ(cost.amount.children[1].kind, NumericExpr::Kind::Mul);
  EXPECT_EQ(cost.amount.children[1].children[1].kind, NumericExpr::Kind::Neg);
  EXPECT_EQ(cost.amount.children[1].children[1].children[0].value, (Rational{1, 2}));
  EXPECT_EQ(e.children[3].kind, Effect::Kind::Decrease);
  EXPECT_EQ(e.children[3].atom.predicate, "reward");
  EXPECT_EQ(count_warnings(t, "fluent 'reward' written without parentheses"), 1u);
  EXPECT_EQ(e.children[4].amount.kind, NumericExpr::Kind::Div);
  EXPECT_EQ(e.children[5].amount.kind, NumericExpr::Kind::Sub);
  ASSERT_EQ(t.problem.init_fluents.size(), 3u);
  EXPECT_EQ(t.problem.init_fluents[1].value, (Rational{5, 2}));
  EXPECT_EQ(t.problem.init_fluents[2].fluent.predicate, "total-cost");
  EXPECT_EQ(t.problem.goal_reward, (Rational{1, 10}));
  EXPECT_EQ(t.problem.metric.kind, Metric::Kind::MinimizeTotalCost);
}

TEST(ParserQuirks, MetricKinds) {
  const std::string d = "(define (domain w) (:predicates (p)) (:functions (fuel)) (:action a :effect (p)))";
  auto metric = [&](const std::string& m) {
    return parse_sources({{"d", d}, {"p", "(define (problem q) (:domain w) (:goal (p)) (:metric " + m + "))"}})
        .problem.metric;
  };
  EXPECT_EQ(metric("maximize (reward)").kind, Metric::Kind::MaximizeReward);
  EXPECT_EQ(metric("MAXIMIZE (Reward)").kind, Metric::Kind::MaximizeReward);
  EXPECT_EQ(metric("minimize (total-cost)").kind, Metric::Kind::MinimizeTotalCost);
  EXPECT_EQ(metric("maximize (goal-achieved)").kind, Metric::Kind::MaximizeGoalAchieved);
  const Metric other = metric("minimize   (+ (FUEL)  (* 2 (total-cost)) )");
  EXPECT_EQ(other.kind, Metric::Kind::Other);
  EXPECT_EQ(other.text, "minimize (+ (fuel) (* 2 (total-cost)))");
  EXPECT_EQ(metric("minimize (reward)").kind, Metric::Kind::Other);
  EXPECT_EQ(parse_sources({{"d", d}, {"p", "(define (problem q) (:domain w) (:goal (p)))"}}).problem.metric.kind,
            Metric::Kind::None);
}

TEST(ParserQuirks, ConditionsOfEveryKind) {
  const std::string d = R"((define (domain c)
  (:requirements :adl)
  (:types b)
  (:constants k - b)
  (:predicates (p ?x - b) (q))
  (:action a :parameters (?x ?y - b)
    :precondition (and (or (p ?x) (not (= ?x ?y))) (imply (q) (p k))
                       (exists (?z - b) (p ?z)) (forall (?z) (imply (= ?z k) (q))) (and) ())
    :effect (forall (?z - b) (when (p ?z) (probabilistic 1/3 (q) 1/3 (not (q)) 1/3 ())))))
)";
  ParsedTask t = parse_sources({{"d", d}, {"p", "(define (problem q) (:domain c) (:init (q)) (:goal (q)))"}});
  const Condition& pre = t.domain.actions[0].precondition;
  ASSERT_EQ(pre.children.size(), 6u);
  EXPECT_EQ(pre.children[0].kind, Condition::Kind::Or);
  EXPECT_EQ(pre.children[0].children[1].children[0].kind, Condition::Kind::Equal);
  EXPECT_EQ(pre.children[0].children[1].children[0].terms, (std::vector<Term>{{"?x"}, {"?y"}}));
  EXPECT_EQ(pre.children[1].kind, Condition::Kind::Imply);
  EXPECT_EQ(pre.children[2].kind, Condition::Kind::Exists);
  EXPECT_EQ(pre.children[2].variables.at(0).types, std::vector<std::string>{"b"});
  EXPECT_EQ(pre.children[3].kind, Condition::Kind::Forall);
  EXPECT_TRUE(pre.children[3].variables.at(0).types.empty());
  EXPECT_EQ(pre.children[4].kind, Condition::Kind::And);
  EXPECT_TRUE(pre.children[4].children.empty());
  EXPECT_EQ(pre.children[5].kind, Condition::Kind::And);
  const Effect& e = t.domain.actions[0].effect;
  ASSERT_EQ(e.kind, Effect::Kind::Forall);
  ASSERT_EQ(e.children[0].kind, Effect::Kind::When);
  const Effect& pr = e.children[0].children[0];
  ASSERT_EQ(pr.kind, Effect::Kind::Probabilistic);
  EXPECT_EQ(pr.probabilities, (std::vector<Rational>{{1, 3}, {1, 3}, {1, 3}}));  // sums to exactly 1
  EXPECT_EQ(pr.children[2].kind, Effect::Kind::And);
  EXPECT_TRUE(t.warnings.empty());
}

TEST(ParserQuirks, ProbabilitiesBelowOneAreFine) {
  const std::string d = "(define (domain w) (:predicates (p)) (:action a :effect (probabilistic 0.25 (p) 1/4 (not (p)))))";
  ParsedTask t = parse_sources({{"d", d}, {"p", "(define (problem q) (:domain w) (:goal (p)))"}});
  EXPECT_EQ(t.domain.actions[0].effect.probabilities, (std::vector<Rational>{{1, 4}, {1, 4}}));
}

TEST(ParserQuirks, TypeHierarchyAndEither) {
  const std::string d = R"((define (domain h)
  (:types car truck - vehicle vehicle - thing place)
  (:predicates (at ?v - vehicle ?p - place) (owned ?t - thing) (road ?x - (either car place)))
  (:action drive :parameters (?c - car ?p - place) :precondition (and (owned ?c) (road ?c) (road ?p)) :effect (at ?c ?p)))
)";
  const std::string p = "(define (problem q) (:domain h) (:objects c1 - car t1 - truck l - place) (:init (owned t1) (at t1 l) (road c1)) (:goal (at c1 l)))";
  ParsedTask t = parse_sources({{"d", d}, {"p", p}});
  EXPECT_EQ(t.domain.types.size(), 4u);
  // `vehicle` is declared by its use after '-' and again explicitly: one parent each.
  EXPECT_EQ(t.domain.types[2].name, "vehicle");
  EXPECT_EQ(t.domain.predicates[2].parameters[0].types, (std::vector<std::string>{"car", "place"}));
  // A truck is not a `(either car place)`.
  EXPECT_THROW(parse_sources({{"d", d}, {"p", "(define (problem q) (:domain h) (:objects t1 - truck) (:init (road t1)) (:goal (road t1)))"}}),
               ParseError);
}

TEST(Rationals, ParseExactly) {
  auto r = [](const char* s) {
    Rational x{99, 99};
    EXPECT_TRUE(parse_rational(s, x)) << s;
    return x;
  };
  EXPECT_EQ(r("2/5"), (Rational{2, 5}));
  EXPECT_EQ(r(".8"), (Rational{4, 5}));
  EXPECT_EQ(r("0.95"), (Rational{19, 20}));
  EXPECT_EQ(r("100/1000"), (Rational{1, 10}));
  EXPECT_EQ(r("1"), (Rational{1, 1}));
  EXPECT_EQ(r("1.0"), (Rational{1, 1}));
  EXPECT_EQ(r("0"), (Rational{0, 1}));
  EXPECT_EQ(r("0/100"), (Rational{0, 1}));
  EXPECT_EQ(r("-3/6"), (Rational{-1, 2}));
  EXPECT_EQ(r("+7"), (Rational{7, 1}));
  EXPECT_EQ(r("5."), (Rational{5, 1}));
  EXPECT_EQ(r("1.000000000000000000000000000"), (Rational{1, 1}));
  EXPECT_EQ(r("0.333333333333333333"), (Rational{333333333333333333, 1000000000000000000}));
  EXPECT_EQ(r("9223372036854775807"), (Rational{9223372036854775807, 1}));
  for (const char* bad : {"", "-", ".", "1/0", "1/", "/2", "1.2.3", "1/2.5", "abc", "1e3", "9223372036854775808",
                          "0.00000000000000000001", "--1", "1/-2"}) {
    Rational x;
    EXPECT_FALSE(parse_rational(bad, x)) << bad;
  }
}

TEST(Rationals, Print) {
  EXPECT_EQ((Rational{2, 5}).str(), "2/5");
  EXPECT_EQ((Rational{3, 1}).str(), "3");
  EXPECT_EQ((Rational{-1, 2}).str(), "-1/2");
  EXPECT_DOUBLE_EQ((Rational{1, 4}).to_double(), 0.25);
  EXPECT_EQ((SourceLocation{"f.pddl", 3, 7}).str(), "f.pddl:3:7");
  EXPECT_EQ((Diagnostic{{"f.pddl", 3, 7}, "careful"}).str(), "f.pddl:3:7: warning: careful");
  EXPECT_STREQ(ParseError({"f.pddl", 3, 7}, "bad").what(), "f.pddl:3:7: error: bad");
}

TEST(Lexer, TokensAndPositions) {
  const std::vector<Token> t = tokenize("(define ; comment ) (\n  (domain\tX-1)) ;; tail");
  ASSERT_EQ(t.size(), 8u);
  EXPECT_EQ(t[0].kind, Token::Kind::LParen);
  EXPECT_EQ(t[1].text, "define");
  EXPECT_EQ(t[1].line, 1);
  EXPECT_EQ(t[1].column, 2);
  EXPECT_EQ(t[2].kind, Token::Kind::LParen);
  EXPECT_EQ(t[2].line, 2);
  EXPECT_EQ(t[2].column, 3);
  EXPECT_EQ(t[3].text, "domain");
  EXPECT_EQ(t[4].text, "X-1");
  EXPECT_EQ(t[4].column, 11);
  EXPECT_EQ(t[5].kind, Token::Kind::RParen);
  EXPECT_EQ(t[6].kind, Token::Kind::RParen);
  EXPECT_EQ(t[7].kind, Token::Kind::End);
  EXPECT_EQ(t[7].line, 2);
  EXPECT_EQ(t[7].column, 24);
  // A glued close parenthesis ends a symbol: `)07` is two tokens.
  const std::vector<Token> u = tokenize(")07");
  ASSERT_EQ(u.size(), 3u);
  EXPECT_EQ(u[1].text, "07");
  EXPECT_EQ(u[1].column, 2);
  EXPECT_EQ(tokenize("").size(), 1u);
  EXPECT_EQ(tokenize("; only a comment").size(), 1u);
}

TEST(Same, IgnoresLocationsButNotContent) {
  const std::string d = "(define (domain w) (:predicates (p) (q)) (:action a :effect (probabilistic 1/2 (p) 1/2 (q))))";
  const std::string p = "(define (problem x) (:domain w) (:init (p)) (:goal (and (p) (q))))";
  ParsedTask a = parse_sources({{"a", d}, {"a2", p}});
  ParsedTask b = parse_sources({{"b", "\n\n" + d}, {"b2", "  " + p}});
  EXPECT_TRUE(same(a.domain, b.domain));
  EXPECT_TRUE(same(a.problem, b.problem));
  b.domain.actions[0].effect.probabilities[0] = Rational{1, 3};
  EXPECT_FALSE(same(a.domain, b.domain));
  b = parse_sources({{"b", d}, {"b2", p}});
  b.problem.goal.children[1].atom.predicate = "p";
  EXPECT_FALSE(same(a.problem, b.problem));
  b = parse_sources({{"b", d}, {"b2", p}});
  b.problem.goal_reward = Rational{1, 1};
  EXPECT_FALSE(same(a.problem, b.problem));
  // (and) is the true formula however it was built.
  Condition t;
  t.kind = Condition::Kind::True;
  Condition empty_and;
  empty_and.kind = Condition::Kind::And;
  EXPECT_TRUE(same(t, empty_and));
  Condition f;
  f.kind = Condition::Kind::False;
  EXPECT_FALSE(same(t, f));
}

}  // namespace
