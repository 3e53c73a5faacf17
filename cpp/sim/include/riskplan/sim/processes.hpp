#pragma once
/// @file
/// The random processes of a run: the Ornstein-Uhlenbeck current, the dead-reckoning error, and
/// the derivation of a run's random streams from (experiment seed, run index, stream id).

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "riskplan/sim/params.hpp"

namespace riskplan::sim {

/// Stream ids of one run (each stream its own engine, so one process's draws never shift another's).
enum class Stream : std::uint64_t { Perturbation = 1, Current = 2, Navigation = 3 };

/// The seed of one stream: SplitMix64 applied to seed, run index and stream id in turn.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t run_index, Stream stream);

/// The current: exact OU update per axis at a fixed step, started from the stationary law
/// (mean + sigma xi), so its statistics hold from t = 0.
class OuCurrent {
 public:
  OuCurrent(const CurrentParams& params, double step_s, std::uint64_t seed);
  const Eigen::Vector3d& value() const { return value_; }  ///< world frame (m/s)
  void step();  ///< advances by step_s

 private:
  Eigen::Vector3d mean_, sigma_, value_;
  double decay_ = 0.0;   ///< e^(-dt/T)
  double spread_ = 0.0;  ///< sqrt(1 - e^(-2 dt/T))
  std::mt19937_64 rng_;  ///< normal draws by Boost.Random's ziggurat (stateless), in processes.cpp
};

/// Dead-reckoning error (estimated - true position, world frame), see NavigationParams.
class NavigationError {
 public:
  NavigationError(const NavigationParams& params, std::uint64_t seed);
  /// Adds the error of integrating the true horizontal displacement `dp` (z ignored) and draws a
  /// new depth-sensor error.
  void advance(const Eigen::Vector3d& dp);
  /// A position fix: the horizontal error becomes N(0, fix_sigma_m) per axis.
  void fix();
  Eigen::Vector3d error() const { return {horizontal_.x(), horizontal_.y(), depth_error_}; }
  /// White noise on the velocity the controller sees (m/s, 3-D).
  Eigen::Vector3d velocity_noise();
  double heading_bias_rad() const { return heading_bias_; }
  double scale_factor_error() const { return scale_; }

 private:
  NavigationParams params_;
  double heading_bias_ = 0.0, scale_ = 0.0, depth_error_ = 0.0;
  Eigen::Matrix2d drift_;  ///< (1 + s) Rz(b) - I
  Eigen::Vector2d horizontal_ = Eigen::Vector2d::Zero();
  std::mt19937_64 rng_;  ///< normal draws by Boost.Random's ziggurat (stateless), in processes.cpp
};

}  // namespace riskplan::sim
