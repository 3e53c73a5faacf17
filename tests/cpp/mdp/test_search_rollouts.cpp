// The rollout estimate of an anytime stop: its interval of the expected cost is Student's t
// interval, mean +- t(0.975, runs - 1) * s / sqrt(runs) with s the sample standard deviation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "riskplan/mdp/search.hpp"

using namespace riskplan::mdp;

namespace {

/// Three retried steps 0 -> 1 -> 2 -> 3 (goal): each costs 1 and succeeds with probability 1/2
/// (else the state stays), so a run costs 3 + a negative binomial number of retries.
class Retries : public ImplicitModel {
 public:
  StateId initial_state() override { return 0; }
  bool is_goal(StateId s) override { return s == 3; }
  std::size_t num_actions(StateId s) override { return s == 3 ? 0 : 1; }
  void outcomes(StateId s, std::size_t, std::vector<Outcome>& out) override { out = {{s + 1, 0.5, 1.0}, {s, 0.5, 1.0}}; }
  std::string action_label(StateId, std::size_t) override { return "step"; }
  std::string state_label(StateId s) override { return std::to_string(s); }
  std::size_t num_states() const override { return 4; }
};

}  // namespace

// The quantiles are SciPy's: scipy.stats.t.ppf(0.975, df) for df = 1, 2, 6, 39 (SciPy 1.17.1),
// i.e. 2, 3, 7 and 40 runs. With few runs the normal quantile 1.96 would be far too narrow
// (4.30 at 3 runs).
TEST(SearchRollouts, TheExpectedCostIntervalIsStudentsT) {
  struct Case {
    std::size_t runs;
    double t975;
  };
  for (const Case c : {Case{2, 12.706204736174694}, Case{3, 4.302652729749462}, Case{7, 2.4469118511449786},
                       Case{40, 2.022690920036761}}) {
    Retries m;
    SearchOptions so;
    so.anytime = true;
    so.expansion_limit = 1;
    so.rollouts = c.runs;
    so.seed = 4;
    const SearchResult r = search(m, [](StateId) { return 0.0; }, SolveOptions{}, so);
    ASSERT_EQ(r.stopped_by, StopReason::ExpansionLimit) << r.message;
    const RolloutEstimate& e = r.estimate;
    ASSERT_EQ(e.runs, c.runs) << r.message;
    ASSERT_GT(e.cost_std, 0.0) << "the runs must differ in cost for this test (seed " << so.seed << ")";
    const double half = c.t975 * e.cost_std / std::sqrt(static_cast<double>(c.runs));
    EXPECT_NEAR(e.expected_cost_ci.low, e.expected_cost - half, 1e-12 * e.expected_cost) << c.runs << " runs";
    EXPECT_NEAR(e.expected_cost_ci.high, e.expected_cost + half, 1e-12 * e.expected_cost) << c.runs << " runs";
    // At gamma = 1 the certainty equivalent is the expected cost, with the same interval.
    EXPECT_EQ(e.certainty_equivalent_ci.low, e.expected_cost_ci.low);
    EXPECT_EQ(e.certainty_equivalent_ci.high, e.expected_cost_ci.high);
  }
}
