#pragma once
/// @file
/// A forward-looking multibeam imaging sonar (Teledyne BlueView P900-90 class) simulated by ray
/// casting against a Scene, and sonar surveys: sequences of pings along a path.
///
/// Sensor frame: x forward, y left, z up. A pose is (x, y, z, yaw, pitch) with the sensor
/// orientation R = Rz(yaw) · Ry(pitch); by the right-hand rule a positive pitch tilts the sonar
/// *down* (x rotates towards -z). Beam b of B has azimuth -h/2 + b·h/(B-1) (beam 0 on the right,
/// positive azimuth to the left); each beam is a vertical fan of `elevation_rays` rays at
/// elevations -v/2 ... +v/2 (evenly spaced; one ray at elevation 0 when there is one).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/scene.hpp"
#include "riskplan/mapping/types.hpp"

namespace riskplan::mapping {

/// Sonar parameters. Defaults follow the P900-90 (REFERENCES.md): 90° × 20° field of view, 512
/// beams, useful range 1–60 m (the datasheet's "optimal" 2–60 m with a 1 m blind zone), range
/// noise σ = 0.027 m (UUV Simulator).
///
/// A beam returns the nearest hit among its elevation rays whose range lies in
/// [min_range_m, max_range_m] (a ray whose first hit is closer than min_range_m is blocked and
/// returns nothing). That return is then lost (a dropout) with probability
///   p(θ) = dropout_normal + (dropout_grazing - dropout_normal) · (θ / 90°)^dropout_exponent,
/// θ the incidence angle between the ray and the surface normal (0 = head-on, 90° = grazing).
/// With the defaults p is 2 % head-on, 7.8 % at 45°, 20 % at 60°, 62 % at 80°. A kept return
/// gets Gaussian range noise N(0, σ²); a noisy range beyond max_range_m is no return.
struct SonarModel {
  double horizontal_fov_deg = 90.0;   ///< total horizontal aperture (deg), (0, 360)
  double vertical_fov_deg = 20.0;     ///< total vertical aperture of each beam's fan (deg), [0, 180)
  std::size_t beams = 512;            ///< beams across the horizontal aperture, >= 1
  std::size_t elevation_rays = 8;     ///< rays per beam across the vertical aperture, >= 1
  double min_range_m = 1.0;           ///< blind zone (m), >= 0
  double max_range_m = 60.0;          ///< beyond this there is no return (m), > min_range_m
  double range_noise_sigma_m = 0.027; ///< standard deviation of the range noise (m), >= 0
  double dropout_normal = 0.02;       ///< dropout probability at normal incidence, [0, 1]
  double dropout_grazing = 0.95;      ///< dropout probability at grazing incidence, [0, 1]
  double dropout_exponent = 4.0;      ///< shape of the incidence law, > 0
  double ping_rate_hz = 10.0;         ///< pings per second for surveys built from a path, > 0
  /// false: the endpoint lies along the elevation ray that returned (a 3-D sonar); true: along
  /// the beam's centre axis (elevation 0), like a 2-D imaging sonar that cannot resolve elevation.
  bool elevation_ambiguity = false;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  std::size_t rays_per_ping() const { return beams * elevation_rays; }
  /// Unit direction of beam b's centre axis (elevation 0) in the sensor frame.
  Eigen::Vector3d beam_direction(std::size_t b) const;
  /// Unit direction of ray e of beam b in the sensor frame.
  Eigen::Vector3d ray_direction(std::size_t b, std::size_t e) const;
  /// Probability that a return at incidence angle `incidence_rad` (0 to pi/2) drops out.
  double dropout_probability(double incidence_rad) const;
};

/// Why a beam has or lacks a return.
enum class BeamStatus : std::uint8_t {
  NoReturn = 0,  ///< no surface within [min_range, max_range]: clear water up to max range
  Hit = 1,       ///< a return; endpoint = noisy hit
  Dropout = 2,   ///< a surface was there but the echo was lost (incidence law)
  TooClose = 3,  ///< the only surfaces were inside the blind zone
  Beyond = 4,    ///< the noisy range fell beyond max range
};

/// The sensor orientation R = Rz(yaw) · Ry(pitch) (sensor frame to world).
Eigen::Matrix3d sonar_rotation(double yaw_rad, double pitch_rad);

/// A survey: pings of one sonar from a sequence of poses. Per-beam arrays are ping-major
/// (row p·beams + b).
struct SonarScan {
  std::size_t pings = 0;
  std::size_t beams = 0;
  double max_range_m = 0.0;
  double min_range_m = 0.0;
  std::size_t rays = 0;          ///< rays cast in total (pings · beams · elevation rays)
  Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> poses;  ///< (pings, 5) x y z yaw pitch
  Points origins;                ///< (pings, 3) sensor positions
  /// (pings·beams, 3) measured endpoints: the noisy hit for Hit beams, else the point at max range
  /// along the beam's centre axis.
  Points endpoints;
  std::vector<std::uint8_t> hit;     ///< 1 for Hit beams
  std::vector<std::uint8_t> status;  ///< BeamStatus per beam
  /// (pings·beams, 3) noise-free nearest return in range (also for Dropout and Beyond beams: the
  /// sonar-visible surface); NaN rows where there was none (NoReturn, TooClose).
  Points true_points;
  std::vector<double> incidence_rad;  ///< incidence angle of the true return, NaN where none
};

/// Casts every ping of the survey. `poses` is (pings, 5): x, y, z, yaw, pitch (m, rad). The noise
/// and dropout draws of ping i come from a SplitMix64 stream keyed by (seed, i) alone, so the
/// result is bit-identical for any `threads` (0: all cores). `check`, when set, is called on the
/// calling thread every couple of pings; an exception it throws (a stop request, e.g. Ctrl-C seen
/// by the Python binding) ends the survey and propagates once every thread has joined.
SonarScan sonar_survey(const Scene& scene, const SonarModel& sonar,
                       const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor>>& poses,
                       std::uint64_t seed, std::size_t threads = 0, const std::function<void()>& check = {});

/// Poses (pings, 5) sampled along the polyline `path` (N, 3) every speed_mps / ping_rate_hz
/// metres of arc length, starting at the first vertex; the heading follows the path (a vertical
/// segment keeps the previous heading) and every pose has pitch `pitch_rad`. A path of one point
/// gives one pose with yaw 0.
Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor> survey_poses(const PointsRef& path, double speed_mps,
                                                                       double ping_rate_hz, double pitch_rad = 0.0);

}  // namespace riskplan::mapping
