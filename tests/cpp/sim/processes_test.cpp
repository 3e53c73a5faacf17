// The random processes: OU current statistics, dead-reckoning error growth, stream seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "riskplan/sim/processes.hpp"

namespace riskplan::sim {
namespace {

TEST(Processes, StreamSeedsDifferByRunAndStream) {
  EXPECT_NE(stream_seed(1, 0, Stream::Current), stream_seed(1, 1, Stream::Current));
  EXPECT_NE(stream_seed(1, 0, Stream::Current), stream_seed(1, 0, Stream::Navigation));
  EXPECT_NE(stream_seed(1, 0, Stream::Current), stream_seed(2, 0, Stream::Current));
  EXPECT_EQ(stream_seed(5, 3, Stream::Perturbation), stream_seed(5, 3, Stream::Perturbation));
}

// Sample statistics of a long stationary path. With N samples at step dt and correlation time T:
// the mean's standard error is sigma sqrt(2T / (N dt)), the variance's sigma^2 sqrt(2T / (N dt)),
// and the lag-1 autocorrelation rho = e^(-dt/T) of the exact AR(1) update has standard error
// sqrt((1 - rho^2) / N). Every check is within 5 standard errors.
TEST(Processes, OuCurrentHasTheConfiguredMeanVarianceAndCorrelationTime) {
  CurrentParams p;
  p.mean_mps = {0.12, -0.05, 0.01};
  p.sigma_mps = 0.2;
  p.vertical_sigma_mps = 0.05;
  p.correlation_time_s = 10.0;
  const double dt = 0.5;
  const int n = 400000;
  OuCurrent c(p, dt, 42);
  std::vector<Eigen::Vector3d> x(n);
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = c.value();
    c.step();
  }
  const Eigen::Vector3d sigma(0.2, 0.2, 0.05);
  const double span = n * dt, rel = std::sqrt(2.0 * p.correlation_time_s / span);
  const double rho = std::exp(-dt / p.correlation_time_s), rho_se = std::sqrt((1 - rho * rho) / n);
  for (int k = 0; k < 3; ++k) {
    double mean = 0;
    for (const auto& v : x) mean += v[k];
    mean /= n;
    double var = 0, cov = 0;
    for (int i = 0; i < n; ++i) {
      const double a = x[static_cast<std::size_t>(i)][k] - mean;
      var += a * a;
      if (i + 1 < n) cov += a * (x[static_cast<std::size_t>(i + 1)][k] - mean);
    }
    var /= n;
    cov /= (n - 1);
    EXPECT_NEAR(mean, p.mean_mps[k], 5 * sigma[k] * rel) << k;
    EXPECT_NEAR(var, sigma[k] * sigma[k], 5 * sigma[k] * sigma[k] * rel) << k;
    EXPECT_NEAR(cov / var, rho, 5 * rho_se) << k;
    // The correlation time recovered from the lag-1 autocorrelation.
    const double t_hat = -dt / std::log(cov / var);
    EXPECT_NEAR(t_hat, p.correlation_time_s, 0.05 * p.correlation_time_s) << k;
  }
}

TEST(Processes, OuCurrentWithoutSpreadIsTheMean) {
  CurrentParams p;
  p.mean_mps = {0.3, 0.1, 0};
  OuCurrent c(p, 0.01, 1);
  for (int i = 0; i < 100; ++i) c.step();
  EXPECT_EQ(c.value(), p.mean_mps);
}

TEST(Processes, BiasErrorIsProportionalToDistance) {
  NavigationParams p;
  p.random_walk_m_per_sqrt_m = 0;
  p.depth_sigma_m = 0;
  NavigationError e(p, 9);
  const Eigen::Vector3d step(0.01, 0.02, -0.005);
  for (int i = 0; i < 5000; ++i) e.advance(step);
  const Eigen::Vector2d half = e.error().head<2>();
  for (int i = 0; i < 5000; ++i) e.advance(step);
  const Eigen::Vector2d full = e.error().head<2>();
  // The drift matrix (1 + s) Rz(b) - I applied to the horizontal displacement, exactly.
  const double b = e.heading_bias_rad(), s = e.scale_factor_error();
  Eigen::Matrix2d rot;
  rot << std::cos(b), -std::sin(b), std::sin(b), std::cos(b);
  const Eigen::Vector2d expected = ((1 + s) * rot - Eigen::Matrix2d::Identity()) * Eigen::Vector2d(100.0, 200.0);
  EXPECT_LT((full - expected).norm(), 1e-9);
  EXPECT_LT((full - 2 * half).norm(), 1e-9);
  EXPECT_EQ(e.error().z(), 0.0);
}

// Over many runs the mean squared horizontal error after a straight distance L is
// L^2 (sigma_b^2 + sigma_s^2) (small angles) + 2 sigma_rw^2 L; each run's squared error is a
// weighted chi-square with at most 2 degrees of freedom per component, so the relative standard
// error of the mean over N runs is below sqrt(2 / N) * sqrt(2).
TEST(Processes, NavigationErrorGrowsWithDistanceAsConfigured) {
  NavigationParams p;
  p.heading_bias_sigma_rad = 0.005;
  p.scale_factor_sigma = 0.004;
  p.random_walk_m_per_sqrt_m = 0.03;
  p.depth_sigma_m = 0.02;
  const int runs = 2000;
  for (double length : {20.0, 80.0}) {
    double sum = 0, depth2 = 0;
    for (int r = 0; r < runs; ++r) {
      NavigationError e(p, stream_seed(3, static_cast<std::uint64_t>(r), Stream::Navigation));
      const int steps = 200;
      for (int i = 0; i < steps; ++i) e.advance(Eigen::Vector3d(0.6, 0.8, 0.0) * (length / steps));
      sum += e.error().head<2>().squaredNorm();
      depth2 += e.error().z() * e.error().z();
    }
    const double expected = length * length * (0.005 * 0.005 + 0.004 * 0.004) + 2 * 0.03 * 0.03 * length;
    EXPECT_NEAR(sum / runs, expected, 5 * 2 * std::sqrt(1.0 / runs) * expected) << length;
    EXPECT_NEAR(depth2 / runs, 0.02 * 0.02, 5 * std::sqrt(2.0 / runs) * 0.02 * 0.02) << length;
  }
}

TEST(Processes, FixResetsTheHorizontalError) {
  NavigationParams p;
  p.heading_bias_sigma_rad = 0.05;
  p.fix_sigma_m = 0.0;
  NavigationError e(p, 4);
  for (int i = 0; i < 100; ++i) e.advance(Eigen::Vector3d(1, 0, 0));
  EXPECT_GT(e.error().head<2>().norm(), 0.0);
  e.fix();
  EXPECT_EQ(e.error().head<2>().norm(), 0.0);
}

}  // namespace
}  // namespace riskplan::sim
