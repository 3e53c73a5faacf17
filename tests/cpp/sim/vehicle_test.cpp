// The vehicle's physics against closed forms (open loop, no structures near).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "riskplan/sim/simulator.hpp"
#include "riskplan/sim/vehicle.hpp"

namespace riskplan::sim {
namespace {

/// The default vehicle made neutrally buoyant (and, with `cb_at_cg`, without a restoring moment).
SimConfig neutral(bool cb_at_cg = false) {
  SimConfig c;
  const double rho = c.environment.water_density_kgpm3;
  c.vehicle.displaced_volume_m3 = c.vehicle.mass_kg / rho;
  if (cb_at_cg) c.vehicle.center_of_buoyancy_m.setZero();
  return c;
}

const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();

/// Positive root of f = a u + b u^2.
double steady(double f, double a, double b) { return (-a + std::sqrt(a * a + 4 * b * f)) / (2 * b); }

TEST(Vehicle, SteadySurgeSpeedUnderConstantThrustIsTheDampingRoot) {
  const mapping::Scene empty;
  const Simulator sim(empty, neutral(true));
  VehicleSim v(sim);
  v.reset({0, 0, -10}, kLevel);
  Vector6d w = Vector6d::Zero();
  w[0] = 86.0;
  for (int i = 0; i < 2000; ++i) v.step_wrench(w);  // 20 s: the time constant is ~0.1 s
  const VehicleParams& p = sim.config().vehicle;
  const double u = steady(86.0, p.linear_damping[0], p.quadratic_damping[0]);
  EXPECT_NEAR(u, 0.735, 0.01);  // data/tank-field/README.md's figure
  EXPECT_NEAR(v.body_velocity()[0], u, 1e-9);
  EXPECT_NEAR(v.body_velocity().segment<5>(1).norm(), 0.0, 1e-9);
  EXPECT_NEAR(v.position().z(), -10.0, 1e-9);
}

TEST(Vehicle, NeutralVehicleAtRestStaysPut) {
  const mapping::Scene empty;
  const Simulator sim(empty, neutral());
  VehicleSim v(sim);
  v.reset({3, 4, -10}, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())));
  for (int i = 0; i < 6000; ++i) v.step_wrench(Vector6d::Zero());
  EXPECT_LT((v.position() - Eigen::Vector3d(3, 4, -10)).norm(), 1e-12);
  EXPECT_LT(v.body_velocity().norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(v.attitude()).angle(), 0.7, 1e-12);
}

TEST(Vehicle, PositiveBuoyancyRisesAtTheTerminalSpeed) {
  SimConfig c;  // the default BlueROV2 Heavy is 2.3 N buoyant
  c.vehicle.center_of_buoyancy_m.setZero();
  const mapping::Scene empty;
  const Simulator sim(empty, c);
  VehicleSim v(sim);
  v.reset({0, 0, -10}, kLevel);
  for (int i = 0; i < 3000; ++i) v.step_wrench(Vector6d::Zero());
  const VehicleParams& p = c.vehicle;
  const double net = c.environment.water_density_kgpm3 * c.environment.gravity_mps2 * p.displaced_volume_m3 -
                     p.mass_kg * c.environment.gravity_mps2;
  ASSERT_GT(net, 2.0);
  const double w = steady(net, p.linear_damping[2], p.quadratic_damping[2]);
  EXPECT_NEAR(v.velocity().z(), w, 1e-9);
  EXPECT_NEAR(v.velocity().head<2>().norm(), 0.0, 1e-12);
}

TEST(Vehicle, PassiveVehicleDriftsWithASteadyCurrent) {
  const mapping::Scene empty;
  const Simulator sim(empty, neutral());
  VehicleSim v(sim);
  v.reset({0, 0, -10}, kLevel);
  const Eigen::Vector3d current(0.3, 0.0, -0.05);
  v.set_current(current);
  for (int i = 0; i < 6000; ++i) v.step_wrench(Vector6d::Zero());
  // Surge and heave have linear damping: after 60 s the relative velocity has decayed below 1e-9.
  EXPECT_LT((v.velocity() - current).norm(), 1e-9);
  // Sway has only quadratic damping: v_r(t) = v0 / (1 + b v0 t) from v0 = the current's speed.
  VehicleSim s(sim);
  s.reset({0, 0, -10}, kLevel);
  s.set_current({0.0, 0.2, 0.0});
  for (int i = 0; i < 6000; ++i) s.step_wrench(Vector6d::Zero());
  const VehicleParams& p = sim.config().vehicle;
  const double b = p.quadratic_damping[1] / (p.mass_kg + p.added_mass[1]);
  EXPECT_NEAR(0.2 - s.velocity().y(), 0.2 / (1 + b * 0.2 * 60.0), 2e-4);
}

// A free vehicle given an impulse: u(t) = a u0 e^{-at} / (a + b u0 (1 - e^{-at})), a = d_l/(m+m_A),
// b = d_q/(m+m_A) (u0 / (1 + b u0 t) for sway, which has no linear damping). Bullet's semi-implicit Euler is first order: the largest deviation over 3 s
// shrinks tenfold from a 0.01 s to a 0.001 s step and is then below 0.2 % of u0.
double impulse_error(double step, int axis, bool rigid) {
  SimConfig c = neutral(true);
  c.options.step_s = step;
  c.controller.rate_hz = 1.0 / step;
  const mapping::Scene empty;
  const Simulator sim(empty, c);
  const VehicleParams& p = c.vehicle;
  VehicleSim v(sim);
  Vector6d nu = Vector6d::Zero();
  const double u0 = 0.6;
  nu[axis] = u0;
  v.reset({0, 0, -10}, kLevel, nu);
  const double m = p.mass_kg + (rigid ? 0.0 : p.added_mass[axis]);
  const double a = p.linear_damping[axis] / m, b = p.quadratic_damping[axis] / m;
  double worst = 0;
  const int steps = static_cast<int>(std::lround(3.0 / step));
  for (int i = 1; i <= steps; ++i) {
    v.step_wrench(Vector6d::Zero());
    const double t = i * step, e = std::exp(-a * t);
    const double u = a > 0 ? a * u0 * e / (a + b * u0 * (1 - e)) : u0 / (1 + b * u0 * t);  // a -> 0: sway
    worst = std::max(worst, std::abs(v.body_velocity()[axis] - u));
  }
  return worst / u0;
}

TEST(Vehicle, ImpulseDeceleratesAsTheAddedMassPredicts) {
  for (int axis : {0, 1, 2}) {
    const double coarse = impulse_error(0.01, axis, false), fine = impulse_error(0.001, axis, false);
    EXPECT_LT(fine, 2e-3) << axis;
    EXPECT_LT(fine, coarse / 7) << axis;  // first order
    // The same law without the added mass is far off: the test tells the two apart.
    EXPECT_GT(impulse_error(0.001, axis, true), 0.05) << axis;
  }
}

TEST(Vehicle, TenMinutesOfFullCommandsNeverDiverge) {
  const mapping::Scene empty;
  const Simulator sim(empty, SimConfig{});
  VehicleSim v(sim);
  v.reset({0, 0, -10}, kLevel);
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> sign(0, 1);
  Eigen::VectorXd demand(8);
  double top_speed = 0, top_rate = 0;
  for (int second = 0; second < 600; ++second) {
    for (int j = 0; j < 8; ++j) demand[j] = (sign(rng) ? 1.0 : -1.0) * 1e3;  // beyond saturation
    for (int i = 0; i < 100; ++i) {
      v.step(demand);
      ASSERT_TRUE(v.position().allFinite() && v.velocity().allFinite() && v.angular_velocity().allFinite())
          << "t = " << v.time_s();
      top_speed = std::max(top_speed, v.velocity().norm());
      top_rate = std::max(top_rate, v.angular_velocity().norm());
    }
  }
  EXPECT_LT(top_speed, 1.5);  // full thrust reaches about 0.73 m/s per axis
  EXPECT_LT(top_rate, 20.0);
  EXPECT_NEAR(v.time_s(), 600.0, 1e-6);
}

TEST(Vehicle, ThrustFollowsTheFirstOrderLag) {
  const mapping::Scene empty;
  const Simulator sim(empty, neutral(true));
  VehicleSim v(sim);
  v.reset({0, 0, -10}, kLevel);
  Eigen::VectorXd demand = Eigen::VectorXd::Zero(8);
  demand[4] = 10.0;
  const double tau = sim.config().vehicle.thrusters.time_constant_s;
  for (int i = 1; i <= 20; ++i) {
    v.step(demand);
    EXPECT_NEAR(v.thrust_n()[4], 10.0 * (1 - std::exp(-i * 0.01 / tau)), 1e-12);
  }
}

}  // namespace
}  // namespace riskplan::sim
