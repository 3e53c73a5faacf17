#pragma once
/// @file
/// Refinement of a plan's actions into one trajectory on the occupancy map.
///
/// Collision model. The vehicle is a sphere of radius vehicle_radius_m + margin_m (the roadmap's
/// bounding sphere plus the required safety margin). Because a sphere is invariant under rotation,
/// paths are planned in R^3 (position only; the BlueROV2 Heavy is holonomic in the horizontal
/// plane, and its heading is set afterwards from the direction of travel), which keeps the
/// planners' sampling to three dimensions instead of SE(3)'s six. A position is free when
///   - FCL finds no contact between the sphere and fcl::OcTreed of the map (occupied voxels: log
///     odds at or above the tree's occupancy threshold), and
///   - under UnknownSpace::Obstacle, no voxel the map has never observed (OctoMap's search gives
///     no node, or the point is outside the tree's known box) touches the sphere: FCL treats
///     unknown cells as free, so this is checked separately, on a dense grid copied from the tree.
/// A straight motion is free when FCL finds no contact between the octree and the capsule the
/// sphere sweeps (pieces of at most 2 m) and, for unknown space, spheres inflated by half their
/// spacing (resolution / 8) along it touch no unknown voxel. The blended path of the trajectory is
/// checked again the same way (blend chords as capsules, inflated by their sagitta bound); a blend
/// that is not free has its radius halved (down to a stop at the corner, i.e. the checked polyline).
///
/// Clearance c(p): the distance from p to the nearest obstacle voxel face (occupied, and unknown
/// under UnknownSpace::Obstacle), from an exact Euclidean distance transform of the grid between
/// voxel centres, trilinearly interpolated and less half a voxel (the roadmap's definition),
/// capped at max_clearance_m.
///
/// Moves: the straight segment when it is free (try_straight_line), else an OMPL query (see
/// PlannerKind), then OMPL's shortcutting and vertex reduction; the result is validated again.
/// Determinism: OMPL's random numbers come from one process-wide seed generator, which every RNG
/// (samplers, planners, path simplifier) draws its seed from when it is made. Each query takes a
/// process-wide lock, reseeds that generator with a seed derived from (seed, plan id, action
/// index) and builds all its OMPL objects afresh, so the same query gives the same path whatever
/// ran before it. RRTConnect stops at its first solution; the optimizing planners stop after
/// max_iterations iterations. Only a query that hits time_limit_s is not reproducible (it is
/// reported as such in ActionReport::hit_time_limit).

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/types.hpp"
#include "riskplan/motion/timing.hpp"
#include "riskplan/motion/trajectory.hpp"

namespace riskplan::mapping {
class OccupancyMap;
}

namespace riskplan::motion {

/// The OMPL planner of move queries.
enum class PlannerKind : std::uint8_t { RRTConnect = 0, RRTstar = 1, InformedRRTstar = 2, BITstar = 3 };
/// "rrt_connect", "rrt_star", "informed_rrt_star", "bit_star".
const char* to_string(PlannerKind kind);
/// The inverse of to_string(PlannerKind); std::invalid_argument listing the names otherwise.
PlannerKind planner_kind(const std::string& name);

/// How never-observed voxels count for collisions (scenario `motion.unknown_space`).
enum class UnknownSpace : std::uint8_t { Obstacle = 0, Free = 1 };
const char* to_string(UnknownSpace u);

struct RefineOptions {
  double vehicle_radius_m = 0.4;   ///< radius of the sphere bounding the vehicle, > 0
  double margin_m = 0.1;           ///< safety margin added to the radius, >= 0
  UnknownSpace unknown_space = UnknownSpace::Obstacle;
  PlannerKind planner = PlannerKind::RRTConnect;
  double time_limit_s = 1.0;       ///< wall-clock budget of one move query, > 0
  /// Optimizing planners stop after this many iterations (RRT*, Informed RRT*: samples; BIT*: 20 x
  /// this many edges taken from its queue, which cost about a twentieth of a sample each), >= 1.
  std::size_t max_iterations = 2000;
  bool try_straight_line = true;   ///< take the straight segment when it is free (no OMPL query)
  bool simplify = true;            ///< OMPL shortcutting and vertex reduction of planned paths
  std::uint64_t seed = 1;          ///< seed of the planning queries
  /// A helix that is not free is pushed outwards in steps of half a voxel up to this much (m), >= 0
  /// (0: report it). The map's voxels make a structure look up to about a voxel diagonal fatter.
  double helix_max_expansion_m = 1.0;
  double max_clearance_m = 5.0;    ///< clearance is capped here (m), > 0
  /// Planning region; empty (the default) means the map's known box.
  mapping::Aabb bounds;
  TimingOptions timing;            ///< speed law and limits (free_clearance_m is set to radius + margin)
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  double collision_radius_m() const { return vehicle_radius_m + margin_m; }
};

/// A helical inspection (UUV Simulator's helical segment): `points` vertices at u = i / (points - 1) of
///   x = cx + r cos(2 pi n u + a0), y = cy + r sin(2 pi n u + a0), z = cz + u dz.
/// Most vertices a helix may have (each is checked against the map, and a vertex list of 10^8
/// would take gigabytes).
constexpr int kMaxHelixPoints = 1'000'000;

struct HelixSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m
  double radius_m = 4.0;        ///< > 0
  double turns = 4.0;           ///< n > 0
  double dz_m = -3.0;           ///< rise over the whole helix (m)
  int points = 50;              ///< 2 to kMaxHelixPoints
  double start_angle_rad = 0.0; ///< a0
  double speed_mps = 0.5;       ///< speed limit along the helix, > 0
  void validate() const;
  Eigen::Vector3d point(double u) const;
  /// The `points` vertices.
  Points vertices() const;
  /// Arc length of the exact helix, n sqrt((dz/n)^2 + (2 pi r)^2) (m).
  double length_m() const;
};

/// One action of a plan.
struct ActionSpec {
  enum class Kind : std::uint8_t { Move = 0, Helix = 1, Station = 2 };
  Kind kind = Kind::Move;
  std::string name;                 ///< the plan's action (e.g. "move-start-lg_tank")
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  ///< Move: start (the previous action's end)
  Eigen::Vector3d to = Eigen::Vector3d::Zero();    ///< Move: target; Station: the station
  double speed_mps = 0.0;           ///< Move: speed limit (0: none beyond the law); Station: unused
  HelixSpec helix;                  ///< Helix: the pattern; the action starts and ends at its first vertex
  double dwell_s = 0.0;             ///< Station: time held at the station (s), >= 0

  static ActionSpec move(std::string name, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double speed_mps = 0.0);
  static ActionSpec inspect_helix(std::string name, const HelixSpec& helix);
  static ActionSpec inspect_station(std::string name, const Eigen::Vector3d& position, double dwell_s);
  /// Where the vehicle is when the action starts / ends.
  Eigen::Vector3d start() const;
  Eigen::Vector3d end() const;
};
const char* to_string(ActionSpec::Kind kind);

/// What refining one action gave. For a helix, straight_length_m is the exact helix's length plus
/// the straight way back, and an enlarged helix is named in `method` ("helix r=2.5").
struct ActionReport {
  std::size_t index = 0;
  std::string name;
  ActionSpec::Kind kind = ActionSpec::Kind::Move;
  bool ok = false;
  std::string reason;              ///< why it failed (empty when ok)
  std::string method;              ///< "straight", the planner's name, "helix", "station"
  double planning_s = 0.0;         ///< time spent refining it (s)
  double path_length_m = 0.0;      ///< its polyline path (before blending)
  double straight_length_m = 0.0;  ///< the straight-line lower bound (start to end; a helix's exact length)
  std::size_t vertices = 0;        ///< path vertices
  bool hit_time_limit = false;     ///< the OMPL query stopped at time_limit_s (not reproducible)
  double helix_radius_m = 0.0;     ///< Helix: the radius flown (the nominal one unless enlarged)
  std::vector<Eigen::Vector3d> path;  ///< the polyline (before blending)
};

/// One refined plan.
struct PlanResult {
  std::string plan_id;
  bool ok = false;
  std::vector<ActionReport> actions;
  long failed_action = -1;         ///< index of the first action that could not be refined, or -1
  std::string reason;              ///< its reason ("" when ok)
  Trajectory trajectory;           ///< empty unless ok
  std::size_t blends_reduced = 0;  ///< corner blends whose radius had to shrink to stay free
  double refine_s = 0.0;           ///< wall time of the whole plan (s)
  double timing_s = 0.0;           ///< of which the time parameterization and its validation
};

/// Refines plans on one map. Building it copies the octree into the collision structures (FCL's
/// tree and a dense grid of the planning region with its distance transform); refine_plan() may
/// then be called many times (from one thread at a time).
class Refiner {
 public:
  /// Throws std::invalid_argument for bad options or an empty map.
  Refiner(const mapping::OccupancyMap& map, const RefineOptions& options);
  ~Refiner();
  Refiner(const Refiner&) = delete;
  Refiner& operator=(const Refiner&) = delete;
  Refiner(Refiner&&) noexcept;
  Refiner& operator=(Refiner&&) noexcept;

  const RefineOptions& options() const;
  double setup_s() const;          ///< time the constructor took (s)
  mapping::Aabb bounds() const;    ///< the planning region

  /// Whether the sphere at each point is free (see the file comment).
  std::vector<bool> is_free(const PointsRef& points) const;
  /// Whether the sphere moving straight from a to b stays free.
  bool segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// c(p) at each point (NaN outside the planning region).
  std::vector<double> clearance(const PointsRef& points) const;
  /// Why a position is not free ("" when it is): which obstacle (occupied / unknown / outside).
  std::string why_blocked(const Eigen::Vector3d& p) const;

  /// Refines every action in order; the first that fails stops the plan (reported with its index
  /// and reason, ok false); no exception for an unrefinable action. Throws std::invalid_argument
  /// for malformed actions (a move that does not start where the previous action ended, bad helix).
  PlanResult refine_plan(const std::string& plan_id, const std::vector<ActionSpec>& actions) const;

  struct Impl;  ///< the FCL and OMPL side (refiner.cpp); not part of the interface

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace riskplan::motion
