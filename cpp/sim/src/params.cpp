// Defaults and validation of riskplan::sim's parameter structs.
#include "riskplan/sim/params.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace riskplan::sim {
namespace {

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void positive(const char* field, double v) {
  if (!(std::isfinite(v) && v > 0))
    throw std::invalid_argument(std::string(field) + ": expected a finite value > 0, got " + fmt(v));
}
void non_negative(const char* field, double v) {
  if (!(std::isfinite(v) && v >= 0))
    throw std::invalid_argument(std::string(field) + ": expected a finite value >= 0, got " + fmt(v));
}
template <typename V>
void finite(const char* field, const V& v) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(field) + ": expected finite values");
}
template <typename V>
void all_non_negative(const char* field, const V& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!(std::isfinite(v[i]) && v[i] >= 0))
      throw std::invalid_argument(std::string(field) + "[" + std::to_string(i) + "]: expected a finite value >= 0, got " +
                                  fmt(v[i]));
}
template <typename V>
void all_positive(const char* field, const V& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!(std::isfinite(v[i]) && v[i] > 0))
      throw std::invalid_argument(std::string(field) + "[" + std::to_string(i) + "]: expected a finite value > 0, got " +
                                  fmt(v[i]));
}

/// Re-throws `f`'s std::invalid_argument with `prefix` in front of its message.
template <typename F>
void prefixed(const std::string& prefix, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(prefix + e.what());
  }
}

}  // namespace

std::vector<Thruster> bluerov2_heavy_layout() {
  const double c = std::sqrt(0.5);
  // Horizontal: (x, y, z) FLU and the unit direction; front pair pointing inward, rear outward.
  std::vector<Thruster> t = {
      {{0.156, -0.111, -0.085}, {c, c, 0.0}},    // front right
      {{0.156, 0.111, -0.085}, {c, -c, 0.0}},    // front left
      {{-0.156, -0.111, -0.085}, {c, -c, 0.0}},  // rear right
      {{-0.156, 0.111, -0.085}, {c, c, 0.0}},    // rear left
      {{0.120, -0.218, 0.0}, {0.0, 0.0, 1.0}},   // vertical front right
      {{0.120, 0.218, 0.0}, {0.0, 0.0, 1.0}},    // vertical front left
      {{-0.120, -0.218, 0.0}, {0.0, 0.0, 1.0}},  // vertical rear right
      {{-0.120, 0.218, 0.0}, {0.0, 0.0, 1.0}},   // vertical rear left
  };
  return t;
}

void ThrusterParams::validate() const {
  if (layout.empty()) throw std::invalid_argument("ThrusterParams.layout: expected at least 6 thrusters, got none");
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const std::string f = "ThrusterParams.layout[" + std::to_string(i) + "]";
    finite((f + ".position_m").c_str(), layout[i].position_m);
    finite((f + ".direction").c_str(), layout[i].direction);
    if (std::abs(layout[i].direction.norm() - 1.0) > 1e-6)
      throw std::invalid_argument(f + ".direction: expected a unit vector, got norm " + fmt(layout[i].direction.norm()));
  }
  if (curve_coefficients.empty())
    throw std::invalid_argument("ThrusterParams.curve_coefficients: expected the coefficients of V, V^3, ..., got none");
  double slope0 = curve_coefficients[0], at1 = 0.0;
  for (std::size_t i = 0; i < curve_coefficients.size(); ++i) {
    if (!std::isfinite(curve_coefficients[i]))
      throw std::invalid_argument("ThrusterParams.curve_coefficients[" + std::to_string(i) + "]: expected a finite value");
    at1 += curve_coefficients[i];
  }
  if (!(slope0 >= 0) || !(at1 > 0))
    throw std::invalid_argument("ThrusterParams.curve_coefficients: expected a curve rising from F(0) = 0 with F(1) > 0, got "
                                "F'(0) = " + fmt(slope0) + ", F(1) = " + fmt(at1));
  positive("ThrusterParams.time_constant_s", time_constant_s);
  non_negative("ThrusterParams.power_coefficient", power_coefficient);
  non_negative("ThrusterParams.hotel_power_w", hotel_power_w);
}

void VehicleParams::validate() const {
  positive("VehicleParams.mass_kg", mass_kg);
  positive("VehicleParams.displaced_volume_m3", displaced_volume_m3);
  finite("VehicleParams.center_of_buoyancy_m", center_of_buoyancy_m);
  all_positive("VehicleParams.inertia_kgm2", inertia_kgm2);
  all_non_negative("VehicleParams.added_mass", added_mass);
  all_non_negative("VehicleParams.linear_damping", linear_damping);
  all_non_negative("VehicleParams.quadratic_damping", quadratic_damping);
  all_positive("VehicleParams.hull_size_m", hull_size_m);
  prefixed("VehicleParams.thrusters: ", [&] { thrusters.validate(); });
}

void EnvironmentParams::validate() const {
  positive("EnvironmentParams.water_density_kgpm3", water_density_kgpm3);
  non_negative("EnvironmentParams.gravity_mps2", gravity_mps2);
}

void CurrentParams::validate() const {
  finite("CurrentParams.mean_mps", mean_mps);
  non_negative("CurrentParams.sigma_mps", sigma_mps);
  non_negative("CurrentParams.vertical_sigma_mps", vertical_sigma_mps);
  positive("CurrentParams.correlation_time_s", correlation_time_s);
}

void NavigationParams::validate() const {
  non_negative("NavigationParams.heading_bias_sigma_rad", heading_bias_sigma_rad);
  non_negative("NavigationParams.scale_factor_sigma", scale_factor_sigma);
  non_negative("NavigationParams.random_walk_m_per_sqrt_m", random_walk_m_per_sqrt_m);
  non_negative("NavigationParams.depth_sigma_m", depth_sigma_m);
  non_negative("NavigationParams.velocity_sigma_mps", velocity_sigma_mps);
  non_negative("NavigationParams.fix_sigma_m", fix_sigma_m);
}

void Perturbation::validate() const {
  if (object.empty()) throw std::invalid_argument("Perturbation.object: expected an object name, got ''");
  non_negative("Perturbation.radius_m", radius_m);
  non_negative("Perturbation.height_m", height_m);
}

void ControllerParams::validate() const {
  non_negative("ControllerParams.kp_position", kp_position);
  non_negative("ControllerParams.ki_position", ki_position);
  non_negative("ControllerParams.kp_velocity", kp_velocity);
  non_negative("ControllerParams.ki_velocity", ki_velocity);
  non_negative("ControllerParams.integral_limit_mps", integral_limit_mps);
  non_negative("ControllerParams.kp_attitude", kp_attitude);
  non_negative("ControllerParams.kd_attitude", kd_attitude);
  positive("ControllerParams.rate_hz", rate_hz);
  non_negative("ControllerParams.governor_lag_start_m", governor_lag_start_m);
  positive("ControllerParams.governor_lag_span_m", governor_lag_span_m);
  non_negative("ControllerParams.governor_min_rate", governor_min_rate);
  if (governor_min_rate > 1.0)
    throw std::invalid_argument("ControllerParams.governor_min_rate: expected at most 1, got " + fmt(governor_min_rate));
}

void SimOptions::validate() const {
  positive("SimOptions.step_s", step_s);
  if (step_s > 0.1) throw std::invalid_argument("SimOptions.step_s: expected at most 0.1 s, got " + fmt(step_s));
  non_negative("SimOptions.warning_distance_m", warning_distance_m);
  non_negative("SimOptions.timeout_factor", timeout_factor);
  non_negative("SimOptions.timeout_margin_s", timeout_margin_s);
  positive("SimOptions.goal_tolerance_m", goal_tolerance_m);
  positive("SimOptions.history_rate_hz", history_rate_hz);
  positive("SimOptions.max_speed_mps", max_speed_mps);
  positive("SimOptions.max_excursion_m", max_excursion_m);
}

void SimConfig::validate() const {
  prefixed("SimConfig.vehicle: ", [&] { vehicle.validate(); });
  prefixed("SimConfig.environment: ", [&] { environment.validate(); });
  prefixed("SimConfig.current: ", [&] { current.validate(); });
  prefixed("SimConfig.navigation: ", [&] { navigation.validate(); });
  for (std::size_t i = 0; i < perturbations.size(); ++i)
    prefixed("SimConfig.perturbations[" + std::to_string(i) + "]: ", [&] { perturbations[i].validate(); });
  prefixed("SimConfig.controller: ", [&] { controller.validate(); });
  prefixed("SimConfig.options: ", [&] { options.validate(); });
  if (options.step_s * controller.rate_hz > 1.0 + 1e-9)
    throw std::invalid_argument("SimConfig.controller.rate_hz: expected at most 1 / options.step_s (" +
                                fmt(1.0 / options.step_s) + " Hz), got " + fmt(controller.rate_hz));
}

}  // namespace riskplan::sim
