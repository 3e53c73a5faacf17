#pragma once
// The trajectory reference (cubic Hermite interpolation of the 10 Hz samples by a moving index)
// and the cascaded tracking controller (ControllerParams), both internal to riskplan::sim.
#include <vector>

#include <Eigen/Core>

#include "riskplan/motion/trajectory.hpp"
#include "riskplan/sim/params.hpp"
#include "riskplan/sim/thrusters.hpp"

namespace riskplan::sim {

/// The reference at one time: position, velocity, acceleration (world), heading and its rate.
struct Reference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double heading = 0.0;       // unwrapped (rad)
  double heading_rate = 0.0;  // rad/s
};

/// Evaluates a trajectory at non-decreasing times (a moving index: O(1) per call); before the
/// first sample and after the last it holds the end samples at rest.
class ReferenceTrack {
 public:
  explicit ReferenceTrack(const motion::Trajectory& trajectory);
  Reference at(double t);
  double end_time() const { return traj_.t.back(); }
  Eigen::Vector3d end_position() const { return traj_.position.row(static_cast<Eigen::Index>(traj_.size() - 1)).transpose(); }

 private:
  const motion::Trajectory& traj_;
  std::vector<double> heading_;  // unwrapped
  std::size_t index_ = 0;
};

/// The reference governor (ControllerParams.governor): the rate in [governor_min_rate, 1] at which
/// the reference time advances, from the along-track lag of `estimate` behind `ref`; 1 where the
/// reference is at rest (no along-track direction).
double governor_rate(const ControllerParams& params, const Reference& ref, const Eigen::Vector3d& estimate);

/// `ref` as seen by a reference time advancing at `rate` per second: velocity and heading rate
/// times rate, acceleration times rate^2 (the rate's own change is not fed forward).
Reference scale_reference(Reference ref, double rate);

/// What the controller sees: the estimated position and velocity (world), the attitude (body to
/// world, from the INS) and the body angular velocity.
struct Estimate {
  Eigen::Vector3d position, velocity;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d body_rates;
};

class Controller {
 public:
  Controller(const ControllerParams& params, const VehicleParams& vehicle, double weight_n, double buoyancy_n,
             double period_s);
  /// The body wrench for `estimate` tracking `ref`; `saturated` (the last allocation was scaled
  /// down) freezes the integrators (anti-windup).
  Vector6d wrench(const Estimate& estimate, const Reference& ref, bool saturated);

 private:
  ControllerParams p_;
  VehicleParams v_;
  double weight_, buoyancy_, dt_;
  Eigen::Vector3d mass_, inertia_;  // effective (rigid + added) per body axis
  Eigen::Vector3d int_position_ = Eigen::Vector3d::Zero(), int_velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace riskplan::sim
