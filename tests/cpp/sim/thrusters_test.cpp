// The thruster system: configuration matrix, curve inverse, allocation within saturation, power.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "riskplan/sim/thrusters.hpp"

namespace riskplan::sim {
namespace {

TEST(Thrusters, DefaultLayoutGivesPureSurgeFromFourEqualHorizontalThrusts) {
  const ThrusterModel m(ThrusterParams{});
  ASSERT_EQ(m.size(), 8u);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(8);
  f.head<4>().setConstant(10.0);
  const Vector6d w = m.wrench(f);
  EXPECT_NEAR(w[0], 40.0 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(w[1], 0.0, 1e-12);
  EXPECT_NEAR(w[2], 0.0, 1e-12);
  EXPECT_NEAR(w[3], 0.0, 1e-12);
  // The horizontal thrusters sit 0.085 m below the CG: tau_y = z F_x < 0, surge pitches the nose up.
  EXPECT_NEAR(w[4], -0.085 * 40.0 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(w[5], 0.0, 1e-12);
}

TEST(Thrusters, CurveInverseAndSaturation) {
  const ThrusterModel m(ThrusterParams{});
  // The published curve gives 30.4 N at V = 1 and peaks just below it.
  EXPECT_NEAR(m.thrust(1.0), 30.4, 1e-9);
  EXPECT_GE(m.max_thrust_n(), 30.4);
  EXPECT_LT(m.max_thrust_n(), 32.0);
  for (double v = 0.0; v <= m.command(m.max_thrust_n()); v += 0.01) {
    EXPECT_NEAR(m.command(m.thrust(v)), v, 1e-8) << v;
    EXPECT_NEAR(m.command(-m.thrust(v)), -v, 1e-8) << v;
  }
  for (double f = 0.0; f < m.max_thrust_n(); f += 0.37) EXPECT_NEAR(m.thrust(m.command(f)), f, 1e-9) << f;
  EXPECT_DOUBLE_EQ(m.thrust(m.command(1e6)), m.max_thrust_n());
  EXPECT_EQ(m.thrust(5.0), m.thrust(1.0));  // commands are clamped to [-1, 1]
}

TEST(Thrusters, AllocationReproducesFeasibleWrenchesAndKeepsDirectionWhenSaturated) {
  const ThrusterModel m(ThrusterParams{});
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  int feasible = 0, saturated = 0;
  for (int i = 0; i < 500; ++i) {
    Vector6d w;
    for (int k = 0; k < 6; ++k) w[k] = n(rng) * (k < 3 ? 40.0 : 4.0);
    double scale = 0;
    const Eigen::VectorXd f = m.allocate(w, &scale);
    const Vector6d got = m.wrench(f);
    ASSERT_LE(f.cwiseAbs().maxCoeff(), m.max_thrust_n() * (1 + 1e-12));
    if (scale == 1.0) {
      ++feasible;
      EXPECT_LT((got - w).norm(), 1e-9 * w.norm());
      // Minimum norm: the unscaled solution lies in the row space of B (orthogonal to its null space).
      EXPECT_LT((m.matrix().transpose() * (m.matrix() * m.matrix().transpose()).ldlt().solve(got) - f).norm(), 1e-9);
    } else {
      ++saturated;
      EXPECT_LT(scale, 1.0);
      EXPECT_LT((got - scale * w).norm(), 1e-9 * w.norm());
      EXPECT_NEAR(f.cwiseAbs().maxCoeff(), m.max_thrust_n(), 1e-9);
    }
  }
  EXPECT_GT(feasible, 50);
  EXPECT_GT(saturated, 50);
}

TEST(Thrusters, PowerFollowsTheMomentumLaw) {
  ThrusterParams p;
  p.power_coefficient = 0.5;
  const ThrusterModel m(p);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(8);
  f[0] = 4.0;
  f[5] = -9.0;
  EXPECT_NEAR(m.power_w(f), 0.5 * (8.0 + 27.0), 1e-12);
}

TEST(Thrusters, BadParametersNameTheField) {
  ThrusterParams p;
  p.layout.resize(5);
  EXPECT_THROW(ThrusterModel{p}, std::invalid_argument);
  p = ThrusterParams{};
  p.layout[2].direction = {1, 1, 0};
  try {
    ThrusterModel m(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ThrusterParams.layout[2].direction"), std::string::npos) << e.what();
  }
  p = ThrusterParams{};
  p.time_constant_s = 0;
  try {
    ThrusterModel m(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ThrusterParams.time_constant_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace riskplan::sim
