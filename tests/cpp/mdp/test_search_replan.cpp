// The replanning base policy of anytime stops (SearchOptions::replan): where the greedy incumbent
// on lower-bound values loops on a plateau, determinization replanning reaches the goal, and its
// estimate stays honest (seeded, chosen without random draws, intervals covering the exact
// value). Stops come from SearchOptions::expansion_limit (deterministic).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>

#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;

namespace {

/// Two lanes 0..n: state 2 i + l is position i on lane l, the goal is position n (either lane).
/// Action 0 "switch" changes lane (cost 1); action 1 "forward" moves on with probability 0.8 and
/// stays with 0.2 (cost 1). The optimum is forward everywhere, E[C] = (n - i) / 0.8. With h = 0
/// every successor outside the envelope is valued 0, so the greedy lookahead ties switch and
/// forward (Q = 1 + 0.2 * 0) and takes the first: it switches lanes forever.
class Lanes : public ImplicitModel {
 public:
  explicit Lanes(int n) : n_(static_cast<StateId>(n)) {}
  StateId initial_state() override { return 0; }
  bool is_goal(StateId s) override { return s / 2 == n_; }
  std::size_t num_actions(StateId s) override { return is_goal(s) ? 0 : 2; }
  void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) override {
    if (a == 0) out = {{s ^ 1u, 1.0, 1.0}};
    else out = {{s + 2, 0.8, 1.0}, {s, 0.2, 1.0}};
  }
  std::string action_label(StateId, std::size_t a) override { return a == 0 ? "switch" : "forward"; }
  std::string state_label(StateId s) override { return std::to_string(s / 2) + "/" + std::to_string(s % 2); }
  std::size_t num_states() const override { return 2 * (static_cast<std::size_t>(n_) + 1); }

 private:
  StateId n_;
};

SearchOptions stop_after(std::size_t expansions, std::size_t rollouts, std::uint64_t seed = 3) {
  SearchOptions so;
  so.anytime = true;
  so.expansion_limit = expansions;
  so.completion_limit = 0;  // no closure completion: the stop is estimated
  so.rollouts = rollouts;
  so.rollout_horizon = 500;
  so.seed = seed;
  return so;
}

SearchResult search_lanes(int n, const SearchOptions& so) {
  Lanes m(n);
  const Heuristic zero = [](StateId) { return 0.0; };
  return search(m, zero, SolveOptions{}, so);
}

}  // namespace

TEST(ReplanBasePolicy, GreedyIncumbentLoopsOnThePlateau) {
  SearchOptions so = stop_after(4, 200);
  so.replan = false;
  const auto r = search_lanes(20, so);
  ASSERT_EQ(r.status, SearchStatus::Estimated) << r.message;
  EXPECT_EQ(r.estimate.policy, "greedy");
  EXPECT_EQ(r.estimate.runs, 200u);
  EXPECT_EQ(r.estimate.goal_runs, 0u);
  EXPECT_EQ(r.estimate.truncated_runs, 200u);  // switching lanes until the horizon
  EXPECT_EQ(r.estimate.replans, 0u);
}

TEST(ReplanBasePolicy, ReplanningReachesTheGoalWhereTheGreedyIncumbentLoops) {
  const int n = 20;
  const auto r = search_lanes(n, stop_after(4, 400));
  ASSERT_EQ(r.status, SearchStatus::Estimated) << r.message;  // never certified by rollouts
  EXPECT_TRUE(std::isinf(r.upper_bound));
  EXPECT_TRUE(std::isnan(r.expected_cost));
  const RolloutEstimate& e = r.estimate;
  EXPECT_EQ(e.policy, "replan");
  EXPECT_FALSE(e.greedy_nominal_reaches_goal);  // it switches lanes back and forth
  ASSERT_EQ(e.runs, 400u);
  EXPECT_EQ(e.goal_runs, 400u);
  EXPECT_EQ(e.goal_probability, 1.0);
  EXPECT_EQ(e.truncated_runs, 0u);
  // Forward everywhere (breadth-first on h = 0 finds the shortest plan): E[C] = n / 0.8 = 25,
  // standard deviation sqrt(n 0.2) / 0.8 = 2.5.
  EXPECT_LE(e.expected_cost_ci.low, n / 0.8);
  EXPECT_GE(e.expected_cost_ci.high, n / 0.8);
  EXPECT_NEAR(e.cost_std, std::sqrt(n * 0.2) / 0.8, 0.5);
  EXPECT_GE(e.expected_cost_ci.high, r.lower_bound);
  // One plan search in all 400 runs: a "stay" outcome leaves the run off its plan's next state
  // but on a state of that plan (the one it stayed in), so the run follows the plan's rest from
  // there; every run's stays are resumes (about n * 0.25 per run, 2000 in all).
  EXPECT_EQ(e.replans, 1u);
  EXPECT_EQ(e.replans_failed, 0u);
  EXPECT_GT(e.replan_resumes, 400u * n / 8);
  EXPECT_LT(e.replan_resumes, 400u * n / 2);
  EXPECT_NE(r.message.find("determinization replanner"), std::string::npos) << r.message;
  // The chain is the nominal execution: forward from the start to the goal.
  ASSERT_GE(r.chain.num_states(), static_cast<std::size_t>(n + 1));
  EXPECT_EQ(r.plan_labels_by_chain_state[0], "forward");
}

// The choice of policy uses no random draws: every seed gets the replanner, the same seed the
// same estimate, another seed other runs.
TEST(ReplanBasePolicy, ChoiceDoesNotDependOnTheSeedAndTheEstimateDoes) {
  const SearchOptions a = stop_after(4, 300, 11);
  const auto ra = search_lanes(15, a), ra2 = search_lanes(15, a);
  ASSERT_EQ(ra.estimate.policy, "replan");
  EXPECT_EQ(ra.estimate.expected_cost, ra2.estimate.expected_cost);
  EXPECT_EQ(ra.estimate.cost_std, ra2.estimate.cost_std);
  EXPECT_EQ(ra.message, ra2.message);
  for (const std::uint64_t seed : {12, 13, 14}) {
    SearchOptions c = a;
    c.seed = seed;
    const auto rc = search_lanes(15, c);
    EXPECT_EQ(rc.estimate.policy, "replan") << seed;
    EXPECT_EQ(rc.lower_bound, ra.lower_bound) << seed;
    EXPECT_NE(rc.estimate.expected_cost, ra.estimate.expected_cost) << seed;
  }
}

// A replanning heuristic of its own is the one the plan searches use, and +infinity marks states
// from which no plan is searched (dead for the runs).
TEST(ReplanBasePolicy, ReplanHeuristicIsUsedAndMarksDeadStates) {
  const int n = 12;
  Lanes m(n);
  const Heuristic zero = [](StateId) { return 0.0; };
  // Lane 1 is hopeless for this heuristic; distance to the goal on lane 0.
  const Heuristic dist = [&](StateId s) { return s % 2 == 1 ? INFINITY : static_cast<double>(n - s / 2); };
  SearchOptions so = stop_after(4, 200);
  so.replan_heuristic = &dist;
  const auto r = search(m, zero, SolveOptions{}, so);
  ASSERT_EQ(r.estimate.policy, "replan") << r.message;
  EXPECT_EQ(r.estimate.goal_runs, 200u);
  // A plan search from position i takes at most 2 (n - i) states from its open list: each
  // position on lane 0 and its lane-1 neighbour, which the heuristic finds dead.
  EXPECT_LE(r.estimate.replan_expansions, 2 * static_cast<std::size_t>(n) * r.estimate.replans);
  // Every state dead for the replanner: no plan from the initial state, so the greedy incumbent
  // is estimated (and the message says why).
  const Heuristic none = [](StateId) { return INFINITY; };
  so.replan_heuristic = &none;
  const auto d = search(m, zero, SolveOptions{}, so);
  EXPECT_EQ(d.estimate.policy, "greedy");
  EXPECT_EQ(d.estimate.replans, 1u);
  EXPECT_EQ(d.estimate.goal_runs, 0u);
  EXPECT_NE(d.message.find("found no plan"), std::string::npos) << d.message;
}

TEST(ReplanBasePolicy, SearchGivingUpFallsBackToTheGreedyAction) {
  SearchOptions so = stop_after(4, 100);
  so.replan_expansion_limit = 1;  // too small to find any plan of 20 steps
  const auto r = search_lanes(20, so);
  EXPECT_EQ(r.estimate.replans, 1u);
  EXPECT_EQ(r.estimate.replans_failed, 1u);
  EXPECT_EQ(r.estimate.policy, "greedy");
  EXPECT_EQ(r.estimate.goal_runs, 0u);
}

TEST(ReplanBasePolicy, InvalidReplanOptionsAreRejected) {
  SearchOptions so = stop_after(4, 10);
  so.replan_expansion_limit = 0;
  try {
    search_lanes(5, so);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("replan_expansion_limit"), std::string::npos) << e.what();
  }
  so.replan = false;  // irrelevant when replanning is off
  EXPECT_NO_THROW(search_lanes(5, so));
  for (const double bad : {-0.1, 1.5, std::nan("")}) {
    SearchOptions o = stop_after(4, 10);
    o.replan_likely_ratio = bad;
    try {
      search_lanes(5, o);
      FAIL() << "expected std::invalid_argument for " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("replan_likely_ratio"), std::string::npos) << e.what();
    }
  }
}

namespace {
/// States 0 (start), 1, 2, 3 (goal), 4 (far). Start: "walk" to 1 or "jump": the goal with
/// probability 0.1, far with 0.9. 1 walks to 2; 2 walks to the goal (or, @p road_to_goal false,
/// back to the start); far walks back to the start. Every step costs 1.
class Shortcut : public ImplicitModel {
 public:
  explicit Shortcut(bool road_to_goal) : road_(road_to_goal) {}
  StateId initial_state() override { return 0; }
  bool is_goal(StateId s) override { return s == 3; }
  std::size_t num_actions(StateId s) override { return s == 3 ? 0 : s == 0 ? 2 : 1; }
  void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) override {
    if (s == 0 && a == 1) out = {{3, 0.1, 1.0}, {4, 0.9, 1.0}};
    else if (s == 0) out = {{1, 1.0, 1.0}};
    else if (s == 1) out = {{2, 1.0, 1.0}};
    else if (s == 2) out = {{road_ ? 3u : 0u, 1.0, 1.0}};
    else out = {{0, 1.0, 1.0}};
  }
  std::string action_label(StateId s, std::size_t a) override { return s == 0 && a == 1 ? "jump" : "walk"; }
  std::string state_label(StateId s) override { return std::to_string(s); }
  std::size_t num_states() const override { return 5; }

 private:
  bool road_;
};

RolloutEstimate shortcut_runs(bool road, double ratio, std::string* first_action = nullptr) {
  Shortcut m(road);
  const Heuristic zero = [](StateId) { return 0.0; };
  SearchOptions so;
  so.rollouts = 2000;
  so.rollout_horizon = 1000;
  so.seed = 11;
  so.replan_likely_ratio = ratio;
  const auto r = estimate_by_replanning(m, zero, SolveOptions{}, so);
  // The nominal chain starts at the initial state (model state 0).
  if (first_action && !r.chain_states.empty() && r.chain_states[0] == 0) *first_action = r.plan_labels_by_chain_state[0];
  return r.estimate;
}
}  // namespace

// The all-outcome plan from the start is the jump (one step, counting on the 1-in-10 outcome):
// each try costs the jump and, 9 times in 10, the walk back, E[C] = 1.9 / 0.1 = 19. The
// likely-outcome phase does not see the jump's goal outcome (0.1 < 0.5 x 0.9) and walks: E[C] = 3
// in every run.
TEST(ReplanBasePolicy, LikelyOutcomesFirstAvoidPlansThatCountOnLuck) {
  std::string first;
  const RolloutEstimate all = shortcut_runs(true, 0.0, &first);
  EXPECT_EQ(first, "jump");
  ASSERT_EQ(all.goal_runs, all.runs);
  EXPECT_LE(all.expected_cost_ci.low, 19.0);
  EXPECT_GE(all.expected_cost_ci.high, 19.0);
  EXPECT_EQ(all.replan_fallbacks, 0u);

  const RolloutEstimate likely = shortcut_runs(true, 0.5, &first);
  EXPECT_EQ(first, "walk");
  ASSERT_EQ(likely.goal_runs, likely.runs);
  EXPECT_EQ(likely.expected_cost, 3.0);
  EXPECT_EQ(likely.cost_std, 0.0);
  EXPECT_EQ(likely.replans, 1u);
  EXPECT_EQ(likely.replan_fallbacks, 0u);
  // A ratio above the jump's 0.1 / 0.9 keeps it out too; one below it lets it in.
  EXPECT_EQ(shortcut_runs(true, 0.2).expected_cost, 3.0);
  EXPECT_GT(shortcut_runs(true, 0.1).expected_cost, 10.0);
}

// Where only the unlikely outcome reaches the goal, the likely-outcome phase finds no plan and
// the all-outcome one is searched: the jump, E[C] = 19. The search from far, the only other one,
// joins that plan at the start in its likely-outcome phase (a plan's rest is followed whatever
// outcomes it counts on), so only the first fell back.
TEST(ReplanBasePolicy, LikelyOutcomePhaseFallsBackToAllOutcomes) {
  std::string first;
  const RolloutEstimate e = shortcut_runs(false, 0.5, &first);
  EXPECT_EQ(first, "jump");
  ASSERT_EQ(e.goal_runs, e.runs);
  EXPECT_EQ(e.replans, 2u);
  EXPECT_EQ(e.replan_fallbacks, 1u);
  EXPECT_EQ(e.replans_failed, 0u);
  EXPECT_EQ(e.replan_joins, 1u);
  EXPECT_LE(e.expected_cost_ci.low, 19.0);
  EXPECT_GE(e.expected_cost_ci.high, 19.0);
}

// A completed search is untouched by the replanning options.
TEST(ReplanBasePolicy, CompletedSearchIsUnchanged) {
  SearchOptions on;
  on.anytime = true;
  SearchOptions off = on;
  off.replan = false;
  const auto a = search_lanes(10, on), b = search_lanes(10, off);
  ASSERT_EQ(a.status, SearchStatus::Solved);
  EXPECT_EQ(a.states_expanded, b.states_expanded);
  EXPECT_EQ(a.upper_bound, b.upper_bound);
  EXPECT_NEAR(a.upper_bound, 10 / 0.8, 1e-6);
  EXPECT_EQ(a.estimate.runs, 0u);
}

namespace {

/// A line 0 .. n (goal n) with distractors: in line state i, actions 0 .. k - 1 lead into a side
/// chain of length L that ends in a dead end, action k moves on to i + 1 (all deterministic, cost
/// 1). Side chain states are numbered n + 1 + ((i k + a) L + d).
class Distractors : public ImplicitModel {
 public:
  Distractors(StateId n, StateId k, StateId len) : n_(n), k_(k), len_(len) {}
  StateId initial_state() override { return 0; }
  bool is_goal(StateId s) override { return s == n_; }
  bool on_line(StateId s) const { return s <= n_; }
  std::size_t num_actions(StateId s) override {
    if (on_line(s)) return s == n_ ? 0 : k_ + 1;
    return depth(s) + 1 < len_ ? 1 : 0;
  }
  void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) override {
    if (!on_line(s)) out = {{s + 1, 1.0, 1.0}};
    else if (a == k_) out = {{s + 1, 1.0, 1.0}};
    else out = {{n_ + 1 + (s * k_ + static_cast<StateId>(a)) * len_, 1.0, 1.0}};
  }
  std::string action_label(StateId, std::size_t a) override { return a == k_ ? "forward" : "detour"; }
  std::string state_label(StateId s) override { return std::to_string(s); }
  std::size_t num_states() const override { return n_ + 1 + static_cast<std::size_t>(n_) * k_ * len_; }

 private:
  StateId depth(StateId s) const { return (s - n_ - 1) % len_; }
  StateId n_, k_, len_;
};

/// h = 1 off the goal (no guidance at all); the preferred action is action @p preferred on the
/// line, none on the side chains.
class FlatPreferring : public PreferredActionsHeuristic {
 public:
  FlatPreferring(Distractors& m, std::uint32_t preferred) : m_(m), preferred_(preferred) {}
  double value(StateId s) override { return m_.is_goal(s) ? 0.0 : 1.0; }
  double value(StateId s, std::vector<std::uint32_t>& preferred) override {
    preferred.clear();
    if (m_.on_line(s) && !m_.is_goal(s)) preferred.push_back(preferred_);
    ++calls;
    return value(s);
  }
  std::size_t calls = 0;

 private:
  Distractors& m_;
  std::uint32_t preferred_;
};

SearchResult replan_distractors(Distractors& m, const Heuristic& h) {
  SearchOptions so;
  so.rollouts = 5;
  so.rollout_horizon = 100;
  so.replan_expansion_limit = 100'000;
  return estimate_by_replanning(m, h, SolveOptions{}, so);
}

}  // namespace

// Preferred actions (PreferredHeuristic) guide the plan search where the heuristic is flat: the
// second open list holds the successors through preferred actions and takes every other turn,
// so the plan along the line takes about two expansions per step, where the single open list
// (breadth-first among equal values) wades through every side chain.
TEST(ReplanBasePolicy, PreferredActionsGuideThePlanSearchOnAPlateau) {
  const StateId n = 12, k = 3, len = 30;
  Distractors m(n, k, len);
  auto flat = std::make_shared<FlatPreferring>(m, k);
  const Heuristic plain = [&](StateId s) { return flat->value(s); };
  const Heuristic guided = PreferredHeuristic{flat};
  const auto a = replan_distractors(m, plain);
  const auto b = replan_distractors(m, guided);
  for (const auto* r : {&a, &b}) {
    ASSERT_EQ(r->status, SearchStatus::Estimated) << r->message;
    EXPECT_EQ(r->estimate.runs, 5u);
    EXPECT_EQ(r->estimate.goal_runs, 5u);
    EXPECT_EQ(r->estimate.expected_cost, static_cast<double>(n));  // the plan is the line
    EXPECT_EQ(r->estimate.replans, 1u);                           // deterministic: one plan
  }
  EXPECT_LE(b.estimate.replan_expansions, 2 * static_cast<std::size_t>(n));
  EXPECT_GT(a.estimate.replan_expansions, 4 * static_cast<std::size_t>(n));
  EXPECT_GT(flat->calls, 0u);  // the preferred actions were asked for
}

// The plan search is lazy: a (state, action) pair's successors are made only when the pair is
// taken from the open list. With the forward action listed first and a heuristic that falls
// along the line, every pair taken is a forward one, so no detour successor is ever computed
// (an eager search would compute all k + 1 successors of each of the n line states).
TEST(ReplanBasePolicy, PlanSearchComputesOnlyTheSuccessorsItTakes) {
  const StateId n = 20, k = 6, len = 3;
  struct ForwardFirst : Distractors {
    using Distractors::Distractors;
    std::size_t calls = 0;
    StateId k;
    void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) override {
      ++calls;
      // action 0 is forward, 1 .. k the detours
      Distractors::outcomes(s, on_line(s) ? (a == 0 ? k : a - 1) : a, out);
    }
  } m(n, k, len);
  m.k = k;
  const Heuristic dist = [&](StateId s) { return m.on_line(s) ? static_cast<double>(n - s) : INFINITY; };
  SearchOptions so;
  so.rollouts = 3;
  so.rollout_horizon = 100;
  const auto r = estimate_by_replanning(m, dist, SolveOptions{}, so);
  ASSERT_EQ(r.estimate.goal_runs, 3u) << r.message;
  EXPECT_EQ(r.estimate.expected_cost, static_cast<double>(n));
  EXPECT_EQ(r.estimate.replans, 1u);
  EXPECT_EQ(r.estimate.replan_expansions, static_cast<std::size_t>(n));  // the line's states, the goal not evaluated
  // The search's n forward pairs, each run's n steps and the nominal chain's n: no detour was
  // ever computed (eagerly, the search alone would make (k + 1) n of them).
  EXPECT_EQ(m.calls, static_cast<std::size_t>(n) * (1 + 3 + 1));
}

// Plan repair: a replanning search ends where it reaches a state of a plan found before, whose
// rest the run then follows. On a line 0 .. n whose forward step slips into a side state with
// probability 0.3, from which one step leads back onto the line, every search after the first
// evaluates its start and joins the first plan at the next line state.
TEST(ReplanBasePolicy, SearchesAfterASlipJoinThePlanFoundBefore) {
  const StateId n = 15;
  class Slips : public ImplicitModel {
   public:
    explicit Slips(StateId n) : n_(n) {}
    StateId initial_state() override { return 0; }
    bool is_goal(StateId s) override { return s == n_; }
    std::size_t num_actions(StateId s) override { return s == n_ ? 0 : 1; }
    void outcomes(StateId s, std::size_t, std::vector<Outcome>& out) override {
      if (s < n_) out = {{s + 1, 0.7, 1.0}, {n_ + 1 + s, 0.3, 1.0}};  // forward, or slip aside
      else out = {{s - n_, 1.0, 1.0}};                                 // side state of i: back to i + 1
    }
    std::string action_label(StateId s, std::size_t) override { return s < n_ ? "forward" : "back"; }
    std::string state_label(StateId s) override { return std::to_string(s); }
    std::size_t num_states() const override { return 2 * static_cast<std::size_t>(n_) + 1; }

   private:
    StateId n_;
  } m(n);
  const Heuristic dist = [&](StateId s) { return static_cast<double>(s <= n ? n - s : 2 * n + 1 - s); };
  for (const double ratio : {0.0, 0.5}) {
    SearchOptions so;
    so.rollouts = 50;
    so.rollout_horizon = 200;
    so.replan_likely_ratio = ratio;
    const auto r = estimate_by_replanning(m, dist, SolveOptions{}, so);
    const RolloutEstimate& e = r.estimate;
    ASSERT_EQ(e.goal_runs, 50u) << r.message;
    ASSERT_GT(e.replans, 5u);  // the side states the runs slipped into, one search each
    EXPECT_EQ(e.replans_failed, 0u);
    EXPECT_EQ(e.replan_fallbacks, 0u);
    // All but the first and the one from the side state of n - 1, whose step back is the goal.
    EXPECT_EQ(e.replan_joins, e.replans - 2);
    // The first search evaluates 0 .. n - 1 and, on all outcomes, the side states of 0 .. n - 2
    // (the goal ends it); the likely-outcome one does not generate them (0.3 < 0.5 x 0.7). Every
    // later one evaluates only its start.
    const std::size_t first = ratio > 0 ? n : 2 * static_cast<std::size_t>(n) - 1;
    EXPECT_EQ(e.replan_expansions, first + (e.replans - 1)) << ratio;
    // Each slip costs the step back: E[C] = 1.3 n.
    EXPECT_LE(e.expected_cost_ci.low, 1.3 * n);
    EXPECT_GE(e.expected_cost_ci.high, 1.3 * n);
  }
}

// Preferred actions that point the wrong way (into the side chains) cost expansions but do not
// lose the plan: every successor is in the first open list too.
TEST(ReplanBasePolicy, MisleadingPreferredActionsStillFindThePlan) {
  const StateId n = 8, k = 2, len = 5;
  Distractors m(n, k, len);
  const Heuristic misled = PreferredHeuristic{std::make_shared<FlatPreferring>(m, 0)};
  const auto r = replan_distractors(m, misled);
  ASSERT_EQ(r.status, SearchStatus::Estimated) << r.message;
  EXPECT_EQ(r.estimate.goal_runs, 5u);
  EXPECT_EQ(r.estimate.expected_cost, static_cast<double>(n));
  EXPECT_EQ(r.estimate.replans_failed, 0u);
}

namespace {

/// A line 0 .. n (goal n) where line state i has k detours (to side state n + 1 + i k + a, a dead
/// end) and "forward" (action k). The search heuristic is 1 on the line and 2 on side states, and
/// takes 20 ms per state beyond line state 1 (line states >= 2, side states of line states >= 1):
/// one lookahead decision at line state 1 costs (k + 1) * 20 ms.
class SlowFan : public ImplicitModel {
 public:
  SlowFan(StateId n, StateId k) : n_(n), k_(k) {}
  StateId initial_state() override { return 0; }
  bool is_goal(StateId s) override { return s == n_; }
  std::size_t num_actions(StateId s) override { return s < n_ ? k_ + 1 : 0; }
  void outcomes(StateId s, std::size_t a, std::vector<Outcome>& out) override {
    out = {{a == k_ ? s + 1 : n_ + 1 + s * k_ + static_cast<StateId>(a), 1.0, 1.0}};
  }
  std::string action_label(StateId, std::size_t a) override { return a == k_ ? "forward" : "detour"; }
  std::string state_label(StateId s) override { return std::to_string(s); }
  std::size_t num_states() const override { return n_ + 1 + static_cast<std::size_t>(n_) * k_; }
  double h(StateId s) const {
    const bool line = s <= n_;
    const StateId at = line ? s : (s - n_ - 1) / k_;  // the line state a side state hangs off
    if ((line && at >= 2) || (!line && at >= 1)) std::this_thread::sleep_for(std::chrono::milliseconds(60));
    return s == n_ ? 0.0 : line ? 1.0 : 2.0;
  }
  /// The replanner's guide: the distance on the line, +infinity on side states (fast).
  double distance(StateId s) const { return s <= n_ ? static_cast<double>(n_ - s) : INFINITY; }

 private:
  StateId n_, k_;
};

}  // namespace

// Each stage after a stop is held to its share of incumbent_time_limit_s inside a lookahead
// decision too: here one decision (at line state 1, the incumbent's first state outside the
// envelope) takes 1.26 s (21 evaluations of 60 ms), more than the whole budget of 1.2 s. The
// closure completion and the nominal-path check are cut at their shares (0.3 s, then a quarter
// of what is left), which leaves the replanner (a fast guide) time for its plan and all its
// runs. Before, the first decision ran into the incumbent budget and no run was made
// (Unevaluated). This test depends on the wall clock, with margins of about 0.6 s either way
// (a loaded CI machine: the sleeps only get longer, the runs take microseconds).
TEST(ReplanBasePolicy, StageSharesHoldInsideALookaheadDecision) {
  SlowFan m(6, 20);
  const Heuristic h = [&](StateId s) { return m.h(s); };
  const Heuristic guide = [&](StateId s) { return m.distance(s); };
  SearchOptions so = stop_after(1, 20);
  so.completion_limit = 100;
  so.incumbent_time_limit_s = 1.2;
  so.replan_heuristic = &guide;
  const auto r = search(m, h, SolveOptions{}, so);
  ASSERT_EQ(r.status, SearchStatus::Estimated) << r.message;
  EXPECT_EQ(r.estimate.policy, "replan") << r.message;
  EXPECT_EQ(r.estimate.runs, 20u) << r.message;
  EXPECT_EQ(r.estimate.goal_runs, 20u);
  EXPECT_EQ(r.estimate.expected_cost, 6.0);
  EXPECT_FALSE(r.estimate.greedy_nominal_reaches_goal);
  EXPECT_NE(r.message.find("a quarter of incumbent_time_limit_s used up"), std::string::npos) << r.message;
}

// SearchOptions::time_spent_s counts a caller's setup against the time limit: with all of it
// spent, the search stops at its first check, and the error still names the limit as given.
TEST(SearchBudget, TimeSpentBeforeTheSearchCounts) {
  SearchOptions so;
  so.time_limit_s = 0.05;
  so.time_spent_s = 0.05;
  try {
    search_lanes(200000, so);
    FAIL() << "expected SearchBudgetExceeded";
  } catch (const SearchBudgetExceeded& e) {
    EXPECT_EQ(e.limit_s, 0.05);
    EXPECT_LT(e.states_expanded, 10000u);  // stopped at once, not after 0.05 s of search
  }
  so.time_spent_s = -1;
  EXPECT_THROW(search_lanes(5, so), std::invalid_argument);
}
