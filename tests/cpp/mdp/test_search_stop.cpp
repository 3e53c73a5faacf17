// Why a search stopped is a value (StopReason), in its result and in the exceptions that report a
// stop, never only words in a message. The time limits here are over before the first check
// (SearchOptions::time_spent_s above time_limit_s, or a limit of 1e-9 s), so every outcome is
// certain whatever the machine's speed.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "riskplan/mdp/build.hpp"
#include "riskplan/mdp/search.hpp"
#include "riskplan/mdp/solve.hpp"
#include "riskplan/mdp/stop.hpp"

using namespace riskplan::mdp;

namespace {

/// A ring 0 -> 1 -> ... -> n - 1 -> n (goal): each step costs 1 and moves on with probability
/// 1/2, else falls back to state 0. E[C] from 0 is 2^(n+1) - 2; value iteration needs many
/// sweeps on the one cycle, so a small SolveOptions::max_sweeps stops the envelope verification.
class Ring : public ImplicitModel {
 public:
  explicit Ring(StateId n) : n_(n) {}
  StateId initial_state() override { return 0; }
  bool is_goal(StateId s) override { return s == n_; }
  std::size_t num_actions(StateId s) override { return s == n_ ? 0 : 1; }
  void outcomes(StateId s, std::size_t, std::vector<Outcome>& out) override {
    out = {{s + 1, 0.5, 1.0}, {0, 0.5, 1.0}};
  }
  std::string action_label(StateId, std::size_t) override { return "step"; }
  std::string state_label(StateId s) override { return std::to_string(s); }
  std::size_t num_states() const override { return n_ + 1; }
  double optimum() const { return std::ldexp(1.0, static_cast<int>(n_) + 1) - 2; }

 private:
  StateId n_;
};

const Heuristic kZero = [](StateId) { return 0.0; };

/// Search options whose time limit is used up before the search starts.
SearchOptions out_of_time() {
  SearchOptions so;
  so.time_limit_s = 0.5;
  so.time_spent_s = 1.0;
  return so;
}

}  // namespace

TEST(SearchStop, NamesAreTheSnakeCaseOfTheReason) {
  EXPECT_EQ(to_string(StopReason::None), "none");
  EXPECT_EQ(to_string(StopReason::TimeLimit), "time_limit");
  EXPECT_EQ(to_string(StopReason::ExpansionLimit), "expansion_limit");
  EXPECT_EQ(to_string(StopReason::SweepLimit), "sweep_limit");
  EXPECT_EQ(to_string(StopReason::StateLimit), "state_limit");
  EXPECT_EQ(to_string(StopReason::MemoryLimit), "memory_limit");
}

TEST(SearchStop, TheTimeLimitIsCarriedByTheExceptionAndTheAnytimeResult) {
  Ring ring(6);
  SearchOptions so = out_of_time();
  try {
    search(ring, kZero, SolveOptions{}, so);
    FAIL() << "expected SearchBudgetExceeded";
  } catch (const SearchBudgetExceeded& e) {
    EXPECT_EQ(e.stopped_by, StopReason::TimeLimit);
    EXPECT_EQ(e.limit_s, 0.5);
    EXPECT_EQ(e.expansion_limit, 0u);
    EXPECT_GE(e.lower_bound, 0.0);
    EXPECT_LE(e.lower_bound, ring.optimum());
  }
  so.anytime = true;
  so.rollouts = 50;
  const SearchResult r = search(ring, kZero, SolveOptions{}, so);
  EXPECT_EQ(r.stopped_by, StopReason::TimeLimit) << r.message;
  EXPECT_NE(r.status, SearchStatus::Solved);
  EXPECT_LE(r.lower_bound, ring.optimum());
  // A completed search was stopped by nothing.
  const SearchResult done = search(ring, kZero, SolveOptions{}, SearchOptions{});
  EXPECT_EQ(done.stopped_by, StopReason::None);
  EXPECT_EQ(done.status, SearchStatus::Solved);
  EXPECT_NEAR(done.expected_cost, ring.optimum(), 1e-6 * ring.optimum());
}

TEST(SearchStop, TheExpansionLimitIsCarriedByTheException) {
  Ring ring(6);
  SearchOptions so;
  so.expansion_limit = 2;
  try {
    search(ring, kZero, SolveOptions{}, so);
    FAIL() << "expected SearchBudgetExceeded";
  } catch (const SearchBudgetExceeded& e) {
    EXPECT_EQ(e.stopped_by, StopReason::ExpansionLimit);
    EXPECT_EQ(e.expansion_limit, 2u);
    EXPECT_EQ(e.limit_s, 0.0);
  }
  // Only a search's budgets make the exception.
  EXPECT_THROW(SearchBudgetExceeded(StopReason::SweepLimit, 0.0, 0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(SearchBudgetExceeded(StopReason::None, 0.0, 0, 0, 0.0), std::invalid_argument);
}

TEST(SearchStop, TheStateLimitIsCarriedByTheException) {
  Ring ring(20);
  SearchOptions so;
  so.state_limit = 3;
  try {
    search(ring, kZero, SolveOptions{}, so);
    FAIL() << "expected StateLimitExceeded";
  } catch (const ModelTooLarge&) {
    FAIL() << "the state limit, not a budget of the explicit model";
  } catch (const StateLimitExceeded& e) {
    EXPECT_EQ(e.stopped_by(), StopReason::StateLimit);
    EXPECT_EQ(e.limit(), 3u);
  }
}

// SolveOptions::max_sweeps bounds the envelope verification too: a search whose verification
// it stops says so, with its sound bracket, instead of claiming a certified result (it did before
// StopReason: status Solved with a gap of 500). The ring has one policy, so the upper bound is
// its exact value.
TEST(SearchStop, ASweepLimitedVerificationIsBoundedNotCertified) {
  Ring ring(8);
  SolveOptions opt;
  opt.max_sweeps = 2;
  const SearchResult r = search(ring, kZero, opt, SearchOptions{});
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_EQ(r.stopped_by, StopReason::SweepLimit) << r.message;
  EXPECT_EQ(r.status, SearchStatus::Bounded) << r.message;
  EXPECT_NEAR(r.upper_bound, ring.optimum(), 1e-9 * ring.optimum());
  EXPECT_LT(r.lower_bound, 0.5 * ring.optimum());
  EXPECT_GT(r.lower_bound, 0.0);
  // With the default sweep budget the same search is certified.
  const SearchResult full = search(ring, kZero, SolveOptions{}, SearchOptions{});
  EXPECT_EQ(full.stopped_by, StopReason::None);
  EXPECT_EQ(full.status, SearchStatus::Solved);
  EXPECT_NEAR(full.lower_bound, full.upper_bound, 1e-6);
}

// At gamma = 0.9 the ring has no finite-utility policy (8 steps each undone with probability 1/2
// cost more than the utility can pay for). A verification stopped by max_sweeps before it knows
// is undecided (as an explicit solve stopped there), not infeasible.
TEST(SearchStop, ASweepLimitedVerificationWithoutAPolicyIsUndecided) {
  Ring ring(8);
  SolveOptions opt;
  opt.gamma = 0.9;
  opt.max_sweeps = 2;
  const SearchResult r = search(ring, kZero, opt, SearchOptions{});
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.stopped_by, StopReason::SweepLimit) << r.message;
  EXPECT_EQ(r.status, SearchStatus::Unevaluated) << r.message;
  EXPECT_NE(r.message.find("undecided"), std::string::npos) << r.message;
  EXPECT_TRUE(std::isfinite(r.lower_bound) && r.lower_bound > 0) << r.lower_bound;
  opt.max_sweeps = SolveOptions{}.max_sweeps;
  const SearchResult proven = search(ring, kZero, opt, SearchOptions{});
  EXPECT_FALSE(proven.feasible);
  EXPECT_EQ(proven.stopped_by, StopReason::None);
  EXPECT_EQ(proven.status, SearchStatus::Solved) << proven.message;  // infeasibility is proven
}

TEST(SearchStop, TheExplicitBuildsBudgetsAreCarriedByModelTooLarge) {
  Ring ring(5000);
  BuildLimits limits;
  limits.time_limit_s = 1e-9;
  try {
    build_explicit(ring, 100000, false, nullptr, limits);
    FAIL() << "expected ModelTooLarge";
  } catch (const ModelTooLarge& e) {
    EXPECT_EQ(e.stopped_by(), StopReason::TimeLimit) << e.what();
  }
}
