#pragma once
/// @file
/// The thruster system: the 6 x n configuration matrix of a layout, the T200 thrust curve and its
/// inverse, wrench allocation with saturation, and the power model. Pure computation (no state);
/// the first-order thrust dynamics live in the vehicle (vehicle.hpp).

#include <vector>

#include <Eigen/Core>

#include "riskplan/sim/params.hpp"

namespace riskplan::sim {

class ThrusterModel {
 public:
  /// Validates `params` (std::invalid_argument naming ThrusterParams.field) and precomputes the
  /// configuration matrix, its pseudo-inverse and the curve's inverse table. Throws when the
  /// layout cannot produce every wrench (configuration matrix of rank < 6).
  explicit ThrusterModel(const ThrusterParams& params);

  std::size_t size() const { return static_cast<std::size_t>(matrix_.cols()); }
  /// B: column j is thruster j's body wrench (force; position x force) per newton of thrust.
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& matrix() const { return matrix_; }
  /// B+ = B^T (B B^T)^-1, the minimum-norm allocation.
  const Eigen::Matrix<double, Eigen::Dynamic, 6>& pseudo_inverse() const { return pinv_; }
  /// The largest thrust of the curve on V in [0, 1] (N): saturation is |F| <= max_thrust_n().
  double max_thrust_n() const { return max_thrust_; }

  /// F(V) (N) for a command V (clamped to [-1, 1]).
  double thrust(double command) const;
  /// The command V in [-1, 1] whose thrust is `thrust_n` (clamped to +-max_thrust_n()), on the
  /// curve's rising part (monotone table, refined by Newton steps; |F(V) - F| < 1e-9 N).
  double command(double thrust_n) const;

  /// Thrusts for a body wrench: the minimum-norm allocation B+ w, scaled down as a whole (keeping
  /// the wrench's direction) when a thruster would exceed max_thrust_n(). Returns the scale in
  /// (0, 1] (1: not saturated) through `scale` when given. `out` must have size() rows.
  void allocate(const Vector6d& wrench, Eigen::Ref<Eigen::VectorXd> out, double* scale = nullptr) const;
  Eigen::VectorXd allocate(const Vector6d& wrench, double* scale = nullptr) const;
  /// B f.
  Vector6d wrench(const Eigen::Ref<const Eigen::VectorXd>& thrusts) const { return matrix_ * thrusts; }
  /// Sum over thrusters of k |F_j|^1.5 (W), hotel power excluded.
  double power_w(const Eigen::Ref<const Eigen::VectorXd>& thrusts) const;

 private:
  ThrusterParams params_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> matrix_;
  Eigen::Matrix<double, Eigen::Dynamic, 6> pinv_;
  double max_thrust_ = 0.0;
  double v_max_ = 1.0;                 ///< command of the maximum thrust
  std::vector<double> table_thrust_;   ///< F at uniform V in [0, v_max_]
  double curve_derivative(double v) const;
};

}  // namespace riskplan::sim
