// The estimate of a policy from its Monte Carlo runs (see search_rollouts.hpp).
#include "search_rollouts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/students_t.hpp>

namespace riskplan::mdp::search_impl {

namespace {

constexpr double kZ95 = 1.959963984540054;  // two-sided 95% normal quantile (the Wilson interval)

/// The two-sided 95% quantile of Student's t with @p df >= 1 degrees of freedom (its 0.975
/// quantile).
double student_t95(std::size_t df) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(static_cast<double>(df)), 0.975);
}

}  // namespace

void summarize(const Search& S, const RunTally& tally, RolloutEstimate& est) {
  const std::vector<double>& costs = tally.costs;
  est.goal_runs = tally.goal;
  est.dead_end_runs = tally.dead;
  est.truncated_runs = tally.truncated;
  est.runs_leaving_envelope = tally.left;
  est.time_limited = est.time_limited || tally.time_limited;
  est.state_limited = est.state_limited || tally.state_limited;
  const std::size_t n = costs.size();
  est.runs = n;
  if (n == 0) return;
  const double nd = static_cast<double>(n), z = kZ95;
  // Goal probability: Wilson score interval (sound near 0 and 1, unlike the normal one).
  const double ph = static_cast<double>(est.goal_runs) / nd;
  const double den = 1 + z * z / nd;
  const double centre = (ph + z * z / (2 * nd)) / den;
  const double half = z / den * std::sqrt(ph * (1 - ph) / nd + z * z / (4 * nd * nd));
  est.goal_probability = ph;
  // At 0 and n goal runs the interval ends exactly at 0 resp. 1 (rounding would leave 1 - 1e-16).
  est.goal_probability_ci = {est.goal_runs == 0 ? 0.0 : std::max(0.0, centre - half),
                             est.goal_runs == n ? 1.0 : std::min(1.0, centre + half)};
  double mean = 0, m2 = 0;  // Welford
  for (std::size_t i = 0; i < n; ++i) {
    const double d = costs[i] - mean;
    mean += d / static_cast<double>(i + 1);
    m2 += d * (costs[i] - mean);
  }
  est.expected_cost = mean;
  const double inf = std::numeric_limits<double>::infinity();
  if (n >= 2) {
    est.cost_std = std::sqrt(m2 / (nd - 1));
    const double hw = student_t95(n - 1) * est.cost_std / std::sqrt(nd);
    est.expected_cost_ci = {mean - hw, mean + hw};
  } else {
    est.cost_std = std::numeric_limits<double>::quiet_NaN();
    est.expected_cost_ci = {-inf, inf};
  }
  if (!S.log_mode) {
    est.certainty_equivalent = est.expected_cost;
    est.certainty_equivalent_ci = est.expected_cost_ci;
    return;
  }
  // gamma < 1: Y = e^(lambda (C - max C)) keeps the exponentials in range.
  const double lam = S.lambda;
  const double cmax = *std::max_element(costs.begin(), costs.end());
  double ym = 0, y2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double y = std::exp(lam * (costs[i] - cmax));
    const double d = y - ym;
    ym += d / static_cast<double>(i + 1);
    y2 += d * (y - ym);
  }
  est.certainty_equivalent = cmax + std::log(ym) / lam;
  if (n >= 2) {
    const double hw = student_t95(n - 1) * std::sqrt(y2 / (nd - 1)) / std::sqrt(nd);
    est.certainty_equivalent_ci = {ym - hw > 0 ? cmax + std::log(ym - hw) / lam : -inf, cmax + std::log(ym + hw) / lam};
  } else {
    est.certainty_equivalent_ci = {-inf, inf};
  }
}

void describe_estimate(std::ostream& m, const RolloutEstimate& e, bool log_mode) {
  m << "; estimated by " << e.runs << " rollouts (horizon " << e.horizon << ", seed " << e.seed
    << ", 95% intervals): P(goal) " << fmt(e.goal_probability) << " " << fmt(e.goal_probability_ci) << ", E[cost] "
    << fmt(e.expected_cost) << " " << fmt(e.expected_cost_ci);
  if (log_mode) m << ", CE " << fmt(e.certainty_equivalent) << " " << fmt(e.certainty_equivalent_ci);
  m << "; " << e.truncated_runs << " runs truncated at the horizon (counted as dead ends)";
}

}  // namespace riskplan::mdp::search_impl
