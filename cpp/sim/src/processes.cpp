// The run's random processes: stream seeds, the OU current, dead-reckoning error.
#include "riskplan/sim/processes.hpp"

#include <cmath>

#include <boost/random/normal_distribution.hpp>

namespace riskplan::sim {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// A standard normal draw (Boost's ziggurat: several times faster than libstdc++'s polar method).
double gauss(std::mt19937_64& rng) { return boost::random::normal_distribution<double>()(rng); }

}  // namespace

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t run_index, Stream stream) {
  return splitmix64(splitmix64(splitmix64(seed) ^ run_index) ^ static_cast<std::uint64_t>(stream));
}

OuCurrent::OuCurrent(const CurrentParams& params, double step_s, std::uint64_t seed)
    : mean_(params.mean_mps),
      sigma_(params.sigma_mps, params.sigma_mps, params.vertical_sigma_mps),
      decay_(std::exp(-step_s / params.correlation_time_s)),
      spread_(std::sqrt(-std::expm1(-2.0 * step_s / params.correlation_time_s))),
      rng_(seed) {
  for (int k = 0; k < 3; ++k) value_[k] = mean_[k] + (sigma_[k] > 0 ? sigma_[k] * gauss(rng_) : 0.0);
}

void OuCurrent::step() {
  for (int k = 0; k < 3; ++k) {
    if (sigma_[k] > 0)
      value_[k] = mean_[k] + decay_ * (value_[k] - mean_[k]) + sigma_[k] * spread_ * gauss(rng_);
  }
}

NavigationError::NavigationError(const NavigationParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  heading_bias_ = params_.heading_bias_sigma_rad * gauss(rng_);
  scale_ = params_.scale_factor_sigma * gauss(rng_);
  const double c = std::cos(heading_bias_), s = std::sin(heading_bias_);
  drift_ << (1.0 + scale_) * c - 1.0, -(1.0 + scale_) * s, (1.0 + scale_) * s, (1.0 + scale_) * c - 1.0;
}

void NavigationError::advance(const Eigen::Vector3d& dp) {
  const Eigen::Vector2d d = dp.head<2>();
  horizontal_ += drift_ * d;
  if (params_.random_walk_m_per_sqrt_m > 0) {
    const double k = params_.random_walk_m_per_sqrt_m * std::sqrt(d.norm());
    const double a = gauss(rng_), b = gauss(rng_);
    horizontal_ += k * Eigen::Vector2d(a, b);
  }
  depth_error_ = params_.depth_sigma_m > 0 ? params_.depth_sigma_m * gauss(rng_) : 0.0;
}

void NavigationError::fix() {
  const double a = gauss(rng_), b = gauss(rng_);
  horizontal_ = params_.fix_sigma_m * Eigen::Vector2d(a, b);
}

Eigen::Vector3d NavigationError::velocity_noise() {
  if (params_.velocity_sigma_mps <= 0) return Eigen::Vector3d::Zero();
  const double a = gauss(rng_), b = gauss(rng_), c = gauss(rng_);
  return params_.velocity_sigma_mps * Eigen::Vector3d(a, b, c);
}

}  // namespace riskplan::sim
