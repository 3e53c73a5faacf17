// Trajectory reference and cascaded tracking controller.
#include "controller.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace riskplan::sim {

ReferenceTrack::ReferenceTrack(const motion::Trajectory& trajectory) : traj_(trajectory), heading_(trajectory.heading) {
  for (std::size_t i = 1; i < heading_.size(); ++i) {
    double d = std::remainder(trajectory.heading[i] - trajectory.heading[i - 1], 2.0 * M_PI);
    heading_[i] = heading_[i - 1] + d;
  }
}

Reference ReferenceTrack::at(double t) {
  Reference r;
  const std::size_t n = traj_.size();
  if (t >= traj_.t[n - 1] || n == 1) {
    r.position = traj_.position.row(static_cast<Eigen::Index>(n - 1)).transpose();
    r.heading = heading_[n - 1];
    return r;
  }
  if (t <= traj_.t[0]) {
    r.position = traj_.position.row(0).transpose();
    r.heading = heading_[0];
    return r;
  }
  while (index_ + 2 < n && traj_.t[index_ + 1] <= t) ++index_;
  const auto i = static_cast<Eigen::Index>(index_);
  const double h = traj_.t[index_ + 1] - traj_.t[index_], s = (t - traj_.t[index_]) / h;
  const Eigen::Vector3d p0 = traj_.position.row(i).transpose(), p1 = traj_.position.row(i + 1).transpose();
  const Eigen::Vector3d m0 = h * traj_.velocity.row(i).transpose(), m1 = h * traj_.velocity.row(i + 1).transpose();
  const double s2 = s * s, s3 = s2 * s;
  r.position = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  r.velocity = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
  r.acceleration = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
  r.heading = heading_[index_] + s * (heading_[index_ + 1] - heading_[index_]);
  r.heading_rate = (heading_[index_ + 1] - heading_[index_]) / h;
  return r;
}

double governor_rate(const ControllerParams& p, const Reference& ref, const Eigen::Vector3d& estimate) {
  const double speed = ref.velocity.norm();
  if (!(speed > 1e-9)) return 1.0;
  const double lag = (ref.position - estimate).dot(ref.velocity) / speed;
  return std::clamp(1.0 - (lag - p.governor_lag_start_m) / p.governor_lag_span_m, p.governor_min_rate, 1.0);
}

Reference scale_reference(Reference ref, double rate) {
  ref.velocity *= rate;
  ref.acceleration *= rate * rate;
  ref.heading_rate *= rate;
  return ref;
}

Controller::Controller(const ControllerParams& params, const VehicleParams& vehicle, double weight_n, double buoyancy_n,
                       double period_s)
    : p_(params), v_(vehicle), weight_(weight_n), buoyancy_(buoyancy_n), dt_(period_s) {
  mass_ = Eigen::Vector3d::Constant(vehicle.mass_kg) + vehicle.added_mass.head<3>();
  inertia_ = vehicle.inertia_kgm2 + vehicle.added_mass.tail<3>();
}

Vector6d Controller::wrench(const Estimate& e, const Reference& ref, bool saturated) {
  const Eigen::Matrix3d& R = e.rotation;
  // Outer loop: position -> velocity command; inner loop: velocity -> acceleration command.
  const Eigen::Vector3d ep = ref.position - e.position;
  if (!saturated && p_.ki_position > 0) int_position_ += ep * dt_;
  Eigen::Vector3d vc = p_.kp_position * ep + p_.ki_position * int_position_;
  if (p_.velocity_feedforward) vc += ref.velocity;
  const Eigen::Vector3d ev = vc - e.velocity;
  if (!saturated && p_.ki_velocity > 0) {
    const double lim = p_.integral_limit_mps / p_.ki_velocity;
    int_velocity_ = (int_velocity_ + ev * dt_).cwiseMax(-lim).cwiseMin(lim);
  }
  Eigen::Vector3d ac = p_.kp_velocity * ev + p_.ki_velocity * int_velocity_;
  if (p_.acceleration_feedforward) ac += ref.acceleration;

  Vector6d w;
  w.head<3>() = mass_.cwiseProduct(R.transpose() * ac);
  // Attitude: level roll and pitch, yaw on the reference heading (geometric rotation error).
  const Eigen::Matrix3d Rd = Eigen::AngleAxisd(ref.heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d E = Rd.transpose() * R - R.transpose() * Rd;
  const Eigen::Vector3d er = 0.5 * Eigen::Vector3d(E(2, 1), E(0, 2), E(1, 0));
  const Eigen::Vector3d wd = R.transpose() * Eigen::Vector3d(0, 0, ref.heading_rate);
  w.tail<3>() = inertia_.cwiseProduct(-p_.kp_attitude * er - p_.kd_attitude * (e.body_rates - wd));
  if (p_.model_compensation) {
    Vector6d nu;
    nu << R.transpose() * e.velocity, e.body_rates;
    w += (v_.linear_damping + v_.quadratic_damping.cwiseProduct(nu.cwiseAbs())).cwiseProduct(nu);
    const Eigen::Vector3d down = -R.row(2).transpose();
    const Eigen::Vector3d buoyancy = -buoyancy_ * down;
    w.head<3>() -= weight_ * down + buoyancy;
    w.tail<3>() -= v_.center_of_buoyancy_m.cross(buoyancy);
  }
  return w;
}

}  // namespace riskplan::sim
