#pragma once
/// @file
/// Parameters of riskplan::sim: the vehicle (rigid body, hydrodynamics, thrusters), the
/// environment (water, ocean current), navigation error, per-run perturbation of object poses, the
/// trajectory-tracking controller and the run options. Plain structs with defaults (the BlueROV2
/// Heavy of von Benzon et al. 2022, data/tank-field/README.md); each has validate(), which throws
/// std::invalid_argument naming `Struct.field` and what was expected.
///
/// Frames: world x east, y north, z up (the scene's frame); body x forward, y left, z up (FLU).
/// Units: SI, in every field name's suffix.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace riskplan::sim {

/// 6-DOF coefficients in the body frame: (surge, sway, heave, roll, pitch, yaw).
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// One thruster: where it sits and the direction of its positive thrust (body frame, FLU).
struct Thruster {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< relative to the centre of gravity
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit vector (validate() checks |d| = 1 within 1e-6)
};

/// The BlueROV2 Heavy layout, converted to FLU from von Benzon et al. 2022 (MATLAB
/// `Thrust_Allocation`, x forward, y right, z down): horizontal thrusters at (±0.156, ±0.111,
/// -0.085) m pointing at ±45° in the horizontal plane (front pair inward, rear pair outward, so
/// four positive thrusts give pure surge); vertical thrusters at the frame corners (±0.120,
/// ±0.218, 0) m pointing up (positions chosen from the frame's drawings: the paper's table of
/// vertical positions was not available). Order: front-right, front-left, rear-right, rear-left
/// horizontal, then front-right, front-left, rear-right, rear-left vertical.
std::vector<Thruster> bluerov2_heavy_layout();

/// Thrusters: layout, the T200 curve, first-order dynamics and the power model.
struct ThrusterParams {
  std::vector<Thruster> layout = bluerov2_heavy_layout();
  /// Thrust F(V) = sum_k c_k V^(2k+1) (N) of the normalised command V in [-1, 1]: coefficients of
  /// V^1, V^3, V^5, V^7, V^9 (the published T200 fit, 30.4 N at V = 1). The curve's maximum on
  /// [0, 1] is the saturation thrust; commands are found by inverting it on its rising part.
  std::vector<double> curve_coefficients = {8.9, 176.0, -404.1, 389.9, -140.3};
  double time_constant_s = 0.05;  ///< first-order lag of the thrust (s), > 0
  /// P = k |F|^1.5 per thruster (W; momentum theory's law), k fitted to Blue Robotics' public T200
  /// chart at 12 V (see docs/simulation.md for the points).
  double power_coefficient = 0.93;
  double hotel_power_w = 30.0;  ///< electronics, sensors and lights (W), always on
  void validate() const;
};

/// The rigid body and its hydrodynamics (Fossen's model, diagonal matrices).
struct VehicleParams {
  double mass_kg = 13.5;
  double displaced_volume_m3 = 0.0134;  ///< buoyancy = rho g V (slightly positive for the default)
  /// Centre of buoyancy relative to the centre of gravity (body frame, m).
  Eigen::Vector3d center_of_buoyancy_m = Eigen::Vector3d(0.0, 0.0, 0.01);
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(0.26, 0.23, 0.37);  ///< about the CG, body axes
  /// Added mass: (X_udot, Y_vdot, Z_wdot) kg, (K_pdot, M_qdot, N_rdot) kg m^2, positive values.
  Vector6d added_mass = (Vector6d() << 6.36, 7.12, 18.68, 0.189, 0.135, 0.222).finished();
  /// Linear damping (N s/m x3, N m s/rad x3), >= 0.
  Vector6d linear_damping = (Vector6d() << 13.7, 0.0, 33.0, 0.0, 0.8, 0.0).finished();
  /// Quadratic damping (N s^2/m^2 x3, N m s^2/rad^2 x3), >= 0.
  Vector6d quadratic_damping = (Vector6d() << 141.0, 217.0, 190.0, 1.19, 0.47, 1.5).finished();
  /// Hull box (length x, width y, height z) centred on the CG: Bullet's collision shape and the
  /// monitor's FCL box.
  Eigen::Vector3d hull_size_m = Eigen::Vector3d(0.457, 0.575, 0.254);
  ThrusterParams thrusters;
  void validate() const;
};

/// The water.
struct EnvironmentParams {
  double water_density_kgpm3 = 1025.0;
  double gravity_mps2 = 9.81;
  void validate() const;
};

/// Ocean current (world frame), an exact Ornstein-Uhlenbeck process per axis:
/// x' = m + e^(-dt/T) (x - m) + sigma sqrt(1 - e^(-2 dt/T)) xi, started from its stationary law.
struct CurrentParams {
  Eigen::Vector3d mean_mps = Eigen::Vector3d::Zero();  ///< mean (its direction is the current's)
  double sigma_mps = 0.0;            ///< stationary standard deviation of each horizontal axis, >= 0
  double vertical_sigma_mps = 0.0;   ///< same for the vertical axis, >= 0
  double correlation_time_s = 60.0;  ///< T, > 0
  void validate() const;
};

/// Dead reckoning (DVL + INS, no GPS): the estimate's horizontal error grows with the distance
/// travelled ds (true horizontal displacement dp per step):
/// de = ((1 + s) Rz(b) - I) dp + random_walk sqrt(ds) xi (2-D), with the per-run heading bias
/// b ~ N(0, heading_bias_sigma) and scale-factor error s ~ N(0, scale_factor_sigma). Depth comes
/// from a pressure sensor (white noise). A position fix resets the horizontal error to
/// N(0, fix_sigma) per axis. Defaults give about 0.5 % of the distance travelled (1 sigma).
struct NavigationParams {
  double heading_bias_sigma_rad = 0.004;
  double scale_factor_sigma = 0.003;
  double random_walk_m_per_sqrt_m = 0.01;
  double depth_sigma_m = 0.01;        ///< white noise of the estimated depth (m)
  double velocity_sigma_mps = 0.005;  ///< white noise of the velocity the controller sees (m/s)
  double fix_sigma_m = 0.1;           ///< error left by a position fix (m, per horizontal axis)
  /// Read by the Python layer (`riskplan simulate`), which then passes the inspection actions as
  /// Simulator::run's `fix_actions`; the C++ run itself takes fixes only from `fix_actions`.
  bool fixes_at_inspections = false;
  void validate() const;
};

/// Per-run displacement of one object of the true scene (all its primitives together): an offset
/// with r uniform in [0, radius_m] (uniform in r, as the paper drew it, not uniform in area), angle
/// uniform in [0, 2 pi), dz uniform in [0, height_m].
struct Perturbation {
  std::string object;  ///< a name in the scene's object_names()
  double radius_m = 0.5;
  double height_m = 1.0;
  void validate() const;
};

/// Cascaded trajectory tracking on the estimated state (world frame): velocity command
/// v_c = v_ref + kp_position (r - p_est) + ki_position integral(r - p_est), acceleration command
/// a_c = a_ref + kp_velocity (v_c - v_est) + ki_velocity integral(v_c - v_est), force =
/// effective mass (m + m_A per body axis) a_c + damping and restoring compensation; attitude:
/// roll and pitch level, yaw tracking the trajectory's heading, PD on the rotation error with the
/// heading rate as feed-forward.
///
/// The reference is the trajectory at the reference time tau. With `governor` on (the default),
/// tau advances at rate = clamp(1 - (e_along - governor_lag_start_m) / governor_lag_span_m,
/// governor_min_rate, 1) per second, e_along the along-track lag of the estimated position behind
/// the reference (the lag projected on the reference velocity's direction), and the reference
/// velocity, acceleration and heading rate are scaled by rate, rate^2 and rate: a vehicle slowed by
/// current, saturation or contact is led along the path later instead of chasing a reference that
/// runs away. With it off, tau is the simulated time (time-indexed tracking).
struct ControllerParams {
  double kp_position = 0.8;       ///< 1/s
  double ki_position = 0.0;       ///< 1/s^2
  double kp_velocity = 3.0;       ///< 1/s
  double ki_velocity = 0.5;       ///< 1/s^2
  double integral_limit_mps = 0.3;  ///< bound on each axis of the velocity integral's contribution (m/s^2 / m/s)
  double kp_attitude = 6.0;       ///< 1/s^2
  double kd_attitude = 5.0;       ///< 1/s
  bool velocity_feedforward = true;
  bool acceleration_feedforward = true;
  bool model_compensation = true;  ///< damping and restoring compensation in the wrench
  double rate_hz = 100.0;          ///< control rate; the period is rounded to whole steps
  bool governor = true;                ///< progress-based reference time (false: tau = simulated time)
  double governor_lag_start_m = 0.1;   ///< e0: along-track lag (m) below which tau runs at full rate, >= 0
  double governor_lag_span_m = 4.0;    ///< e1: further lag (m) over which the rate falls from 1 to 0, > 0
  double governor_min_rate = 0.0;      ///< lower bound of the rate, in [0, 1]
  void validate() const;
};

/// How runs are stepped, monitored and ended.
struct SimOptions {
  double step_s = 0.01;               ///< fixed physics step (s)
  double warning_distance_m = 1.0;    ///< near miss below this clearance (m), >= 0
  bool contact_ends_mission = true;   ///< a contact ends the run with Outcome::Collision
  double timeout_factor = 2.0;        ///< timeout = duration * factor + margin
  double timeout_margin_s = 60.0;
  double goal_tolerance_m = 0.5;      ///< goal reached: past the end time, estimate within this of the end
  bool cull = true;                   ///< broad-phase culling of the monitor (false: every object every step)
  double history_rate_hz = 10.0;      ///< rate of History rows (the last state is always recorded)
  double max_speed_mps = 20.0;        ///< above this (or non-finite state) the run is Diverged
  /// A vehicle farther than this from its reference position (m) has left any sane envelope
  /// (flown off, sunk through the seafloor, risen out of the water): the run is Diverged.
  double max_excursion_m = 100.0;
  void validate() const;
};

/// Everything a Simulator needs besides the scene.
struct SimConfig {
  VehicleParams vehicle;
  EnvironmentParams environment;
  CurrentParams current;
  NavigationParams navigation;
  std::vector<Perturbation> perturbations;
  ControllerParams controller;
  SimOptions options;
  void validate() const;  ///< every member's validate(), names prefixed "SimConfig."
};

}  // namespace riskplan::sim
