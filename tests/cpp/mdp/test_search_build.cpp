// build_explicit, policy_chain, heuristic search (vs explicit solve) and DRN export.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <sstream>

#include "helpers.hpp"
#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/drn.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"

using namespace riskplan::mdp;
using riskplan::mdp::testing::make;
using riskplan::mdp::testing::random_mdp;
using riskplan::mdp::testing::S;

namespace {

using View = riskplan::mdp::testing::DiscoveryView;
using riskplan::mdp::testing::FlooredView;

/// An unbounded random walk on the integers (state i <-> i +- 1), goal at +5: infinitely many states.
class Walk : public ImplicitModel {
 public:
  StateId initial_state() override { return id(0); }
  bool is_goal(StateId s) override { return pos_[s] == 5; }
  std::size_t num_actions(StateId s) override { return is_goal(s) ? 0 : 1; }
  void outcomes(StateId s, std::size_t, std::vector<Outcome>& out) override {
    out = {{id(pos_[s] + 1), 0.5, 1.0}, {id(pos_[s] - 1), 0.5, 1.0}};
  }
  std::string action_label(StateId, std::size_t) override { return "step"; }
  std::string state_label(StateId s) override { return std::to_string(pos_[s]); }
  std::size_t num_states() const override { return pos_.size(); }

 private:
  StateId id(long p) {
    for (StateId i = 0; i < pos_.size(); ++i)
      if (pos_[i] == p) return i;
    pos_.push_back(p);
    return static_cast<StateId>(pos_.size() - 1);
  }
  std::vector<long> pos_;
};

}  // namespace

TEST(Build, ExplicitFromImplicitMatchesOriginal) {
  const auto m = random_mdp(7, 40);
  View v(m);
  std::vector<StateId> ids;
  const auto e = build_explicit(v, 1000, true, &ids);
  e.validate();
  EXPECT_EQ(e.initial, 0u);
  ASSERT_EQ(ids.size(), e.num_states());
  ASSERT_EQ(e.state_labels.size(), e.num_states());
  EXPECT_EQ(e.state_labels[0], "s0");
  ASSERT_EQ(e.choice_labels.size(), e.num_choices());
  const auto r1 = solve(m, SolveOptions{});
  const auto r2 = solve(e, SolveOptions{});
  EXPECT_NEAR(r1.value_at_initial, r2.value_at_initial, 1e-9);
  for (StateId i = 0; i < e.num_states(); ++i) {
    EXPECT_EQ(e.num_choices(i), m.num_choices(v.original(ids[i])));
    EXPECT_NEAR(r2.value[i], r1.value[v.original(ids[i])], 1e-8);
  }
}

TEST(Build, StateLimitExceeded) {
  Walk w;
  try {
    build_explicit(w, 100);
    FAIL() << "expected StateLimitExceeded";
  } catch (const StateLimitExceeded& e) {
    EXPECT_EQ(e.limit(), 100u);
    EXPECT_NE(std::string(e.what()).find("100"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("state_limit"), std::string::npos);
  }
  Walk w2;
  SearchOptions so;
  so.state_limit = 50;
  EXPECT_THROW(search(w2, [](StateId) { return 0.0; }, SolveOptions{}, so), StateLimitExceeded);
  EXPECT_THROW(search(w2, [](StateId) { return 0.0; }, SolveOptions{}, so), std::runtime_error);
}

TEST(Build, PolicyChain) {
  const auto m = make({S{false, {{{1, 1.0, 1.0}}, {{2, 1.0, 5.0}}}}, S{false, {{{2, 1.0, 1.0}}}}, S{true, {}}});
  View v(m);
  std::vector<StateId> ids;
  const auto ch = policy_chain(v, [](StateId) { return 1; }, 10, &ids);
  ASSERT_EQ(ch.num_states(), 2u);  // s0 -> goal directly
  EXPECT_EQ(ch.num_choices(0), 1u);
  EXPECT_EQ(ch.cost[0], 5.0);
  EXPECT_TRUE(ch.is_goal(1));
  EXPECT_EQ(ch.choice_labels[0], "a1@0");
  View v2(m);
  EXPECT_THROW(policy_chain(v2, [](StateId) { return 3; }, 10), std::invalid_argument);
}

TEST(Search, MatchesExplicitSolveOnRandomModels) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    const auto m = random_mdp(seed, 30, 0, 4);
    for (double g : {1.0, 0.85}) {
      SolveOptions o;
      o.gamma = g;
      o.dead_end_penalty = 30;
      o.find_min_gamma = false;
      const auto exact = solve(m, o);
      SolveOptions o1 = o;
      o1.gamma = 1.0;
      const auto neutral = solve(m, o1);
      for (auto alg : {SearchAlgorithm::ILao, SearchAlgorithm::Lrtdp}) {
        for (bool informed : {false, true}) {
          View v(m);
          // Admissible: half the risk-neutral optimum (CE >= E[C] >= V*_1 >= h).
          Heuristic h = [&](StateId s) { return informed ? 0.5 * neutral.value[v.original(s)] : 0.0; };
          SearchOptions so;
          so.algorithm = alg;
          so.seed = seed;
          const auto r = search(v, h, o, so);
          EXPECT_EQ(r.feasible, exact.feasible) << seed << " " << g;
          if (!exact.feasible) continue;
          EXPECT_NEAR(r.upper_bound, exact.value_at_initial, 1e-7) << seed << " g" << g << " alg" << int(alg) << " h" << informed;
          EXPECT_LE(r.lower_bound, r.upper_bound + 1e-12);
          EXPECT_LE(r.lower_bound, exact.value_at_initial + 1e-7);
          EXPECT_NEAR(r.certainty_equivalent, exact.certainty_equivalent, 1e-7);
          EXPECT_NEAR(r.goal_probability, exact.goal_probability, 1e-7);
          EXPECT_LE(r.states_expanded, m.num_states());
          ASSERT_EQ(r.chain_states.size(), r.chain.num_states());
          ASSERT_EQ(r.plan_labels_by_chain_state.size(), r.chain.num_states());
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(Search, BackupBookkeepingKeepsTheCourseOfTheSearch) {
  // ILAO* skips the backups of states where nothing a backup reads changed since their last one
  // (a value, the state's choices, a successor's value, a self-loop's own value): those backups
  // would change nothing, so the search must expand exactly the states a search backing up every
  // state does. These counts were measured before the skipping existed (random models with dead
  // ends and self-loops; a missed change, e.g. a self-loop's value, changes some of them).
  // Per seed: plain passes, then deep passes; each gamma 1, 0.85; each h = 0, informed.
  const std::size_t expected[20][8] = {
    {59, 55, 58, 56, 59, 55, 59, 56},
    {55, 53, 53, 53, 55, 53, 52, 53},
    {58, 56, 58, 57, 58, 58, 57, 57},
    {59, 59, 59, 59, 59, 59, 59, 58},
    {57, 56, 54, 56, 58, 56, 56, 56},
    {57, 56, 57, 57, 57, 56, 57, 57},
    {53, 52, 52, 50, 53, 52, 52, 50},
    {58, 57, 57, 58, 58, 57, 58, 58},
    {56, 53, 58, 56, 56, 52, 58, 57},
    {58, 56, 56, 59, 58, 56, 59, 58},
    {57, 56, 57, 57, 57, 56, 57, 57},
    {59, 59, 58, 58, 59, 59, 57, 59},
    {58, 57, 57, 58, 58, 57, 57, 57},
    {57, 57, 57, 57, 57, 57, 58, 57},
    {57, 57, 56, 56, 57, 56, 56, 56},
    {58, 57, 57, 57, 58, 57, 57, 57},
    {57, 57, 57, 57, 57, 57, 57, 57},
    {56, 55, 55, 55, 56, 55, 55, 55},
    {52, 50, 53, 52, 52, 51, 52, 54},
    {58, 58, 58, 57, 58, 58, 58, 58},
  };
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto m = random_mdp(seed, 60, 0, 4);
    SolveOptions o1;
    o1.dead_end_penalty = 30;
    o1.find_min_gamma = false;
    const auto neutral = solve(m, o1);
    int i = 0;
    for (bool deep : {false, true})
      for (double g : {1.0, 0.85})
        for (bool informed : {false, true}) {
          SolveOptions o = o1;
          o.gamma = g;
          View v(m);
          Heuristic h = [&](StateId s) { return informed ? 0.5 * neutral.value[v.original(s)] : 0.0; };
          SearchOptions so;
          so.seed = seed;
          so.deep_passes = deep;
          const auto r = search(v, h, o, so);
          EXPECT_EQ(r.states_expanded, expected[seed - 1][i])
              << "seed " << seed << " deep " << deep << " gamma " << g << " informed " << informed;
          ++i;
        }
  }
}

namespace {
/// A corridor 0 -> 1 -> ... -> 50 (goal) at cost 1, and from 0 a side branch into a 200-state
/// region of cost-10 steps (states 51..250, back to the goal at its end).
ExplicitMdp corridor_with_side_region() {
  std::vector<S> st;
  for (int i = 0; i < 50; ++i) {
    S s;
    s.choices.push_back({{static_cast<StateId>(i + 1), 1.0, 1.0}});
    if (i == 0) s.choices.push_back({{51, 1.0, 10.0}});
    st.push_back(s);
  }
  st.push_back(S{true, {}});
  for (int j = 0; j < 200; ++j) st.push_back(S{false, {{{static_cast<StateId>(j + 1 < 200 ? 52 + j : 50), 1.0, 10.0}}}});
  return make(st);
}
}  // namespace

TEST(Search, InformedHeuristicExpandsOnlyThePolicyRegion) {
  // A long corridor 0 -> 1 -> ... -> 50 (goal) at cost 1, and from 0 a side branch into a
  // 200-state region of cost-10 steps. With the exact cost-to-go as h, the branch is never expanded.
  const auto m = corridor_with_side_region();
  View v(m);
  Heuristic h = [&](StateId s) {
    const auto o = v.original(s);
    return o <= 50 ? 50.0 - o : 10.0 * (200 - (o - 51));
  };
  const auto r = search(v, h, SolveOptions{}, SearchOptions{});
  EXPECT_NEAR(r.upper_bound, 50.0, 1e-9);
  EXPECT_NEAR(r.lower_bound, 50.0, 1e-9);
  EXPECT_LE(r.states_expanded, 52u);
  EXPECT_EQ(r.chain.num_states(), 51u);
  EXPECT_EQ(r.plan_labels_by_chain_state[0], "a0@0");
}

TEST(Search, TrapsAndZeroCostLoops) {
  // s0: "loop" (zero-cost self-loop), "trap" (enters a 2-state positive-cost cycle without goal),
  // "go" (goal w.p. 0.8 else dead end, cost 1). Optimum (D = 100): go = 1 + 0.2 * 100 = 21; trap = 100.
  const auto m = make({S{false, {{{0, 1.0, 0.0}}, {{1, 1.0, 0.0}}, {{3, 0.8, 1.0}, {4, 0.2, 1.0}}}},
                       S{false, {{{2, 1.0, 1.0}}}}, S{false, {{{1, 1.0, 1.0}}}}, S{true, {}}, S{false, {}}});
  SolveOptions o;
  o.dead_end_penalty = 100;
  for (auto alg : {SearchAlgorithm::ILao, SearchAlgorithm::Lrtdp}) {
    View v(m);
    SearchOptions so;
    so.algorithm = alg;
    const auto r = search(v, [](StateId) { return 0.0; }, o, so);
    EXPECT_NEAR(r.upper_bound, 21.0, 1e-9);
    EXPECT_NEAR(r.goal_probability, 0.8, 1e-12);
  }
  o.dead_end_penalty = 10;  // now entering the trap (value D = 10 on entry) beats go (1 + 2 = 3)? no: 3 < 10.
  View v(m);
  EXPECT_NEAR(search(v, [](StateId) { return 0.0; }, o, SearchOptions{}).upper_bound, 3.0, 1e-9);
}

TEST(Search, MaxProbIsRejected) {
  const auto m = make({S{false, {{{1, 1.0, 1.0}}}}, S{true, {}}});
  View v(m);
  SolveOptions o;
  o.dead_ends = DeadEndMode::MaxProb;
  try {
    search(v, [](StateId) { return 0.0; }, o, SearchOptions{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("explicit"), std::string::npos);
  }
}

TEST(Drn, Structure) {
  // s0: a = {goal 1 (p .25, cost 2), dead 2 (p .75, cost 4)}: reward .25*2 + .75*4 = 3.5; b = s3 at cost 1.
  // s3 -> goal at cost 1. State 2 is a dead end, redirected to the goal with reward D.
  const auto m = make({S{false, {{{1, 0.25, 2.0}, {2, 0.75, 4.0}}, {{3, 1.0, 1.0}}}}, S{true, {}}, S{false, {}},
                       S{false, {{{1, 1.0, 1.0}}}}});
  std::ostringstream os;
  DrnOptions d;
  d.dead_end_penalty = 7;
  write_drn(m, os, d);
  const std::string s = os.str();
  EXPECT_NE(s.find("@type: MDP\n"), std::string::npos);
  EXPECT_NE(s.find("@reward_models\ncost\n"), std::string::npos);
  EXPECT_NE(s.find("@nr_states\n4\n"), std::string::npos);
  EXPECT_NE(s.find("@nr_choices\n5\n"), std::string::npos);
  EXPECT_NE(s.find("state 0 [0] init\n\taction 0 [3.5]\n\t\t1 : 0.25\n\t\t2 : 0.75\n\taction 1 [1]\n\t\t3 : 1\n"), std::string::npos) << s;
  EXPECT_NE(s.find("state 1 [0] goal\n\taction 0 [0]\n\t\t1 : 1\n"), std::string::npos) << s;
  EXPECT_NE(s.find("state 2 [0] deadend\n\taction 0 [7]\n\t\t1 : 1\n"), std::string::npos) << s;
  // Full precision probabilities.
  const auto m2 = make({S{false, {{{1, 0.1, 1.0}, {2, 0.9, 1.0}}}}, S{true, {}}, S{true, {}}});
  std::ostringstream os2;
  write_drn(m2, os2);
  EXPECT_NE(os2.str().find("1 : 0.10000000000000001"), std::string::npos) << os2.str();
  // Without redirection dead ends self-loop.
  std::ostringstream os3;
  d.dead_ends_to_goal_with_penalty = false;
  write_drn(m, os3, d);
  EXPECT_NE(os3.str().find("state 2 [0] deadend\n\taction 0 [0]\n\t\t2 : 1\n"), std::string::npos) << os3.str();
}

TEST(Build, MemoryBudgetStopsBeforeTheStateLimit) {
  // Every state of the walk costs well over 100 bytes (ids, one choice of two transitions, two
  // labels): a 4 KiB budget stops it after a few dozen states, far below its state limit.
  Walk w;
  BuildLimits limits;
  limits.memory_bytes = 4096;
  try {
    build_explicit(w, 100000, true, nullptr, limits);
    FAIL() << "expected ModelTooLarge";
  } catch (const ModelTooLarge& e) {
    EXPECT_EQ(e.stopped_by(), StopReason::MemoryLimit);
    EXPECT_NE(std::string(e.what()).find("memory budget"), std::string::npos) << e.what();
    EXPECT_GT(e.limit(), 5u);
    EXPECT_LT(e.limit(), 60u);
  }
  // Caught as a StateLimitExceeded too (callers fall back on it), and without labels the same
  // budget holds more states.
  Walk w2;
  std::size_t with_labels_states = 0;
  try {
    build_explicit(w2, 100000, true, nullptr, limits);
  } catch (const StateLimitExceeded& e) {
    with_labels_states = e.limit();
  }
  Walk w3;
  try {
    build_explicit(w3, 100000, false, nullptr, limits);
    FAIL();
  } catch (const ModelTooLarge& e) {
    EXPECT_GT(e.limit(), with_labels_states);
  }
  // With no memory budget the state limit decides, with its own error.
  Walk w4;
  limits.memory_bytes = 0;
  try {
    build_explicit(w4, 50, true, nullptr, limits);
    FAIL();
  } catch (const ModelTooLarge&) {
    FAIL() << "the state limit, not a budget, should stop it";
  } catch (const StateLimitExceeded& e) {
    EXPECT_EQ(e.limit(), 50u);
    EXPECT_EQ(e.stopped_by(), StopReason::StateLimit);
  }
}

namespace {

// SearchOptions::lower_floor: the same corridor and side region as above, searched with h = 0
// (which expands the side region too), then with the floor of a first search's lower_values.
// The floor is sound, so the bracket is the same; it is informative, so the second search
// expands fewer states (the side region's bounds keep it unexplored). (The final bracket is
// computed from the model on the expanded states, so a floor enters it only at unexpanded tips.)
TEST(Search, LowerFloorFromAnEarlierSearch) {
  const auto m = corridor_with_side_region();
  View v(m);
  const Heuristic zero = [](StateId) { return 0.0; };
  const auto first = search(v, zero, SolveOptions{}, SearchOptions{});
  ASSERT_NEAR(first.lower_bound, 50.0, 1e-9);
  ASSERT_FALSE(first.lower_values.empty());
  std::vector<double> floor(v.num_states(), std::numeric_limits<double>::quiet_NaN());
  for (const auto& [s, lb] : first.lower_values) {
    ASSERT_LT(s, floor.size());
    EXPECT_LE(lb, (v.original(s) <= 50 ? 50.0 - v.original(s) : 10.0 * (200 - (v.original(s) - 51))) + 1e-9);
    floor[s] = lb;
  }
  View w(m);  // a fresh model: the same discovery order, so the same model ids
  SearchOptions so;
  so.lower_floor = &floor;
  const auto second = search(w, zero, SolveOptions{}, so);
  EXPECT_NEAR(second.lower_bound, first.lower_bound, 1e-9);
  EXPECT_NEAR(second.upper_bound, first.upper_bound, 1e-9);
  EXPECT_LT(second.states_expanded, first.states_expanded);
}

}  // namespace

TEST(Search, CheapestStepBoundsUnevaluatedStates) {
  // A fan: from the start, 40 unit-cost deterministic moves into states that need 5 more, and
  // one last move straight into the goal. Every move gets the lazy placeholder h(start) - 1 = 0,
  // so without a floor all 41 choices tie at Q = 1 and the search evaluates the heuristic of
  // fan states until it reaches the goal's move; with the model's cheapest step (1) as the
  // floor of a non-goal state, the goal's move is strictly best at once.
  constexpr int kFan = 40;
  std::vector<S> st(kFan + 2);
  const StateId goal = kFan + 1;
  for (int k = 0; k < kFan; ++k) st[0].choices.push_back({{static_cast<StateId>(k + 1), 1.0, 1.0}});
  st[0].choices.push_back({{goal, 1.0, 1.0}});
  for (int k = 1; k <= kFan; ++k) st[k].choices.push_back({{goal, 1.0, 5.0}});
  st[goal].goal = true;
  const auto m = make(st);
  for (double floor : {0.0, 1.0}) {
    FlooredView v(m, floor);
    int calls = 0;
    Heuristic h = [&](StateId s) {
      ++calls;
      return v.original(s) == 0 ? 1.0 : 5.0;  // exact
    };
    SolveOptions o;
    o.find_min_gamma = false;
    const auto r = search(v, h, o, SearchOptions{});
    ASSERT_TRUE(r.feasible);
    EXPECT_DOUBLE_EQ(r.upper_bound, 1.0);
    EXPECT_DOUBLE_EQ(r.lower_bound, 1.0);
    if (floor > 0) EXPECT_LE(calls, 2) << "the floor leaves the fan unevaluated";
    else EXPECT_GT(calls, kFan / 2) << "the test model must tie the moves without a floor";
  }
}
