// Issue 18's probe of the planning layer: inputs that took unbounded memory or time, or gave a
// silent wrong answer, and what they give now.

#include <gtest/gtest.h>

#include <string>

#include "test_ground_util.hpp"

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

}  // namespace
}  // namespace riskplan::ppddl
