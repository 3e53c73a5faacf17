// Issue 18's probe of the planning layer: inputs that took unbounded memory or time, or gave a
// silent wrong answer, and what they give now.

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "test_ground_util.hpp"
#include "test_parser_util.hpp"

namespace riskplan::ppddl {
namespace {

/// A domain whose one action has eight parameters of type o and no static precondition.
const char* const kBlowDomain = R"((define (domain blow) (:requirements :typing)
 (:types o) (:predicates (p ?a ?b ?c ?d ?e ?f ?g ?h - o) (done))
 (:action big :parameters (?a ?b ?c ?d ?e ?f ?g ?h - o)
  :precondition (not (done)) :effect (p ?a ?b ?c ?d ?e ?f ?g ?h))))";

std::string objects_problem(int n, const std::string& domain = "blow") {
  std::string objs;
  for (int i = 0; i < n; ++i) objs += " o" + std::to_string(i);
  return "(define (problem bp) (:domain " + domain + ") (:objects" + objs + " - o) (:init) (:goal (done)))";
}

TEST(GroundLimits, EightParametersOverThirtyObjectsAreRefusedBeforeAllocating) {
  // 30^8 = 656,100,000,000 bindings, every one a ground action: refused by the default limit
  // before the first one is built.
  try {
    testing::ground_text(kBlowDomain, objects_problem(30));
    FAIL() << "expected GroundingSizeExceeded";
  } catch (const GroundingSizeExceeded& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.up_front);
    EXPECT_EQ(e.estimated, 656'100'000'000u);
    EXPECT_EQ(e.limit, default_max_ground_actions);
    EXPECT_EQ(e.action, "big");
    EXPECT_EQ(e.ground_actions, 0u);
    EXPECT_NE(what.find("action 'big' has 656100000000 bindings"), std::string::npos) << what;
    EXPECT_NE(what.find("limit of 20000000 ground actions"), std::string::npos) << what;
    EXPECT_NE(what.find("GroundOptions.max_ground_actions"), std::string::npos) << what;
    EXPECT_NE(what.find("'bp'"), std::string::npos) << what;
  }
}

TEST(GroundLimits, TheProductSaturatesInsteadOfOverflowing) {
  // 1000^8 = 10^24 does not fit in 64 bits.
  try {
    testing::ground_text(kBlowDomain, objects_problem(1000));
    FAIL() << "expected GroundingSizeExceeded";
  } catch (const GroundingSizeExceeded& e) {
    EXPECT_EQ(e.estimated, ~std::size_t{0});
    EXPECT_NE(std::string(e.what()).find("more than 18446744073709551615 bindings"), std::string::npos) << e.what();
  }
}

TEST(GroundLimits, ExactlyTheLimitIsGroundedAndOneMoreIsNot) {
  // 3^8 = 6561 bindings, all ground actions.
  GroundOptions o;
  o.max_ground_actions = 6561;
  auto m = testing::ground_text(kBlowDomain, objects_problem(3), o);
  EXPECT_EQ(m->stats().ground_actions, 6561u);
  o.max_ground_actions = 6560;
  EXPECT_THROW(testing::ground_text(kBlowDomain, objects_problem(3), o), GroundingSizeExceeded);
  o.max_ground_actions = 0;  // none
  EXPECT_EQ(testing::ground_text(kBlowDomain, objects_problem(3), o)->stats().ground_actions, 6561u);
}

TEST(GroundLimits, PrunedEnumerationsAreCountedAsTheyGo) {
  // A static precondition prunes the bindings, so no estimate is made up front; the running
  // count stops the grounding at the limit: (link ?a ?b) holds for the 10*9 ordered pairs.
  const std::string domain = R"((define (domain pairs) (:requirements :typing) (:types o)
 (:predicates (link ?a ?b - o) (seen ?a ?b ?c - o) (done))
 (:action go :parameters (?a ?b ?c - o) :precondition (link ?a ?b) :effect (seen ?a ?b ?c))))";
  std::string objs, init;
  for (int i = 0; i < 10; ++i) objs += " o" + std::to_string(i);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      if (i != j) init += " (link o" + std::to_string(i) + " o" + std::to_string(j) + ")";
  const std::string problem =
      "(define (problem pp) (:domain pairs) (:objects" + objs + " - o) (:init" + init + ") (:goal (done)))";
  GroundOptions o;
  o.relevance_analysis = false;
  EXPECT_EQ(testing::ground_text(domain, problem, o)->stats().ground_actions, 900u);
  o.max_ground_actions = 899;
  try {
    testing::ground_text(domain, problem, o);
    FAIL() << "expected GroundingSizeExceeded";
  } catch (const GroundingSizeExceeded& e) {
    EXPECT_FALSE(e.up_front);
    EXPECT_EQ(e.estimated, 900u);
    EXPECT_EQ(e.ground_actions, 899u);
    EXPECT_NE(std::string(e.what()).find("action 'go' brought the ground actions to 900"), std::string::npos)
        << e.what();
  }
  // a GroundingBudgetExceeded, like the time and memory budgets
  EXPECT_THROW(testing::ground_text(domain, problem, o), GroundingBudgetExceeded);
}

// --- reading ----------------------------------------------------------------------------------

const char* const kTinyDomain = "(define (domain t) (:predicates (g)) (:action s :parameters () :effect (g)))";
const char* const kTinyProblem = "(define (problem tp) (:domain t) (:init) (:goal (g)))";

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(ParserFiles, DevZeroIsRefusedWithoutReadingIt) {
  try {
    parse_files({"/dev/zero"});
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.location().file, "/dev/zero");
    EXPECT_NE(e.message().find("cannot read file '/dev/zero': a character device, not a PPDDL file"),
              std::string::npos)
        << e.what();
  }
}

TEST(ParserFiles, AFifoIsRefusedWithoutWaitingForAWriter) {
  const std::string path = ::testing::TempDir() + "riskplan_fifo.pddl";
  ::unlink(path.c_str());
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  try {
    parse_files({path});
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(e.message().find("a FIFO, not a PPDDL file"), std::string::npos) << e.what();
  }
  ::unlink(path.c_str());
}

TEST(ParserFiles, FilesOverTheSizeLimitAreRefusedNamingTheLimit) {
  const std::string domain = temp_file("riskplan_size_domain.pddl", kTinyDomain);
  const std::string problem = temp_file("riskplan_size_problem.pddl", kTinyProblem);
  const std::size_t size = std::string(kTinyDomain).size();
  ParseOptions o;
  o.max_file_bytes = size;  // exactly the size: read
  EXPECT_EQ(parse_files({domain, problem}, o).domain.name, "t");
  o.max_file_bytes = size - 1;
  try {
    parse_files({domain, problem}, o);
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.location().file, domain);
    EXPECT_NE(e.message().find(std::to_string(size) + " bytes, over the limit of " + std::to_string(size - 1) +
                               " bytes of a PPDDL file (ParseOptions.max_file_bytes"),
              std::string::npos)
        << e.what();
  }
  o.max_file_bytes = 0;  // none
  EXPECT_EQ(parse_files({domain, problem}, o).problem.name, "tp");
  EXPECT_EQ(ParseOptions{}.max_file_bytes, std::size_t{256} << 20);
}

TEST(ParserNames, BytesThatAreNotUtf8AreRefusedAtTheirPlace) {
  const std::string domain = "(define (domain nu) (:predicates (g) (ok\xff)) (:action s :parameters () :effect (g)))";
  testing::expect_error_at({Source{"d.pddl", domain}, Source{"p.pddl", kTinyProblem}}, "d.pddl", "\xff",
                           "byte 0xFF in 'ok?' is not valid UTF-8: PPDDL names must be ASCII or UTF-8 text");
  // a truncated sequence, an overlong form and a surrogate are not UTF-8 either
  for (const char* bad : {"x\xc3", "x\xc0\xaf", "x\xed\xa0\x80"}) {
    const std::string d = std::string("(define (domain nu) (:predicates (g) (") + bad +
                          ")) (:action s :parameters () :effect (g)))";
    EXPECT_THROW(parse_sources({Source{"d.pddl", d}, Source{"p.pddl", kTinyProblem}}), ParseError) << bad;
  }
}

TEST(ParserNames, Utf8NamesAndNonUtf8CommentsAreRead) {
  // "(\xc3\xa9t\xc3\xa9)" is "(été)"; the comment holds Latin-1 bytes, which are ignored.
  const std::string domain =
      "; r\xe9sum\xe9\n(define (domain u8) (:predicates (\xc3\xa9t\xc3\xa9)) (:action s :parameters () :effect "
      "(\xc3\xa9t\xc3\xa9)))";
  const std::string problem = "(define (problem up) (:domain u8) (:init) (:goal (\xc3\xa9t\xc3\xa9)))";
  auto m = testing::ground_text(domain, problem);
  auto ex = testing::explore(*m);
  ASSERT_EQ(ex.size(), 2u);
  EXPECT_EQ(ex.labels[0][0], "(s)");
  EXPECT_TRUE(ex.goal[1]);
}

TEST(ParserNames, LongNamesAreShortenedInMessages) {
  const std::string name(1'000'000, 'x');
  const std::string problem = "(define (problem lp) (:domain " + name + ") (:init) (:goal (g)))";
  const ParseError e = testing::parse_error({Source{"d.pddl", kTinyDomain}, Source{"p.pddl", problem}});
  const std::string what = e.what();
  EXPECT_LT(what.size(), 600u) << what.substr(0, 600);
  EXPECT_NE(what.find("is for domain '" + std::string(200, 'x') + "... (1000000 bytes)', but the domain given is 't'"),
            std::string::npos)
      << what.substr(0, 600);
}

// --- silent wrong answers ------------------------------------------------------------------------

TEST(ParserTypes, CircularTypesAreRefusedAtTheirDeclaration) {
  const std::string domain = R"((define (domain c) (:requirements :typing)
 (:types a - b
         b - c
         c - a)
 (:predicates (g) (at ?x - a))
 (:action s :parameters (?x - a) :precondition (at ?x) :effect (g))))";
  const std::string problem = "(define (problem cp) (:domain c) (:objects x - a) (:init (at x)) (:goal (g)))";
  const ParseError e = testing::parse_error({Source{"d.pddl", domain}, Source{"p.pddl", problem}});
  EXPECT_EQ(e.location().file, "d.pddl");
  EXPECT_EQ(e.location().line, 2);  // a, the first declared type of the cycle
  EXPECT_NE(e.message().find("circular types: a - b - c - a"), std::string::npos) << e.what();
  // a type that is its own parent, too
  const std::string self = R"((define (domain c) (:requirements :typing) (:types a - a) (:predicates (g))
 (:action s :parameters () :effect (g))))";
  const ParseError e2 = testing::parse_error({Source{"d.pddl", self}, Source{"p.pddl", "(define (problem cp) (:domain c) (:init) (:goal (g)))"}});
  EXPECT_NE(e2.message().find("circular types: a - a"), std::string::npos) << e2.what();
  // a diamond is no cycle
  const std::string diamond = R"((define (domain c) (:requirements :typing) (:types a - (either b c) b c - d)
 (:predicates (g)) (:action s :parameters () :effect (g))))";
  EXPECT_NO_THROW(parse_sources({Source{"d.pddl", diamond}, Source{"p.pddl", "(define (problem cp) (:domain c) (:init) (:goal (g)))"}}));
}

TEST(GroundCosts, CostsWrittenAsZeroAreZeroNotUnit) {
  // Two steps to the goal, each `(increase (total-cost) 0)`: every outcome costs 0 (before, the
  // file was taken to state no costs and each step cost 1, so E = 2).
  const std::string domain = R"((define (domain z) (:requirements :action-costs)
 (:predicates (a) (b) (g)) (:functions (total-cost))
 (:action s1 :parameters () :precondition (a) :effect (and (b) (not (a)) (increase (total-cost) 0)))
 (:action s2 :parameters () :precondition (b) :effect (and (g) (increase (total-cost) 0)))))";
  const std::string problem = "(define (problem zp) (:domain z) (:init (a)) (:goal (g)) (:metric minimize (total-cost)))";
  auto m = testing::ground_text(domain, problem);
  EXPECT_FALSE(m->stats().unit_costs);
  EXPECT_TRUE(m->stats().total_cost_costs);
  auto ex = testing::explore(*m);
  std::size_t outcomes = 0;
  for (const auto& state : ex.actions)
    for (const auto& action : state)
      for (const auto& o : action) {
        EXPECT_EQ(o.cost, 0.0);
        ++outcomes;
      }
  EXPECT_GE(outcomes, 2u);
  // the same with rewards changed by 0
  const std::string rdomain = R"((define (domain z) (:requirements :rewards)
 (:predicates (a) (g))
 (:action s1 :parameters () :precondition (a) :effect (and (g) (decrease (reward) 0)))))";
  auto r = testing::ground_text(rdomain, "(define (problem zp) (:domain z) (:init (a)) (:goal (g)))");
  EXPECT_FALSE(r->stats().unit_costs);
  EXPECT_TRUE(r->stats().reward_costs);
  // and a file with no cost change at all still has unit costs
  const std::string none = R"((define (domain z) (:predicates (a) (g)) (:action s1 :parameters () :precondition (a) :effect (g))))";
  EXPECT_TRUE(testing::ground_text(none, "(define (problem zp) (:domain z) (:init (a)) (:goal (g)))")->stats().unit_costs);
}

// --- time limit ---------------------------------------------------------------------------------

TEST(ParserBudget, ReadingStopsAtItsTimeLimitNamingTheFile) {
  std::string init;
  for (int i = 0; i < 20000; ++i) init += " (g" + std::to_string(i) + ")";
  std::string preds;
  for (int i = 0; i < 20000; ++i) preds += " (g" + std::to_string(i) + ")";
  const std::string domain =
      "(define (domain t) (:predicates (g)" + preds + ") (:action s :parameters () :effect (g)))";
  const std::string problem = "(define (problem tp) (:domain t) (:init" + init + ") (:goal (g)))";
  ParseOptions o;
  o.time_limit_s = 1e-9;  // over at the first look at the clock, after 4096 tokens
  try {
    parse_sources({Source{"d.pddl", domain}, Source{"p.pddl", problem}}, o);
    FAIL() << "expected ParseBudgetExceeded";
  } catch (const ParseBudgetExceeded& e) {
    EXPECT_EQ(e.limit_s, 1e-9);
    EXPECT_EQ(e.stage, "reading 'd.pddl'");
    EXPECT_NE(std::string(e.what()).find("reading the PPDDL files stopped at its time limit of 1e-09 s while "
                                         "reading 'd.pddl'"),
              std::string::npos)
        << e.what();
  }
  o.time_limit_s = 0;  // none
  EXPECT_EQ(parse_sources({Source{"d.pddl", domain}, Source{"p.pddl", problem}}, o).problem.init.size(), 20000u);
  o.time_limit_s = -1;
  EXPECT_THROW(parse_sources({Source{"d.pddl", domain}, Source{"p.pddl", problem}}, o), std::invalid_argument);
}

}  // namespace
}  // namespace riskplan::ppddl
