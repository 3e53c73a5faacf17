// The estimate of a policy from its Monte Carlo runs (see search_rollouts.hpp).
#include "search_rollouts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace riskplan::mdp::search_impl {

namespace {

constexpr double kZ95 = 1.959963984540054;  // two-sided 95% normal quantile

/// The two-sided 95% quantile of Student's t with @p df >= 1 degrees of freedom (the 0.975
/// quantile): exact to the digits given up to 30, then the Cornish-Fisher expansion in 1/df
/// around kZ95 (relative error below 2e-8 from 31 on).
double student_t95(std::size_t df) {
  static constexpr double kTable[31] = {
      0,                 12.706204736174694, 4.302652729749462, 3.1824463052837078, 2.7764451051977934,
      2.5705818356363146, 2.4469118511449786, 2.364624251592784,  2.306004135204166,  2.262157162798205,
      2.228138851986274,  2.200985160091639,  2.1788128296672284, 2.1603686564627913, 2.144786687917804,
      2.131449545559776,  2.1199052992212546, 2.1098155778333156, 2.1009220402410382, 2.0930240544083087,
      2.085963447265864,  2.0796138447276795, 2.0738730679040254, 2.0686576104190486, 2.0638985616280245,
      2.0595385527532972, 2.0555294386428735, 2.0518305164802846, 2.0484071417952454, 2.045229642132703,
      2.0422724563012378};
  if (df <= 30) return kTable[df];
  const double z = kZ95, z2 = z * z, d = static_cast<double>(df);
  const double g1 = (z2 + 1) * z / 4;
  const double g2 = ((5 * z2 + 16) * z2 + 3) * z / 96;
  const double g3 = (((3 * z2 + 19) * z2 + 17) * z2 - 15) * z / 384;
  const double g4 = ((((79 * z2 + 776) * z2 + 1482) * z2 - 1920) * z2 - 945) * z / 92160;
  return z + (g1 + (g2 + (g3 + g4 / d) / d) / d) / d;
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
