#pragma once
// Internal to riskplan::mapping's roadmap: the clearance and occupancy grid (Field) that the
// critical-waypoint search (roadmap_clearance.cpp) and the edge checks with the collision model
// (roadmap_edges.cpp) query, and the stages build_roadmap() (roadmap.cpp) runs. The model is
// documented in roadmap.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/mapping/types.hpp"

namespace riskplan::mapping::detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt3 = 1.7320508075688772;
/// Probes stop at this many standard deviations: Phi(-6) ~ 1e-9.
constexpr double kProbeSigmas = 6.0;

// ----------------------------------------------------------------------------------------------
// The clearance and occupancy grid: dense copies of the map's distance transform and occupancy
// over the region the roadmap needs, aligned with the octree's voxel centres ((i + 1/2) res).
// The queries are inline: the edge checks and the passage search call them millions of times.
// ----------------------------------------------------------------------------------------------
class Field {
 public:
  /// `unknown_as_occupied`: the distance transform counts unknown voxels as obstacles.
  /// `cautious`: also keep a second transform that does (for the speed law under Risk).
  /// Throws std::invalid_argument when the region spans more than 2e8 voxels.
  Field(const OccupancyMap& map, const Aabb& region, double max_distance, bool unknown_as_occupied, bool cautious);

  /// Exact Euclidean distance transform of the obstacle cells (Felzenszwalb and Huttenlocher's
  /// lower envelope of parabolas, one pass per axis), in metres, clamped at max_d_.
  std::vector<float> distance_transform(const std::vector<std::uint8_t>& obstacle) const;

  double resolution() const { return res_; }
  double max_distance() const { return max_d_; }
  double clamp_min() const { return p_min_; }

  Eigen::Vector3d center(long i, long j, long k) const {
    return {(static_cast<double>(lo_[0] + i) + 0.5) * res_, (static_cast<double>(lo_[1] + j) + 0.5) * res_,
            (static_cast<double>(lo_[2] + k) + 0.5) * res_};
  }

  /// Cell indices of the voxel holding p; false outside the grid.
  bool cell(const Eigen::Vector3d& p, std::array<long, 3>& ijk) const {
    for (int a = 0; a < 3; ++a) {
      ijk[a] = static_cast<long>(std::floor(p[a] / res_)) - lo_[a];
      if (ijk[a] < 0 || ijk[a] >= n_[a]) return false;
    }
    return true;
  }
  bool inside(long i, long j, long k) const { return i >= 0 && j >= 0 && k >= 0 && i < n_[0] && j < n_[1] && k < n_[2]; }
  std::size_t index(long i, long j, long k) const {
    return static_cast<std::size_t>((k * n_[1] + j) * n_[0] + i);
  }

  /// Distance between voxel centres, trilinearly interpolated; NaN outside the grid.
  double distance(const Eigen::Vector3d& p) const { return interpolate(dist_, p); }
  /// Clearance to the nearest occupied or unknown voxel (the plain clearance without a cautious grid).
  double cautious_clearance(const Eigen::Vector3d& p) const {
    return (dist_cautious_.empty() ? distance(p) : interpolate(dist_cautious_, p)) - 0.5 * res_;
  }

  double interpolate(const std::vector<float>& grid, const Eigen::Vector3d& p) const {
    std::array<long, 3> i0;
    std::array<double, 3> f;
    for (int a = 0; a < 3; ++a) {
      const double g = p[a] / res_ - 0.5 - static_cast<double>(lo_[a]);
      const double fl = std::floor(g);
      i0[a] = static_cast<long>(fl);
      f[a] = g - fl;
      if (i0[a] < 0 || i0[a] + 1 >= n_[a]) return kNaN;
    }
    double acc = 0.0;
    for (int c = 0; c < 8; ++c) {
      const long i = i0[0] + (c & 1), j = i0[1] + ((c >> 1) & 1), k = i0[2] + ((c >> 2) & 1);
      const double w = ((c & 1) ? f[0] : 1.0 - f[0]) * (((c >> 1) & 1) ? f[1] : 1.0 - f[1]) * (((c >> 2) & 1) ? f[2] : 1.0 - f[2]);
      if (w == 0.0) continue;
      const float d = grid[index(i, j, k)];
      if (std::isnan(d)) return kNaN;
      acc += w * static_cast<double>(d);
    }
    return acc;
  }
  /// Clearance to the near face of the nearest occupied voxel (NaN outside the grid).
  double clearance(const Eigen::Vector3d& p) const { return distance(p) - 0.5 * res_; }
  /// The largest clearance the field can report.
  double clearance_cap() const { return max_d_ - 0.5 * res_; }

  /// Whether p's voxel was observed and is free.
  bool observed_free(const Eigen::Vector3d& p) const {
    std::array<long, 3> ijk;
    if (!cell(p, ijk)) return false;
    const float pr = prob_[index(ijk[0], ijk[1], ijk[2])];
    return !std::isnan(pr) && pr < p_threshold_;
  }

  /// Occupancy probability of cell (i, j, k): NaN for unknown.
  float probability(std::size_t idx) const { return prob_[idx]; }

  /// q(P) of roadmap.hpp with unknown-space risk u.
  double voxel_risk(float prob, double u) const {
    if (std::isnan(prob)) return u;
    const double p = prob;
    if (p <= 0.5) {
      const double span = 0.5 - p_min_;
      if (!(span > 0.0)) return 0.0;
      return u * std::clamp((p - p_min_) / span, 0.0, 1.0);
    }
    return std::clamp(u + (1.0 - u) * (2.0 * p - 1.0), 0.0, 1.0);
  }

  /// Calls f(index) for every voxel whose cube the ball (p, radius) touches.
  template <typename F>
  void for_ball_voxels(const Eigen::Vector3d& p, double radius, F&& f) const {
    std::array<long, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<long>(std::floor((p[a] - radius) / res_)) - lo_[a];
      hi[a] = static_cast<long>(std::floor((p[a] + radius) / res_)) - lo_[a];
    }
    const double r2 = radius * radius;
    for (long k = lo[2]; k <= hi[2]; ++k)
      for (long j = lo[1]; j <= hi[1]; ++j)
        for (long i = lo[0]; i <= hi[0]; ++i) {
          if (!inside(i, j, k)) continue;
          const Eigen::Vector3d c = center(i, j, k);
          double d2 = 0.0;
          for (int a = 0; a < 3; ++a) {
            const double e = std::max(0.0, std::abs(p[a] - c[a]) - 0.5 * res_);
            d2 += e * e;
          }
          if (d2 <= r2) f(index(i, j, k));
        }
  }

 private:
  double res_ = 0.5;
  double max_d_ = 0.0;
  std::array<long, 3> lo_{}, n_{};
  std::vector<float> dist_, prob_, dist_cautious_;
  double p_min_ = 0.1192, p_threshold_ = 0.5;
};

// ----------------------------------------------------------------------------------------------
// The stages of build_roadmap()
// ----------------------------------------------------------------------------------------------

/// Unknown-space risk u of the options' policy.
double unknown_risk(const RoadmapOptions& o);

/// Adds the critical waypoints of narrow passages around `hull` (the fixed waypoints' box) to
/// `rm` (see build_roadmap()), filling the search's figures in rm.stats.
void add_critical_waypoints(const Field& field, const Aabb& hull, const RoadmapOptions& o, Roadmap& rm);

/// Evaluates every pair of rm's waypoints within max_edge_length_m and adds the free ones to
/// rm.edges in pair order (rm.stats.pairs_tested, edges_blocked); `o.threads` threads.
void add_edges(const Field& field, const RoadmapOptions& o, Roadmap& rm);

}  // namespace riskplan::mapping::detail
