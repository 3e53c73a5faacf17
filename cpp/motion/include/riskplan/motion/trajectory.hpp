#pragma once
/// @file
/// A refined plan: the vehicle's nominal motion sampled at a fixed rate, with the plan action each
/// sample belongs to, saved and loaded as JSON (DESIGN §4).

#include <cstdint>
#include <string>
#include <vector>

#include "riskplan/mapping/types.hpp"

namespace riskplan::motion {

using mapping::Points;
using mapping::PointsRef;

/// Samples at times t[i] = i / sample_rate_hz (and one last sample at the end time, so the
/// trajectory ends exactly where and when the plan does). All arrays have the same length.
struct Trajectory {
  std::string plan_id;                 ///< the candidate plan (e.g. "P1")
  double sample_rate_hz = 10.0;        ///< rate of the samples (Hz)
  std::vector<double> t;               ///< s, from 0, strictly increasing
  Points position;                     ///< (N, 3) m, world frame, z up
  Points velocity;                     ///< (N, 3) m/s
  std::vector<double> heading;         ///< rad, yaw of the horizontal velocity (held while it is ~0)
  std::vector<std::int32_t> action;    ///< index into the plan's actions
  std::vector<std::string> action_names;  ///< the plan's actions (index = `action` values)
  double length_m = 0.0;               ///< low-level path length (arc length of the blended path)
  double duration_s = 0.0;             ///< nominal duration (last t)
  double min_clearance_m = 0.0;        ///< smallest clearance along the path (see RefineOptions)

  std::size_t size() const { return t.size(); }
  /// Throws std::invalid_argument naming the array whose length differs, a non-increasing t or a
  /// non-finite value.
  void validate() const;

  /// The JSON form, docs/formats.md (format "riskplan.trajectory", version 1: "plan_id",
  /// "sample_rate_hz", "length_m", "duration_s", "min_clearance_m" (null when unknown), "actions"
  /// (the names), and per sample "t", "position", "velocity", "heading", "action"). Numbers keep
  /// every bit, so from_json(to_json()) gives back the same values. Throws std::invalid_argument
  /// as validate() does.
  std::string to_json() const;
  /// Reads to_json() output; `file` names the source in messages. Throws mapping::ArtifactError
  /// (a std::invalid_argument) naming the file, the key path and what is wrong.
  static Trajectory from_json(const std::string& text, const std::string& file = "trajectory JSON");
  /// Writes to_json() atomically (mapping::write_file_atomically); mapping::FileError on I/O errors.
  void save(const std::string& path) const;
  /// mapping::FileError when the file cannot be read, mapping::ArtifactError when it is not a
  /// trajectory (messages start with the path).
  static Trajectory load(const std::string& path);
};

}  // namespace riskplan::motion
