#pragma once
/// @file
/// The occupancy map: an `octomap::OcTree` (sensor model settable, OctoMap 1.9.7's by default: hit
/// 0.7, miss 0.4, clamping 0.1192/0.971, occupied above 0.5) filled from sonar pings, optionally
/// limited to a mapped volume, saved as `.bt`
/// (free/occupied only) or `.ot` (full log-odds), both readable by OctoMap's own tools, with
/// occupancy, clearance (dynamicEDT3D) and export queries, and map quality against the true scene.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/types.hpp"

namespace octomap {
class OcTree;
}

namespace riskplan::mapping {

class Scene;
struct SonarScan;

/// Occupancy of a point's voxel.
enum class VoxelState : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };

/// Voxels exported from the map: one entry per leaf node (a pruned node is one larger voxel).
struct VoxelSet {
  Points centers;                    ///< (N, 3) m
  std::vector<double> probabilities; ///< occupancy probability
  std::vector<double> sizes;         ///< edge length (m): resolution · 2^(levels pruned)
};

/// Bounds and limits of a clearance (distance-to-obstacle) query.
struct ClearanceOptions {
  double max_distance_m = 5.0;  ///< distances are clamped here (m), > 0
  /// Region of the distance transform; empty (the default) means the map's known bounding box.
  /// Its memory is about 40 bytes per voxel of this box.
  Aabb bounds;
  bool unknown_as_occupied = false;  ///< treat unknown voxels as obstacles
};

/// Map quality against the true scene (see map_quality()).
struct MapQuality {
  double precision = 0.0;            ///< NaN without occupied voxels
  double recall = 0.0;               ///< NaN without visible surface
  std::size_t occupied_voxels = 0;   ///< full-resolution occupied voxels counted for precision
  std::size_t visible_voxels = 0;    ///< full-resolution voxels holding visible surface samples
};

/// OctoMap's sensor model: the occupancy probability a hit and a miss (a ray passing through)
/// update a voxel with, the clamping bounds of the stored probability, and the threshold above
/// which a voxel counts as occupied. Defaults are OctoMap's.
struct SensorModel {
  double prob_hit = 0.7;             ///< in (0.5, 1)
  double prob_miss = 0.4;            ///< in (0, 0.5)
  double clamp_min = 0.1192;         ///< in (0, 1), < occupancy_threshold
  double clamp_max = 0.971;          ///< in (0, 1), > occupancy_threshold
  double occupancy_threshold = 0.5;  ///< in (0, 1)
  /// Throws std::invalid_argument naming the field and the range it must lie in.
  void validate() const;
};

class OccupancyMap {
 public:
  /// An empty map with voxels of `resolution_m` (> 0) metres.
  explicit OccupancyMap(double resolution_m = 0.5);
  /// An empty map with the given sensor model (validated).
  OccupancyMap(double resolution_m, const SensorModel& sensor);
  ~OccupancyMap();
  OccupancyMap(const OccupancyMap& other);  ///< deep copy
  OccupancyMap& operator=(const OccupancyMap& other);
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;

  double resolution() const;

  /// The sensor model of later insertions and of occupancy queries. Files do not store it: a
  /// loaded map has OctoMap's defaults until this is called.
  void set_sensor_model(const SensorModel& sensor);
  SensorModel sensor_model() const;

  /// The mapped volume: after every insertion, voxels whose centre lies outside `bounds` are
  /// removed (they stay unknown), so rays that start or end outside the volume still update the
  /// part inside it exactly as OctoMap would. Empty bounds (the default) map everything; setting
  /// bounds also crops what the map already holds.
  void set_bounds(const Aabb& bounds);
  Aabb bounds() const;

  /// One scan with OctoMap's insertPointCloud(points, origin, max_range): voxels along each ray
  /// are updated free, endpoints occupied (occupied wins within the scan, each voxel updated
  /// once); a point farther than max_range_m (> 0) from the origin inserts free space up to
  /// max_range_m only.
  void insert_ping(const Eigen::Vector3d& origin, const PointsRef& points, double max_range_m);
  /// Every ping of a survey, each exactly as one insertPointCloud call. Hit beams insert their
  /// endpoint; NoReturn beams (clear water) insert free space up to the scan's max range.
  /// Dropout, TooClose and Beyond beams insert nothing unless `dropouts_as_free`, when they too
  /// count as clear water (what a sonar that cannot tell a lost echo from open water would do).
  /// With `threads` > 1 (0: all cores) the other threads trace the rays of the next pings while
  /// this one applies the updates in ping order: the map is identical for any thread count.
  /// `check`, when set, is called on the calling thread every few pings; an exception it throws
  /// (a stop request) ends the insertion once the other threads have joined, leaving the map with
  /// the pings inserted so far.
  void insert_scan(const SonarScan& scan, bool dropouts_as_free = false, std::size_t threads = 0,
                   const std::function<void()>& check = {});

  /// Writes `.bt` (maximum-likelihood free/occupied, pruned copy; the live tree is untouched) or
  /// `.ot` (full log-odds) by the extension. The file is written next to its destination and
  /// renamed over it, so an existing file survives a failed save. Throws MapFileError on I/O
  /// errors, std::invalid_argument for another extension.
  void save(const std::string& path) const;
  /// Reads a `.bt` or `.ot` file. Throws MapFileError when it cannot be opened or is not an
  /// OcTree, std::invalid_argument for another extension. What OctoMap's readers print on
  /// std::cerr meanwhile ("Reading octree type OcTree") is dropped.
  static OccupancyMap load(const std::string& path);

  /// Occupancy probability of each point's voxel; NaN where unknown (never observed or outside
  /// the octree's range).
  std::vector<double> probability(const PointsRef& points) const;
  std::vector<VoxelState> state(const PointsRef& points) const;
  /// Distance (m) from each point's voxel centre to the nearest occupied voxel centre, from a
  /// dynamicEDT3D distance transform over options.bounds, clamped at options.max_distance_m; NaN
  /// for points outside the bounds. The transform is cached until the map or the options change.
  std::vector<double> clearance(const PointsRef& points, const ClearanceOptions& options) const;

  VoxelSet occupied_voxels() const;
  VoxelSet free_voxels() const;
  /// Leaf counts (a pruned node counts once, as in occupied_voxels()).
  std::size_t num_occupied() const;
  std::size_t num_free() const;
  /// Bounds of the known space (empty for an empty map).
  Aabb known_bounds() const;

  /// The OcTree (e.g. for fcl::OcTreed). Shared, not copied; do not modify it behind the map's
  /// back while clearance caches are alive.
  std::shared_ptr<const octomap::OcTree> octree() const;

 private:
  void insert_pings(const SonarScan& scan, bool dropouts_as_free, std::size_t threads, const std::function<void()>& check,
                    double max_range);
  friend double octomap_insert_baseline_s(const SonarScan&, double, bool, OccupancyMap*);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Map quality against the true scene and the survey that built the map.
///
/// precision: every occupied leaf is expanded to its full-resolution voxels (a pruned node of
/// edge 2^k·res counts as 8^k voxels); the share whose centre lies within one resolution of a
/// true surface (Scene::distance <= resolution).
///
/// recall: the sonar-visible surface is sampled by the survey's noise-free returns
/// (SonarScan::true_points, all beams with a surface in range, dropped or not); the samples are
/// binned into full-resolution voxels, and recall is the share of those voxels that are occupied
/// or have an occupied voxel among their 26 neighbours. Binning makes it a surface-area measure
/// that does not favour surface seen by many pings.
MapQuality map_quality(const OccupancyMap& map, const Scene& scene, const SonarScan& scan, std::size_t threads = 0);

/// Benchmark baseline: inserts the survey into a fresh octomap::OcTree of `resolution_m` by
/// calling insertPointCloud directly on the same point clouds insert_scan() builds (prepared
/// before timing); returns the seconds spent in those calls.
/// With `result`, the tree built is returned in it (for tests).
double octomap_insert_baseline_s(const SonarScan& scan, double resolution_m, bool dropouts_as_free = false,
                                 OccupancyMap* result = nullptr);

}  // namespace riskplan::mapping
