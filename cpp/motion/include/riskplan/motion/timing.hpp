#pragma once
/// @file
/// Time parameterization of a path made of straight segments (UUV Simulator's LIPB idea, done with
/// a speed profile): every interior corner is replaced by a quintic Bezier blend tangent to both
/// segments with zero curvature at its ends (so position, velocity and curvature are continuous),
/// starting and ending at distance d = min(corner radius, half of each adjacent segment) from the
/// corner. Along the blended path the speed is limited by
///   - the per-vertex speed limit of the segment's action,
///   - the clearance law: v(c) = slow + (cruise - slow) * clamp((c - r - margin) / (critical - r - margin), 0, 1)
///     with c the clearance at the point (the roadmap's law, roadmap.hpp),
///   - the curvature: v <= sqrt(a_max / kappa) (lateral acceleration within the acceleration limit),
///   - max_speed_mps,
/// and a forward and a backward pass make the tangential acceleration at most max_accel_mps2 (the
/// vehicle starts and ends each run at rest). Between profile points the acceleration is constant.
///
/// A path is a list of runs; the vehicle stops at the end of each run and may hold there
/// (`hold_s`, e.g. a station inspection) before the next run.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <cstddef>

#include <Eigen/Geometry>

#include "riskplan/motion/trajectory.hpp"

namespace riskplan::motion {

/// The speed law and the limits of a speed profile.
struct TimingOptions {
  double max_speed_mps = 0.7;        ///< absolute limit, > 0
  double cruise_speed_mps = 0.6;     ///< clearance law: speed in open water, (0, max_speed]
  double slow_speed_mps = 0.2;       ///< clearance law: speed at the free-space limit, (0, cruise]
  double critical_clearance_m = 3.0; ///< clearance law: cruise from here on, > free_clearance_m
  double free_clearance_m = 0.5;     ///< clearance law: the free-space limit (vehicle radius + margin), >= 0
  double max_accel_mps2 = 0.3;       ///< tangential and lateral acceleration limit, > 0
  double corner_radius_m = 10.0;     ///< LIPB blend radius r (UUV Simulator: 10 m), >= 0 (0: stop at corners)
  double sample_rate_hz = 10.0;      ///< trajectory sample rate, > 0
  double profile_spacing_m = 0.05;   ///< spacing of the speed-profile points along the path, > 0
  /// Limit on the trajectory's samples (duration x sample_rate_hz) and on its speed-profile
  /// points (length / profile_spacing_m), checked before they are made, >= 1: a helix of a
  /// million turns or a rate of 1e9 Hz is refused with a message instead of exhausting memory.
  std::size_t max_samples = 10'000'000;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// v(c) of the clearance law (m/s).
  double clearance_speed(double clearance_m) const;
};

/// One run of a path: vertices, and for each segment i (vertices i -> i+1) its action and speed limit.
struct PathRun {
  std::vector<Eigen::Vector3d> vertices;   ///< >= 1 (a single vertex is a hold in place)
  std::vector<std::int32_t> segment_action;  ///< vertices.size() - 1 entries
  std::vector<double> segment_speed_mps;   ///< vertices.size() - 1 entries, > 0
  /// Blend radius per interior vertex (vertices.size() - 2 entries, or empty for the default
  /// corner_radius_m); 0 makes the vehicle stop at that corner.
  std::vector<double> corner_radius_m;
  double hold_s = 0.0;                     ///< time held at rest at the run's end, >= 0
  std::int32_t hold_action = -1;           ///< action of the hold samples (default: last segment's)
};

/// The geometry of a blended run, for validation: dense points along the path (spacing at most
/// `spacing_m`), with their arc length and action.
struct BlendedPath {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> tangents;   ///< unit
  std::vector<double> s;                   ///< arc length from the run's start (m)
  std::vector<double> curvature;           ///< 1/m
  std::vector<std::int32_t> action;
  std::vector<double> speed_limit;         ///< the segment's limit (before clearance and curvature)
  /// For each interior vertex of the run, the range [first, last] of `points` on its blend (empty
  /// when the corner has no blend).
  std::vector<std::pair<std::size_t, std::size_t>> blend_range;
};

/// The blended geometry of one run (see the file comment); throws std::invalid_argument for a
/// malformed run (sizes, non-finite points, non-positive speeds).
BlendedPath blend_run(const PathRun& run, const TimingOptions& options);

/// Clearance (m) at each point, for the clearance law; called once per run with its profile points.
using ClearanceFn = std::function<std::vector<double>(const Points&)>;

/// The timed trajectory of the runs, in order (each run starts where the previous ended).
/// `clearance` may be empty (no clearance limit). Throws std::invalid_argument for bad options or
/// runs.
Trajectory time_parameterize(const std::vector<PathRun>& runs, const TimingOptions& options, const ClearanceFn& clearance,
                             const std::string& plan_id = "");

}  // namespace riskplan::motion
