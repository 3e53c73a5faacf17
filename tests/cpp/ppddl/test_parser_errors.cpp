// Bad input is a ParseError naming the file, line and column of the cause, and what was expected.

#include <gtest/gtest.h>

#include <string>

#include "riskplan/ppddl/parser.hpp"
#include "test_parser_util.hpp"

using namespace riskplan::ppddl;
using riskplan::ppddl::testing::expect_error_at;
using riskplan::ppddl::testing::parse_error;

namespace {

const std::string kDomain = R"((define (domain d)
  (:requirements :typing :probabilistic-effects :rewards)
  (:types block - thing thing table)
  (:constants t0 - table)
  (:predicates (on ?x - block ?y - object) (clear ?x - block) (flag) (big ?t - thing))
  (:action a
    :parameters (?x - block)
    :precondition (clear ?x)
    :effect (and (flag) (decrease (reward) 1))))
)";

const std::string kProblem = R"((define (problem p)
  (:domain d)
  (:objects b1 b2 - block)
  (:init (clear b1) (on b1 b2))
  (:goal (flag)))
)";

/// The base domain with `from` replaced by `to` (which must occur).
std::string domain_with(const std::string& from, const std::string& to) {
  std::string d = kDomain;
  const std::size_t at = d.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) d.replace(at, from.size(), to);
  return d;
}
std::string problem_with(const std::string& from, const std::string& to) {
  std::string p = kProblem;
  const std::size_t at = p.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) p.replace(at, from.size(), to);
  return p;
}

void domain_error(const std::string& from, const std::string& to, const std::string& at, const std::string& fragment) {
  expect_error_at({{"d.pddl", domain_with(from, to)}, {"p.pddl", kProblem}}, "d.pddl", at, fragment);
}
void problem_error(const std::string& from, const std::string& to, const std::string& at, const std::string& fragment) {
  expect_error_at({{"d.pddl", kDomain}, {"p.pddl", problem_with(from, to)}}, "p.pddl", at, fragment);
}

TEST(ParserErrors, BaseTaskIsValid) {
  ParsedTask t = parse_sources({{"d.pddl", kDomain}, {"p.pddl", kProblem}});
  EXPECT_EQ(t.domain.name, "d");
  EXPECT_EQ(t.problem.init.size(), 2u);
  EXPECT_TRUE(t.warnings.empty());
}

// --- syntax ---------------------------------------------------------------------------------------

TEST(ParserErrors, UnexpectedEndOfFile) {
  const std::string d = "(define (domain d)\n  (:predicates (flag)";
  const ParseError e = parse_error({{"d.pddl", d}, {"p.pddl", kProblem}});
  EXPECT_EQ(e.location().line, 2);
  EXPECT_EQ(e.location().column, 22);
  EXPECT_NE(e.message().find("found end of file"), std::string::npos) << e.what();
}

TEST(ParserErrors, StrayCloseAtTopLevel) {
  // kDomain is 10 lines ending in a newline; the stray ')' is at line 11, column 2.
  const ParseError e = parse_error({{"d.pddl", kDomain + "\n )"}, {"p.pddl", kProblem}});
  EXPECT_EQ(e.location().line, 11);
  EXPECT_EQ(e.location().column, 2);
  EXPECT_NE(e.message().find("expected '(' to start a definition, found ')'"), std::string::npos) << e.what();
}

TEST(ParserErrors, StrayTokenBetweenSections) {
  // The shape of ippc2006-elevators p07: `)07` after an action.
  domain_error("(decrease (reward) 1))))", "(decrease (reward) 1)))07)", "07)",
               "expected '(' to start a domain section or ')' to end the domain, found '07'");
}

TEST(ParserErrors, NotDomainOrProblem) {
  expect_error_at({{"d.pddl", "(define (domian d))"}, {"p.pddl", kProblem}}, "d.pddl", "domian",
                  "expected 'domain' or 'problem', found 'domian'");
  expect_error_at({{"d.pddl", "(defne (domain d))"}, {"p.pddl", kProblem}}, "d.pddl", "defne",
                  "expected 'define', found 'defne'");
}

TEST(ParserErrors, MissingDomainName) {
  expect_error_at({{"d.pddl", "(define (domain) )"}, {"p.pddl", kProblem}}, "d.pddl", ")",
                  "expected a domain name, found ')'");
}

TEST(ParserErrors, UnknownSection) {
  domain_error("(:constants", "(:derived", ":derived", "unknown domain section ':derived'");
  problem_error("(:init", "(:inits", ":inits", "unknown problem section ':inits'");
}

TEST(ParserErrors, UnknownRequirement) {
  domain_error(":rewards", ":rewardz", ":rewardz", "unknown requirement ':rewardz'");
  domain_error(":rewards", "rewards", "rewards)", "expected a requirement flag");
}

TEST(ParserErrors, ParameterWithoutQuestionMark) {
  domain_error("(?x - block)\n", "(x - block)\n", "x - block)\n", "expected a variable such as '?x'");
}

TEST(ParserErrors, DashWithoutName) {
  domain_error("(:types block", "(:types - thing block", "- thing block", "expected a name before '-'");
  domain_error("(:types block - thing thing table)", "(:types block - )", ")\n  (:constants",
               "expected a type name after '-', found ')'");
}

// A name never starts with '-': `-x` after a name in a typed list is the dash glued to the type
// (ParserQuirks.DashGluedToTheType), so it must be followed by a type name; anywhere else it is
// no name at all.
TEST(ParserErrors, DashGluedToWhatIsNoType) {
  domain_error("(?x - block)\n", "(?x -?y)\n", "-?y", "expected a type name after '-', found '-?y'");
  domain_error("(?x - block)\n", "(?x --block)\n", "--block", "expected a type name after '-', found '--block'");
  domain_error("(?x - block)\n", "(?x -:block)\n", "-:block", "expected a type name after '-', found '-:block'");
  domain_error("(:types block", "(:types -thing block", "-thing block", "expected a name before '-'");
  domain_error("(?x - block)\n", "(-block)\n", "-block)\n", "expected a variable such as '?x' before '-'");
  domain_error("(?x - block)\n", "(?x -5)\n", "-5", "expected a variable such as '?x', found '-5'");
  domain_error("(clear ?x)\n", "(clear -b)\n", "-b)\n", "expected a term (a variable or an object name), found '-b'");
  domain_error(":precondition (clear ?x)", ":precondition (-clear ?x)", "-clear",
               "expected a connective or predicate name, found '-clear'");
  problem_error("(clear b1) (on b1 b2)", "(clear b1) -flag", "-flag", "expected an atom or ')' to end :init, found '-flag'");
}

TEST(ParserErrors, EitherWithoutTypes) {
  domain_error("?x - block)\n", "?x - (either))\n", "either", "'either' needs at least one type");
  domain_error("?x - block)\n", "?x - (neither a))\n", "neither", "expected 'either', found 'neither'");
}

TEST(ParserErrors, BadProbability) {
  domain_error("(and (flag)", "(and (probabilistic abc (flag))", "abc", "expected a probability, found 'abc'");
  domain_error("(and (flag)", "(and (probabilistic 1/0 (flag))", "1/0", "invalid number '1/0'");
  domain_error("(and (flag)", "(and (probabilistic 0.5.1 (flag))", "0.5.1", "invalid number '0.5.1'");
  domain_error("(and (flag)", "(and (probabilistic 99999999999999999999 (flag))", "9999",
               "invalid number '99999999999999999999'");
}

TEST(ParserErrors, NotWithTwoFormulas) {
  domain_error(":precondition (clear ?x)", ":precondition (not (clear ?x) (flag))", "(flag))\n",
               "expected ')' after the formula of 'not'");
}

TEST(ParserErrors, ImplyWithOneFormula) {
  domain_error(":precondition (clear ?x)", ":precondition (imply (clear ?x))", ")\n    :effect",
               "expected a condition, found ')'");
}

TEST(ParserErrors, DuplicateActionKey) {
  domain_error(":effect (and", ":effect (flag) :effect (and", ":effect (and", "duplicate :effect in action 'a'");
}

TEST(ParserErrors, UnknownActionKey) {
  domain_error(":precondition", ":precondtion", ":precondtion",
               "expected ':parameters', ':precondition' or ':effect', found ':precondtion'");
}

TEST(ParserErrors, NumberAsTerm) {
  domain_error("(clear ?x)\n", "(clear 07)\n", "07", "expected a term (a variable or an object name), found '07'");
}

TEST(ParserErrors, KeywordAsCondition) {
  domain_error(":precondition (clear ?x)", ":precondition :effect", ":effect\n", "expected a condition, found ':effect'");
}

TEST(ParserErrors, NestingTooDeep) {
  std::string deep;
  for (int i = 0; i < 1001; ++i) deep += "(and ";
  deep += "(flag)";
  for (int i = 0; i < 1001; ++i) deep += ")";
  const std::string d = domain_with("(clear ?x)\n", deep + "\n");
  const ParseError e = parse_error({{"d.pddl", d}, {"p.pddl", kProblem}});
  EXPECT_NE(e.message().find("nesting deeper than 1000 levels"), std::string::npos) << e.what();
  EXPECT_EQ(e.location().line, 8);
  // The 1001st nested formula is the innermost (flag).
  EXPECT_EQ(e.location().column, static_cast<int>(std::string("    :precondition ").size() + 1000 * 5 + 1));
}

TEST(ParserErrors, NestingAtLimitIsRead) {
  std::string deep;
  for (int i = 0; i < 999; ++i) deep += "(and ";
  deep += "(flag)";
  for (int i = 0; i < 999; ++i) deep += ")";
  ParsedTask t = parse_sources({{"d.pddl", domain_with("(clear ?x)\n", deep + "\n")}, {"p.pddl", kProblem}});
  const Condition* c = &t.domain.actions[0].precondition;
  int depth = 1;
  while (c->kind == Condition::Kind::And) {
    c = &c->children.at(0);
    ++depth;
  }
  EXPECT_EQ(depth, 1000);
  EXPECT_EQ(c->atom.predicate, "flag");
}

TEST(ParserErrors, DeepEffectsAndNumbersAreLimitedToo) {
  std::string deep;
  for (int i = 0; i < 1200; ++i) deep += "(when (flag) ";
  deep += "(flag)";
  for (int i = 0; i < 1200; ++i) deep += ")";
  EXPECT_NE(parse_error({{"d.pddl", domain_with("(and (flag)", "(and " + deep)}, {"p.pddl", kProblem}})
                .message()
                .find("nesting deeper"),
            std::string::npos);
  std::string sum;
  for (int i = 0; i < 1200; ++i) sum += "(+ 1 ";
  sum += "1";
  for (int i = 0; i < 1200; ++i) sum += ")";
  EXPECT_NE(parse_error({{"d.pddl", domain_with("(reward) 1)", "(reward) " + sum + ")")}, {"p.pddl", kProblem}})
                .message()
                .find("nesting deeper"),
            std::string::npos);
}

TEST(ParserErrors, ProblemWithoutDomainSection) {
  const std::string p = "(define (problem p)\n  (:init (flag)))";
  expect_error_at({{"d.pddl", kDomain}, {"p.pddl", p}}, "p.pddl", "define", "problem 'p' has no (:domain ...) section");
}

TEST(ParserErrors, NegativeLiteralInInit) {
  problem_error("(clear b1)", "(not (clear b1))", "not", "'not' is not supported in :init");
}

TEST(ParserErrors, EmptyGoal) { problem_error("(:goal (flag))", "(:goal)", ":goal", "':goal' needs a formula"); }

TEST(ParserErrors, DuplicateProblemSection) {
  const ParseError e = parse_error({{"d.pddl", kDomain}, {"p.pddl", problem_with("(:goal (flag))", "(:goal (flag)) (:goal (flag))")}});
  EXPECT_EQ(e.location().column, 19);
  EXPECT_NE(e.message().find("duplicate :goal section"), std::string::npos);
}

TEST(ParserErrors, BadMetric) {
  problem_error("(:goal (flag))", "(:goal (flag)) (:metric maximise (reward))", "maximise",
                "expected 'minimize' or 'maximize', found 'maximise'");
}

// --- files and parts ------------------------------------------------------------------------------

TEST(ParserErrors, UnreadableFileIsNamed) {
  try {
    parse_files({"/nonexistent/dir/domain.pddl"});
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.location().file, "/nonexistent/dir/domain.pddl");
    EXPECT_NE(e.message().find("cannot open file '/nonexistent/dir/domain.pddl'"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/dir/domain.pddl:0:0: error: cannot open", 0), 0u) << e.what();
  }
}

TEST(ParserErrors, DirectoryIsNotAFile) {
  try {
    parse_files({RISKPLAN_DATA_DIR});
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.location().file, RISKPLAN_DATA_DIR);
    EXPECT_NE(e.message().find("cannot read file"), std::string::npos) << e.what();
  }
}

TEST(ParserErrors, NoSources) {
  EXPECT_THROW(parse_sources({}), ParseError);
  EXPECT_THROW(parse_files({}), ParseError);
}

TEST(ParserErrors, TwoDomains) {
  expect_error_at({{"d.pddl", kDomain}, {"e.pddl", "\n(define (domain e))"}, {"p.pddl", kProblem}}, "e.pddl", "define",
                  "a second domain 'e' (the first, 'd', is at d.pddl:1:2)");
}

TEST(ParserErrors, TwoProblems) {
  const ParseError e = parse_error({{"d.pddl", kDomain}, {"p.pddl", kProblem + kProblem}});
  EXPECT_EQ(e.location().line, 6);
  EXPECT_EQ(e.location().column, 2);
  EXPECT_NE(e.message().find("a second problem 'p' (the first, 'p', is at p.pddl:1:2)"), std::string::npos) << e.what();
}

TEST(ParserErrors, MissingProblem) {
  expect_error_at({{"d.pddl", kDomain}}, "d.pddl", "define", "no problem definition in d.pddl");
}

TEST(ParserErrors, MissingDomain) {
  expect_error_at({{"p.pddl", kProblem}}, "p.pddl", "define", "no domain definition in p.pddl");
  expect_error_at({{"empty.pddl", "; nothing here\n"}}, "empty.pddl", "; nothing", "no domain definition in empty.pddl");
}

TEST(ParserErrors, ProblemForAnotherDomain) {
  problem_error("(:domain d)", "(:domain other)", "other", "problem 'p' is for domain 'other', but the domain given is 'd'");
}

// --- semantics ------------------------------------------------------------------------------------

TEST(ParserErrors, UndeclaredPredicate) {
  domain_error(":precondition (clear ?x)", ":precondition (clar ?x)", "(clar", "undeclared predicate 'clar'");
  problem_error("(:goal (flag))", "(:goal (flaag))", "(flaag)", "undeclared predicate 'flaag'");
  problem_error("(clear b1)", "(clear b1) (clean b2)", "(clean", "undeclared predicate 'clean'");
}

TEST(ParserErrors, WrongArity) {
  domain_error(":precondition (clear ?x)", ":precondition (clear ?x ?x)", "(clear ?x ?x)",
               "predicate 'clear' takes 1 argument, given 2 in (clear ?x ?x)");
  problem_error("(on b1 b2)", "(on b1)", "(on b1)", "predicate 'on' takes 2 arguments, given 1");
  domain_error("(and (flag)", "(and (flag b1)", "(flag b1)", "predicate 'flag' takes 0 arguments, given 1");
}

TEST(ParserErrors, UndeclaredType) {
  domain_error("(?x - block)\n", "(?x - blok)\n", "?x - blok", "undeclared type 'blok' of variable '?x'");
  problem_error("b1 b2 - block", "b1 b2 - blocks", "b1 b2 - blocks", "undeclared type 'blocks' of object 'b1'");
  domain_error("(clear ?x - block)", "(clear ?x - (either block cube))", "?x - (either",
               "undeclared type 'cube' of variable '?x'");
  domain_error("(:constants t0 - table)", "(:constants t0 - tabel)", "t0 - tabel", "undeclared type 'tabel' of constant 't0'");
}

TEST(ParserErrors, UnknownConstantOrObject) {
  domain_error(":precondition (clear ?x)", ":precondition (on ?x zz)", "(on ?x zz)", "undeclared constant 'zz' in (on ?x zz)");
  problem_error("(on b1 b2)", "(on b1 b9)", "(on b1 b9)", "undeclared object 'b9' in (on b1 b9)");
}

TEST(ParserErrors, UnboundVariable) {
  domain_error(":precondition (clear ?x)", ":precondition (clear ?y)", "(clear ?y)", "unbound variable '?y' in (clear ?y)");
  // ?z is bound inside the forall only.
  domain_error("(and (flag)", "(and (forall (?z - block) (clear ?z)) (clear ?z)", "(clear ?z) (decrease",
               "unbound variable '?z'");
  problem_error("(:goal (flag))", "(:goal (clear ?b))", "(clear ?b)", "unbound variable '?b'");
}

TEST(ParserErrors, DuplicateParameter) {
  domain_error("(?x - block)\n", "(?x ?X - block)\n", "?X", "variable '?x' appears twice");
}

TEST(ParserErrors, NegativeProbability) {
  domain_error("(and (flag)", "(and (probabilistic -1/2 (flag) 1/2 (clear ?x))", "(probabilistic",
               "negative probability -1/2");
}

TEST(ParserErrors, ProbabilitiesAboveOne) {
  domain_error("(and (flag)", "(and (probabilistic 1/2 (flag) 0.6 (clear ?x))", "(probabilistic",
               "probabilities sum to 11/10, more than 1");
  domain_error("(and (flag)", "(and (when (flag) (probabilistic 1 (flag) 1/1000000 (clear ?x)))", "(probabilistic",
               "probabilities sum to 1000001/1000000, more than 1");
}

TEST(ParserErrors, DuplicateActionName) {
  const std::string second = "\n  (:action a :effect (flag)))";
  std::string d = kDomain;
  d.replace(d.rfind(')'), 1, second);
  expect_error_at({{"d.pddl", d}, {"p.pddl", kProblem}}, "d.pddl", ":action a :effect",
                  "duplicate action 'a' (first declared at d.pddl:6:4)");
}

TEST(ParserErrors, ArgumentTypes) {
  domain_error(":precondition (clear ?x)", ":precondition (clear t0)", "(clear t0)",
               "argument 1 of (clear t0): 't0' has type table, expected block");
  problem_error("(clear b1)", "(on t0 b1)", "(on t0 b1)", "argument 1 of (on t0 b1): 't0' has type table, expected block");
  // A subtype is accepted where its parent is wanted, not the reverse.
  EXPECT_NO_THROW(parse_sources({{"d.pddl", domain_with("(clear ?x)\n", "(big ?x)\n")}, {"p.pddl", kProblem}}));
  domain_error("(?x - block)\n    :precondition (clear ?x)", "(?x - thing)\n    :precondition (clear ?x)", "(clear ?x)",
               "'?x' has type thing, expected block");
}

TEST(ParserErrors, EitherTypes) {
  // (either block table) fits `object`, not `block`.
  const std::string d = domain_with("(?x - block)\n    :precondition (clear ?x)\n    :effect (and (flag)",
                                    "(?x - (either block table) ?b - block)\n    :precondition (on ?b ?x)\n    :effect (and (clear ?x)");
  expect_error_at({{"d.pddl", d}, {"p.pddl", kProblem}}, "d.pddl", "(clear ?x)",
                  "'?x' has type (either block table), expected block");
}

TEST(ParserErrors, FunctionsAndPredicatesMixedUp) {
  domain_error("(and (flag)", "(and (increase (flag) 1)", "(flag) 1", "'flag' is a predicate, not a function");
  domain_error("(and (flag)", "(and (increase (fuel) 1)", "(fuel) 1", "undeclared function 'fuel'");
  expect_error_at({{"d.pddl", domain_with("(big ?t - thing))", "(big ?t - thing)) (:functions (fuel))")},
                   {"p.pddl", problem_with("(:goal (flag))", "(:goal (fuel))")}},
                  "p.pddl", "(fuel)", "'fuel' is a function, not a predicate");
}

TEST(ParserErrors, DuplicateDeclarations) {
  domain_error("(flag) (big", "(flag) (clear ?y) (big", "(clear ?y)", "predicate 'clear' declared twice (first at d.pddl:5:44)");
  problem_error("b1 b2 - block", "b1 b2 - block b1 - table", "b1 - table",
                "object 'b1' declared with type table, but it has type block at p.pddl:3:13");
  problem_error("b1 b2 - block", "b1 b2 - block t0 - block", "t0 - block",
                "object 't0' declared with type block, but it has type table");
}

TEST(ParserErrors, MessageFormat) {
  const ParseError e = parse_error({{"dir/d.pddl", domain_with(":precondition (clear ?x)", ":precondition (clar ?x)")},
                                    {"p.pddl", kProblem}});
  EXPECT_EQ(std::string(e.what()), "dir/d.pddl:8:19: error: undeclared predicate 'clar'");
  EXPECT_EQ(e.location().str(), "dir/d.pddl:8:19");
  EXPECT_EQ(e.message(), "undeclared predicate 'clar'");
}

}  // namespace
