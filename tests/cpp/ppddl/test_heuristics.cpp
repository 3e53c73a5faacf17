// Heuristics: admissibility against exact optima, LM-cut dominance over h_max, the paper's
// large problems, dead ends, negative costs.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"
#include "test_ground_util.hpp"

namespace riskplan::ppddl {
namespace {

using testing::explore;
using testing::ground_files;
using testing::ground_text;
using testing::max_goal_probability;
using testing::min_expected_cost;
using testing::seed;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::vector<std::string>> small_problems() {
  return {
      {"seed-ppddl/3states/SonarAUVDomain.pddl", "seed-ppddl/3states/SonarAUVProblem.pddl"},
      {"seed-ppddl/5states/SonarAUVDomain.pddl", "seed-ppddl/5states/SonarAUVProblem.pddl"},
      {"seed-ppddl/6states/SonarAUVDomain.pddl", "seed-ppddl/6states/SonarAUVProblem.pddl"},
      {"seed-ppddl/10states/SonarAUVDomain.pddl", "seed-ppddl/10states/SonarAUVProblem.pddl"},
      {"ippc/ippc2008-triangle-tireworld/p01.pddl"},
      {"ippc/ippc2008-triangle-tireworld/p02.pddl"},
      {"ippc/ippc2006-tireworld/domain.pddl", "ippc/ippc2006-tireworld/p01.pddl"},
      {"ippc/ippc2006-tireworld/domain.pddl", "ippc/ippc2006-tireworld/p03.pddl"},
      {"ippc/ippc2006-elevators/p01.pddl"},
      {"ippc/ippc2008-blocksworld/p01.pddl"},
  };
}

TEST(Heuristics, AdmissibleAndLmCutDominatesHMaxOnEveryState) {
  for (const auto& files : small_problems()) {
    SCOPED_TRACE(files.back());
    GroundOptions o;
    o.costs = CostModel::Unit;
    auto m = ground_files(files, o);
    auto ex = explore(*m);
    auto opt = min_expected_cost(ex);
    auto prob = max_goal_probability(ex);
    auto hmax = m->heuristic(HeuristicKind::HMax);
    auto lmcut = m->heuristic(HeuristicKind::LmCut);
    auto hadd = m->heuristic(HeuristicKind::HAdd);
    auto ff = m->heuristic(HeuristicKind::FF);
    auto zero = m->heuristic(HeuristicKind::Zero);
    std::size_t strictly_better = 0, finite = 0;
    for (mdp::StateId s = 0; s < ex.size(); ++s) {
      const double a = hmax(s), b = lmcut(s), c = hadd(s), d = ff(s);
      EXPECT_EQ(zero(s), 0.0);
      if (ex.goal[s]) {
        EXPECT_EQ(a, 0.0);
        EXPECT_EQ(b, 0.0);
        EXPECT_EQ(d, 0.0);
        continue;
      }
      EXPECT_GE(a, 1.0 - 1e-9) << "a non-goal state needs at least one action";
      EXPECT_GE(b, a - 1e-9) << m->state_label(s);
      EXPECT_GE(c, a - 1e-9);
      EXPECT_LE(d, c + 1e-9);
      if (std::isfinite(opt[s])) {
        ++finite;
        EXPECT_LE(a, opt[s] + 1e-7) << m->state_label(s);
        EXPECT_LE(b, opt[s] + 1e-7) << m->state_label(s);
        EXPECT_TRUE(std::isfinite(c));
        EXPECT_TRUE(std::isfinite(d));
      }
      if (std::isinf(b)) {
        // a relaxed dead end is a real one
        EXPECT_TRUE(std::isinf(a));
        EXPECT_EQ(prob[s], 0.0) << m->state_label(s);
      }
      if (b > a + 1e-9) ++strictly_better;
    }
    EXPECT_GT(finite, 0u);
    (void)strictly_better;
  }
}

TEST(Heuristics, LmCutBeatsHMaxOnSeedProblems) {
  auto m = seed("6states");
  const auto s = m->initial_state();
  // h_max: one move plus one inspection, which succeeds with probability 0.9 and otherwise
  // changes nothing (expected cost 1/0.9); LM-cut counts every landmark (5 actions without the
  // self-loop correction) and more with it, below the exact optimum 6.16374 of the explicit
  // solve.
  EXPECT_NEAR(m->heuristic(HeuristicKind::HMax)(s), 1 + 1 / 0.9, 1e-12);
  const double lmcut = m->heuristic(HeuristicKind::LmCut)(s);
  EXPECT_GE(lmcut, 5.0 + (1 / 0.9 - 1) - 1e-9);
  auto ex = explore(*m);
  EXPECT_LE(lmcut, min_expected_cost(ex)[s] + 1e-9);
}

// An action that fails to a no-op with probability 1 - p is worth cost/p in expectation; the
// relaxation charges exactly that, and it is still a lower bound (here it is exact).
TEST(Heuristics, SelfLoopAwareCostIsExactOnRetries) {
  const char* domain = R"(
(define (domain retry)
  (:requirements :strips :probabilistic-effects :conditional-effects)
  (:predicates (a) (b) (c) (g))
  (:action try-a :parameters () :precondition () :effect (probabilistic 1/4 (a)))
  (:action try-b :parameters () :precondition (a) :effect (and (probabilistic 1/2 (b)) (when (c) (g))))
  (:action sure :parameters () :precondition (b) :effect (g)))
)";
  auto m = ground_text(domain, "(define (problem x) (:domain retry) (:init) (:goal (g)))");
  auto ex = explore(*m);
  const auto opt = min_expected_cost(ex);
  EXPECT_NEAR(opt[0], 4 + 2 + 1, 1e-9);
  // try-b's conditional effect is not statically empty, so only try-a's 3/4 and try-b's 1/2
  // no-op mass count: h_max = LM-cut = 4 + 2 + 1 on the initial state
  for (auto k : {HeuristicKind::HMax, HeuristicKind::LmCut}) {
    auto h = m->heuristic(k);
    EXPECT_NEAR(h(0), 7.0, 1e-9) << to_string(k);
    for (mdp::StateId s = 0; s < ex.size(); ++s) EXPECT_LE(h(s), opt[s] + 1e-9) << to_string(k) << m->state_label(s);
  }
}

// For gamma < 1 the macro action "repeat until something changes" costs c + ln((1 - q) / (1 -
// q e^{lambda c})) / lambda in certainty-equivalent units. On the retry chain above, whose runs
// are independent geometric repetitions, the certainty equivalent is the sum of these, so the
// risk-averse LM-cut is exact at the initial state, and it is a lower bound on every state.
TEST(Heuristics, RiskAverseRelaxedCostIsExactOnRetries) {
  const char* domain = R"(
(define (domain retry)
  (:requirements :strips :probabilistic-effects :conditional-effects)
  (:predicates (a) (b) (c) (g))
  (:action try-a :parameters () :precondition () :effect (probabilistic 1/4 (a)))
  (:action try-b :parameters () :precondition (a) :effect (and (probabilistic 1/2 (b)) (when (c) (g))))
  (:action sure :parameters () :precondition (b) :effect (g)))
)";
  auto m = ground_text(domain, "(define (problem x) (:domain retry) (:init) (:goal (g)))");
  std::vector<mdp::StateId> ids;
  const auto ex = mdp::build_explicit(*m, 1000, false, &ids);
  for (double gamma : {0.95, 0.85, 0.8}) {
    const double lambda = -std::log(gamma);
    auto macro = [&](double q) { return 1 + std::log((1 - q) / (1 - q * std::exp(lambda))) / lambda; };
    const double closed = macro(0.75) + macro(0.5) + 1;
    mdp::SolveOptions so;
    so.gamma = gamma;
    so.epsilon = 1e-10;
    const auto sol = mdp::solve(ex, so);
    ASSERT_TRUE(sol.feasible);
    EXPECT_NEAR(sol.certainty_equivalent, closed, 1e-7) << gamma;
    for (auto k : {HeuristicKind::HMax, HeuristicKind::LmCut}) {
      auto h = m->heuristic(k, gamma);
      EXPECT_NEAR(h(ids[0]), closed, 1e-9) << to_string(k) << " gamma " << gamma;
      EXPECT_GT(h(ids[0]), m->heuristic(k)(ids[0]) + 0.1);  // strictly tighter than the gamma = 1 bound
      for (mdp::StateId s = 0; s < ex.num_states(); ++s) EXPECT_LE(h(ids[s]), sol.value[s] + 1e-9);
    }
  }
  // q e^{lambda} = 3 / (4 gamma) >= 1 for try-a at gamma <= 3/4: no finite certainty equivalent; the bound is huge.
  EXPECT_GE(m->heuristic(HeuristicKind::LmCut, 0.7)(ids[0]), 1e11);
  EXPECT_GE(m->heuristic(HeuristicKind::LmCut, 0.74)(ids[0]), 1e11);
  EXPECT_LT(m->heuristic(HeuristicKind::LmCut, 0.76)(ids[0]), 1e3);
  EXPECT_THROW(m->heuristic(HeuristicKind::LmCut, 0.0), std::invalid_argument);
  EXPECT_THROW(m->heuristic(HeuristicKind::LmCut, 1.5), std::invalid_argument);
}

// The risk-averse heuristics are lower bounds on the optimal certainty equivalent of every
// state of the explicit-size problems, at several gamma.
TEST(Heuristics, RiskAverseBoundsAreAdmissible) {
  for (const auto& files : small_problems()) {
    SCOPED_TRACE(files.back());
    GroundOptions o;
    o.costs = CostModel::Unit;
    auto m = ground_files(files, o);
    std::vector<mdp::StateId> ids;
    const auto ex = mdp::build_explicit(*m, 200000, false, &ids);
    for (double gamma : {0.9, 0.6}) {
      mdp::SolveOptions so;
      so.gamma = gamma;
      const auto sol = mdp::solve(ex, so);
      auto h = m->heuristic(HeuristicKind::LmCut, gamma);
      auto hmax = m->heuristic(HeuristicKind::HMax, gamma);
      for (mdp::StateId s = 0; s < ex.num_states(); ++s) {
        if (!std::isfinite(sol.lower_value[s])) continue;
        // clamped at the dead-end penalty as search() does
        EXPECT_LE(std::min(h(ids[s]), so.dead_end_penalty), sol.value[s] + 1e-6) << gamma << " " << s;
        EXPECT_LE(std::min(hmax(ids[s]), so.dead_end_penalty), sol.value[s] + 1e-6) << gamma << " " << s;
      }
    }
  }
}

// Landmark inheritance (LM-cut as a SuccessorBoundHeuristic): the successor bounds of a state
// and the values of its successors computed from its landmarks (value_from: the inherited
// landmarks plus an LM-cut on the costs they leave) are lower bounds on the optimum of every
// successor, at gamma = 1 and gamma < 1, also along walks where each value is inherited from
// the previous one; value_from is never below the successor bound it refines.
TEST(Heuristics, InheritedLandmarksAreAdmissible) {
  for (const auto& files : small_problems()) {
    SCOPED_TRACE(files.back());
    GroundOptions o;
    o.costs = CostModel::Unit;
    auto m = ground_files(files, o);
    std::vector<mdp::StateId> ids;
    const auto ex = mdp::build_explicit(*m, 200000, false, &ids);
    std::vector<std::uint32_t> index_of(m->num_states(), ~0u);
    for (std::uint32_t i = 0; i < ids.size(); ++i) index_of[ids[i]] = i;
    for (double gamma : {1.0, 0.9}) {
      SCOPED_TRACE(gamma);
      mdp::SolveOptions so;
      so.gamma = gamma;
      const auto sol = mdp::solve(ex, so);
      auto optimum = [&](mdp::StateId t) { return sol.value[index_of.at(t)]; };
      auto admissible = [&](double h, mdp::StateId t) {
        return std::min(h, so.dead_end_penalty) <= optimum(t) + 1e-6 * std::max(1.0, std::abs(optimum(t)));
      };
      std::vector<double> bound;
      std::vector<mdp::Outcome> out;
      std::size_t checked = 0, refined = 0;
      // one state after another, each with a fresh heuristic (no cached successor values)
      const std::size_t stride = std::max<std::size_t>(1, ids.size() / 150);
      for (std::size_t i = 0; i < ids.size(); i += stride) {
        const mdp::StateId s = ids[i];
        if (m->is_goal(s)) continue;
        auto h = m->heuristic(HeuristicKind::LmCut, gamma);
        auto* impl = h.target<mdp::BoundedHeuristic>()->impl.get();
        if (!std::isfinite(impl->value(s))) continue;
        impl->successor_bounds(s, bound);
        ASSERT_EQ(bound.size(), m->num_actions(s));
        for (std::size_t a = 0; a < bound.size(); ++a) {
          m->outcomes(s, a, out);
          for (const auto& x : out) {
            if (x.target == s) continue;
            EXPECT_TRUE(admissible(bound[a], x.target)) << m->state_label(x.target);
            const double v = impl->value_from(x.target, s, a);
            EXPECT_TRUE(admissible(v, x.target)) << v << " > " << optimum(x.target) << " at " << m->state_label(x.target);
            EXPECT_GE(v, bound[a] - 1e-9);
            ++checked;
            refined += v > bound[a] + 1e-9;
          }
        }
      }
      EXPECT_GT(checked, 0u);
      // walks: every state evaluated from the landmarks of the one before (inheritance chains)
      std::uint64_t rng = 12345;
      for (int walk = 0; walk < 20; ++walk) {
        auto h = m->heuristic(HeuristicKind::LmCut, gamma);
        auto* impl = h.target<mdp::BoundedHeuristic>()->impl.get();
        mdp::StateId s = m->initial_state();
        impl->value(s);
        for (int step = 0; step < 40 && !m->is_goal(s) && m->num_actions(s) > 0; ++step) {
          rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
          const std::size_t a = (rng >> 33) % m->num_actions(s);
          m->outcomes(s, a, out);
          const mdp::Outcome& x = out[(rng >> 13) % out.size()];
          if (x.target == s) continue;
          const double v = impl->value_from(x.target, s, a);
          EXPECT_TRUE(admissible(v, x.target)) << "walk " << walk << " step " << step;
          s = x.target;
        }
      }
      (void)refined;
    }
  }
}

// A negative precondition on an atom that no action deletes: once the atom holds, the action is
// gone for good, and the heuristics see it (a real dead end gets infinity, not a finite value).
TEST(Heuristics, NeverDeletedAtomsDisableNegativePreconditions) {
  const char* domain = R"(
(define (domain broken)
  (:requirements :strips :probabilistic-effects :negative-preconditions)
  (:predicates (broken) (done) (there))
  (:action risky-move :parameters () :precondition (not (there))
     :effect (and (there) (probabilistic 1/2 (broken))))
  (:action work :parameters () :precondition (and (there) (not (broken))) :effect (done)))
)";
  auto m = ground_text(domain, "(define (problem x) (:domain broken) (:init) (:goal (done)))");
  auto ex = explore(*m);
  const auto prob = max_goal_probability(ex);
  std::size_t dead = 0;
  for (mdp::StateId s = 0; s < ex.size(); ++s) {
    if (ex.goal[s]) continue;
    for (auto k : {HeuristicKind::HMax, HeuristicKind::LmCut, HeuristicKind::HAdd, HeuristicKind::FF}) {
      const double v = m->heuristic(k)(s);
      if (prob[s] == 0.0) EXPECT_EQ(v, kInf) << to_string(k) << " " << m->state_label(s);
      else EXPECT_TRUE(std::isfinite(v)) << to_string(k) << " " << m->state_label(s);
    }
    dead += prob[s] == 0.0;
  }
  EXPECT_EQ(dead, 1u);  // (there) (broken): work is never applicable again
}

TEST(Heuristics, LargeSeedProblemsNearKnownPlanLengths) {
  // The original planner's plan lengths: 40 -> 66, 50 -> 86; h_max is about 2 there. The
  // nominal plan counts one attempt per inspection, while the expected cost counts 1/0.9 (an
  // inspection fails to a no-op with probability 0.1), which the self-loop-aware LM-cut sees:
  // it may exceed the nominal length but never the expected cost of a plan (at most one
  // inspection per goal plus one move per goal waypoint and one to the final point).
  const struct {
    const char* size;
    double length, inspections;
  } cases[] = {{"40states", 66, 32}, {"50states", 86, 42}};
  for (const auto& [size, length, inspections] : cases) {
    SCOPED_TRACE(size);
    auto m = seed(size);
    const auto s = m->initial_state();
    const double hmax = m->heuristic(HeuristicKind::HMax)(s);
    const double lmcut = m->heuristic(HeuristicKind::LmCut)(s);
    EXPECT_LE(hmax, 3.0);
    EXPECT_LE(lmcut, inspections / 0.9 + inspections + 1 + 1e-9);
    EXPECT_GE(lmcut, 0.95 * length);
    EXPECT_GE(m->heuristic(HeuristicKind::FF)(s), lmcut - 1e-9);
  }
}

const char* kDeadEndDomain = R"(
(define (domain d)
  (:requirements :strips :probabilistic-effects :negative-preconditions)
  (:predicates (tool) (p) (q) (g))
  (:action risky :parameters () :precondition (and (tool) (not (p)))
     :effect (probabilistic 1/2 (p) 1/2 (not (tool))))
  (:action finish :parameters () :precondition (and (p) (tool)) :effect (g))
  (:action other :parameters () :precondition (q) :effect (g)))
)";

TEST(Heuristics, RelaxedDeadEndIsInfinity) {
  auto m = ground_text(kDeadEndDomain, "(define (problem x) (:domain d) (:init (tool)) (:goal (g)))");
  auto ex = explore(*m);
  auto prob = max_goal_probability(ex);
  EXPECT_NEAR(prob[0], 0.5, 1e-12);
  std::size_t dead = 0;
  for (mdp::StateId s = 0; s < ex.size(); ++s) {
    if (ex.goal[s] || !ex.actions[s].empty()) continue;
    ++dead;  // the tool is lost: nothing is applicable and nothing re-adds it
    for (auto k : {HeuristicKind::HMax, HeuristicKind::LmCut, HeuristicKind::HAdd, HeuristicKind::FF})
      EXPECT_EQ(m->heuristic(k)(s), kInf) << to_string(k) << " " << m->state_label(s);
  }
  EXPECT_EQ(dead, 1u);
  EXPECT_EQ(m->heuristic(HeuristicKind::LmCut)(0), 2.0);
  // a goal that no action can ever make true: infinite from the start
  auto u = ground_text(kDeadEndDomain, "(define (problem x) (:domain d) (:init (tool)) (:goal (and (g) (q))))");
  const auto s0 = u->initial_state();
  for (auto k : {HeuristicKind::HMax, HeuristicKind::LmCut, HeuristicKind::HAdd, HeuristicKind::FF})
    EXPECT_EQ(u->heuristic(k)(s0), kInf) << to_string(k);
}

TEST(Heuristics, NegativeCostsRefuseAdmissibleHeuristics) {
  const char* domain = R"(
(define (domain r)
  (:requirements :strips :rewards)
  (:predicates (a) (g))
  (:action bonus :parameters () :precondition (not (a)) :effect (and (a) (increase (reward) 5)))
  (:action go :parameters () :precondition (a) :effect (and (g) (decrease (reward) 1))))
)";
  auto m = ground_text(domain, "(define (problem x) (:domain r) (:init) (:goal (g)) (:metric maximize (reward)))");
  EXPECT_TRUE(m->stats().negative_costs);
  EXPECT_THROW(m->heuristic(HeuristicKind::HMax), std::invalid_argument);
  EXPECT_THROW(m->heuristic(HeuristicKind::LmCut), std::invalid_argument);
  const auto s0 = m->initial_state();
  EXPECT_EQ(m->heuristic(HeuristicKind::HAdd)(s0), 1.0);  // max(-5, 0) + 1
  EXPECT_EQ(m->heuristic(HeuristicKind::FF)(s0), 1.0);
  EXPECT_EQ(m->heuristic(HeuristicKind::Zero)(s0), 0.0);
}

TEST(Heuristics, ConditionalEffectsShareTheActionCost) {
  // one action achieves both goals through two conditional effects: LM-cut must not count it
  // twice (which a naive split into two actions of cost 1 would)
  const char* domain = R"(
(define (domain c)
  (:requirements :strips :conditional-effects)
  (:predicates (c1) (c2) (g1) (g2))
  (:action both :parameters () :precondition () :effect (and (when (c1) (g1)) (when (c2) (g2)))))
)";
  auto m = ground_text(domain, "(define (problem x) (:domain c) (:init (c1) (c2)) (:goal (and (g1) (g2))))");
  const auto s0 = m->initial_state();
  EXPECT_EQ(m->heuristic(HeuristicKind::LmCut)(s0), 1.0);
  EXPECT_EQ(m->heuristic(HeuristicKind::HMax)(s0), 1.0);
  EXPECT_EQ(m->heuristic(HeuristicKind::FF)(s0), 1.0);
  EXPECT_EQ(m->heuristic(HeuristicKind::HAdd)(s0), 2.0);
}

TEST(Heuristics, FileCostsUseTheCheapestOutcome) {
  const char* domain = R"(
(define (domain t)
  (:requirements :strips :probabilistic-effects :action-costs)
  (:predicates (g))
  (:functions (total-cost))
  (:action go :parameters () :precondition ()
     :effect (and (g) (probabilistic 1/2 (increase (total-cost) 4) 1/2 (increase (total-cost) 2)))))
)";
  auto m = ground_text(domain, "(define (problem x) (:domain t) (:init) (:goal (g)) (:metric minimize (total-cost)))");
  const auto s0 = m->initial_state();
  EXPECT_EQ(m->heuristic(HeuristicKind::HMax)(s0), 2.0);
  EXPECT_EQ(m->heuristic(HeuristicKind::LmCut)(s0), 2.0);
}

// The replanner's guide names FF's helpful actions: the applicable actions its relaxed plan
// uses. Two keys open two doors; the goal needs door a only, so from the start the relaxed plan
// is (take ka, open a): take ka is preferred, take kb (useless) and nothing else is.
TEST(Heuristics, ReplanHeuristicPrefersTheRelaxedPlansApplicableActions) {
  const char* domain = R"(
(define (domain doors)
  (:requirements :strips)
  (:predicates (key-a) (key-b) (open-a) (open-b) (out))
  (:action take-ka :parameters () :precondition () :effect (key-a))
  (:action take-kb :parameters () :precondition () :effect (key-b))
  (:action open-a :parameters () :precondition (key-a) :effect (open-a))
  (:action open-b :parameters () :precondition (key-b) :effect (open-b))
  (:action leave :parameters () :precondition (open-a) :effect (out)))
)";
  auto m = ground_text(domain, "(define (problem x) (:domain doors) (:init) (:goal (out)))");
  const mdp::Heuristic h = m->replan_heuristic();
  const auto* ph = h.target<mdp::PreferredHeuristic>();
  ASSERT_NE(ph, nullptr) << "replan_heuristic() must name its preferred actions";
  auto labels_of = [&](mdp::StateId s, const std::vector<std::uint32_t>& idx) {
    std::vector<std::string> out;
    for (auto a : idx) out.push_back(m->action_label(s, a));
    return out;
  };
  const auto s0 = m->initial_state();
  std::vector<std::uint32_t> pref;
  EXPECT_EQ(ph->impl->value(s0, pref), 3.0);  // take-ka, open-a, leave (the goal unit costs nothing)
  EXPECT_EQ(h(s0), 3.0);
  EXPECT_EQ(labels_of(s0, pref), std::vector<std::string>{"(take-ka)"});
  // After take-ka: open-a is the only helpful action (take-kb stays applicable, not preferred).
  std::vector<mdp::Outcome> out;
  mdp::StateId s1 = s0;
  for (std::size_t a = 0; a < m->num_actions(s0); ++a)
    if (m->action_label(s0, a) == "(take-ka)") {
      m->outcomes(s0, a, out);
      s1 = out.at(0).target;
    }
  ASSERT_NE(s1, s0);
  EXPECT_EQ(ph->impl->value(s1, pref), 2.0);
  EXPECT_EQ(labels_of(s1, pref), std::vector<std::string>{"(open-a)"});
  // Asked again (cached), the same answer; a state no goal is reachable from has none.
  EXPECT_EQ(ph->impl->value(s1, pref), 2.0);
  EXPECT_EQ(labels_of(s1, pref), std::vector<std::string>{"(open-a)"});
  auto u = ground_text(kDeadEndDomain, "(define (problem x) (:domain d) (:init (tool)) (:goal (and (g) (q))))");
  const mdp::Heuristic hu = u->replan_heuristic();
  pref = {7};
  EXPECT_EQ(hu.target<mdp::PreferredHeuristic>()->impl->value(u->initial_state(), pref), kInf);
  EXPECT_TRUE(pref.empty());
}

// A universally quantified precondition: "open" and "finish" both need every person ready, so
// the ready atoms are preconditions of exactly the same actions and the relaxation shares them
// as one fact made by a free unit. With k persons not ready, in the relaxation
// h_max = [k > 0] + [not open] + 1; h_add = k + 1 when open, else (k + 1) + k + 1 (finish counts
// the ready atoms once more); FF and LM-cut = k + [not open] + 1, the optimum (deterministic
// unit costs), and so is the replanning FF (every action 1): the shared unit costs nothing
// under every criterion.
TEST(Heuristics, SharedUniversalPreconditionKeepsTheRelaxedValues) {
  const char* domain = R"(
(define (domain gate)
  (:requirements :typing :universal-preconditions)
  (:types person)
  (:predicates (ready ?p - person) (open) (done))
  (:action prepare :parameters (?p - person) :precondition (not (ready ?p)) :effect (ready ?p))
  (:action open-gate :parameters () :precondition (forall (?p - person) (ready ?p)) :effect (open))
  (:action finish :parameters () :precondition (and (open) (forall (?p - person) (ready ?p))) :effect (done)))
)";
  auto m = ground_text(domain,
                       "(define (problem g) (:domain gate) (:objects a b c d - person) (:init) (:goal (done)))");
  auto ex = explore(*m);
  ASSERT_EQ(ex.size(), 16u + 2);  // the ready subsets, then open, then the goal
  const auto opt = min_expected_cost(ex);
  auto hmax = m->heuristic(HeuristicKind::HMax);
  auto hadd = m->heuristic(HeuristicKind::HAdd);
  auto ff = m->heuristic(HeuristicKind::FF);
  auto lmcut = m->heuristic(HeuristicKind::LmCut);
  auto replan = m->replan_heuristic();
  for (mdp::StateId s = 0; s < ex.size(); ++s) {
    if (ex.goal[s]) continue;
    const std::string label = m->state_label(s);
    int k = 4;
    for (const char* p : {"(ready a)", "(ready b)", "(ready c)", "(ready d)"})
      if (label.find(p) != std::string::npos) --k;
    const int closed = label.find("(open)") == std::string::npos ? 1 : 0;
    SCOPED_TRACE(label);
    EXPECT_NEAR(hmax(s), (k > 0 ? 1 : 0) + closed + 1, 1e-12);
    EXPECT_NEAR(hadd(s), closed ? 2 * k + 2 : k + 1, 1e-12);
    EXPECT_NEAR(ff(s), k + closed + 1, 1e-12);
    EXPECT_NEAR(lmcut(s), k + closed + 1, 1e-12);
    EXPECT_NEAR(replan(s), k + closed + 1, 1e-12);
    EXPECT_NEAR(opt[s], k + closed + 1, 1e-9);
  }
}

TEST(Heuristics, NamesRoundTrip) {
  for (auto k : {HeuristicKind::Zero, HeuristicKind::HMax, HeuristicKind::LmCut, HeuristicKind::HAdd, HeuristicKind::FF})
    EXPECT_EQ(heuristic_kind_from_string(to_string(k)), k);
  EXPECT_EQ(heuristic_kind_from_string("LM-Cut"), HeuristicKind::LmCut);
  EXPECT_EQ(heuristic_kind_from_string("h_max"), HeuristicKind::HMax);
  EXPECT_THROW(heuristic_kind_from_string("blind"), std::invalid_argument);
  EXPECT_TRUE(is_admissible(HeuristicKind::LmCut));
  EXPECT_FALSE(is_admissible(HeuristicKind::FF));
  EXPECT_FALSE(is_admissible(HeuristicKind::HAdd));
}

}  // namespace
}  // namespace riskplan::ppddl
