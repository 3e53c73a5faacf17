#pragma once
/// @file
/// The physics of one run: a double-precision Bullet world holding the true scene's structures as
/// static bodies (moved by the run's object offsets) and the vehicle as a rigid body, with the
/// hydrodynamics (simulator.hpp's formulation), restoring forces and thruster dynamics applied in
/// Bullet's pre-tick callback at the fixed step. Simulator::run drives it with the controller;
/// tests drive it open loop. Not thread-safe (one per thread); cheap to build.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "riskplan/sim/params.hpp"

namespace riskplan::sim {

class Simulator;
struct ObjectOffset;

class VehicleSim {
 public:
  /// A world for `simulator`'s scene and vehicle, the objects moved by `offsets`. The vehicle
  /// starts at the origin, level, at rest, thrusts zero, no current.
  explicit VehicleSim(const Simulator& simulator, const std::vector<ObjectOffset>& offsets = {});
  ~VehicleSim();
  VehicleSim(const VehicleSim&) = delete;
  VehicleSim& operator=(const VehicleSim&) = delete;

  /// Places the vehicle (CG position, world; attitude body to world) with body velocity
  /// (u, v, w, p, q, r); thrusts to zero.
  void reset(const Eigen::Vector3d& position_m, const Eigen::Quaterniond& attitude,
             const Vector6d& body_velocity = Vector6d::Zero());
  /// With `far` true, Bullet's contact generation is skipped in the following steps: for the
  /// caller who knows that no structure is within reach (Simulator::run sets it while the
  /// monitor's lower bound on the clearance exceeds 0.25 m). Default false.
  void set_structures_far(bool far);
  /// The water's velocity (world) from the next step on.
  void set_current(const Eigen::Vector3d& current_mps);

  /// One step with thrust demands (N per thruster, clamped to the saturation thrust, reached
  /// through the first-order lag) plus an optional extra body wrench at the CG.
  void step(const Eigen::Ref<const Eigen::VectorXd>& thrust_demand_n, const Vector6d& extra_wrench = Vector6d::Zero());
  /// One step with a body wrench applied directly at the CG (no thrusters): open-loop tests.
  void step_wrench(const Vector6d& wrench);

  double time_s() const;
  Eigen::Vector3d position() const;         ///< CG, world
  Eigen::Quaterniond attitude() const;      ///< body to world
  Eigen::Matrix3d rotation() const;         ///< body to world
  Eigen::Vector3d velocity() const;         ///< world
  Eigen::Vector3d angular_velocity() const; ///< world
  Vector6d body_velocity() const;           ///< (u, v, w, p, q, r), body
  const Eigen::VectorXd& thrust_n() const;  ///< actual thrusts (after the lag)
  /// Thruster power at the thrusts of the last step (none after step_wrench) plus hotel power (W).
  double power_w() const;
  /// Bullet contact points of the vehicle with the structures after the last step.
  int contact_points() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace riskplan::sim
