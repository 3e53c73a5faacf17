#pragma once
/// @file
/// The roadmap: the waypoints a mission plan moves between (start, goal, one inspection waypoint
/// per target, critical waypoints in narrow passages) and the straight edges between them that the
/// occupancy map shows collision free for the vehicle, each with its length, minimum clearance,
/// travel time and collision probability. It is what model generation (model_gen.hpp) turns into
/// a PPDDL planning problem, and it is saved and loaded as JSON.
///
/// Clearance. c(p) is the distance from p to the near face of the nearest occupied voxel:
/// dynamicEDT3D's distance between voxel centres (OccupancyMap::clearance), interpolated
/// trilinearly between the centres around p, minus half a voxel. A point is free for the vehicle
/// when c(p) >= vehicle_radius_m + margin_m.
///
/// Collision model. Along an edge, sample points s_i are spaced at most half a voxel apart. At each,
/// the cross-track navigation error e is taken as one-dimensional normal along each of the two axes
/// perpendicular to the edge (horizontal: sigma = nav_sigma_m; the other: sigma combines
/// nav_sigma_m and nav_vertical_sigma_m by its components). Along axis u the vehicle collides when
/// it is displaced past the first free-space boundary on either side, at e+ (towards +u) and e-
/// (towards -u), where e± is the smallest |t| with c(s_i + t u) < vehicle_radius_m (found by
/// sphere tracing in the distance field, up to 6 sigma). So
///   p_nav,i = sum over the two axes of  Phi(-e+/sigma) + Phi(-e-/sigma),
/// which for a passage between two parallel walls at clearance c is 2 Phi(-(c - r)/sigma) per
/// horizontal axis and next to a single wall Phi(-(c - r)/sigma). The navigation error is
/// correlated over nav_correlation_length_m: the edge is cut into segments of that length from
/// its first waypoint, the worst sample of a segment counts for it, and segments are independent:
///   p_nav = 1 - prod_k (1 - max_{i in k} p_nav,i).
/// The map adds the risk of the voxels the vehicle's ball of radius r sweeps (every voxel whose
/// cube the ball touches). A voxel never observed counts with q = u, u = unknown_probability
/// (UnknownSpace::Risk; 0 for Free; Occupied makes unknown voxels obstacles in the clearance and
/// u = 1); an observed voxel of occupancy probability P counts with
///   q(P) = u (P - P_min) / (1/2 - P_min) for P <= 1/2,  q(P) = u + (1 - u)(2P - 1) for P > 1/2,
/// (P_min the map's lower clamping bound): no risk where the map is as sure as it can be that the
/// voxel is free, the unknown-space risk where it has no evidence (P = 1/2, OctoMap's prior),
/// certainty where it is sure the voxel is occupied. Doubtful space is a hazard met along the way:
/// with q(s) the largest q the ball touches at arc length s, hidden obstacles are met at rate
/// q(s) / unknown_hazard_length_m per metre, so
///   p_map = 1 - exp(-(1 / unknown_hazard_length_m) * integral of q(s) ds).
/// (Counting each doubtful voxel as an independent obstacle instead would make any path through a
/// few metres of unsurveyed water, such as the shadow of a structure, almost certainly fatal:
/// obstacles are far larger than a voxel, and the voxels of one shadow are not independent.)
/// The two terms are independent: p = 1 - (1 - p_nav)(1 - p_map).
///
/// Travel time (the speed law). The vehicle slows near structures and in water the map does not
/// know: at clearance c' its nominal speed is
///   v(c') = slow + (cruise - slow) * clamp((c' - r - margin) / (critical - r - margin), 0, 1),
/// slow_speed_mps at the free-space limit, cruise_speed_mps from critical_clearance_m on, where c'
/// is the clearance to the nearest occupied voxel, or under UnknownSpace::Risk to the nearest
/// occupied or unknown voxel (so the vehicle proceeds at slow speed through unsurveyed water and
/// its shadows, where the walls it cannot see may be); the travel time is the sum over the sample
/// intervals of their length over v at their midpoint.
///
/// The action table. A roadmap saved with its PPDDL model (model_gen.hpp) carries the model's
/// ground actions by name (Roadmap::actions): each a move along an edge or an inspection at a
/// target's waypoint, so that a plan's action names resolve to geometry without parsing them
/// (waypoint names may contain '-', and repeated action names get a "-2" suffix).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/types.hpp"

namespace riskplan::mapping {

class OccupancyMap;

/// How voxels the map has never observed count (scenario `map.unknown_space`).
enum class UnknownSpace : std::uint8_t {
  Risk = 0,      ///< free for the collision check, occupied with `unknown_probability` in the risk
  Free = 1,      ///< free, no risk
  Occupied = 2,  ///< obstacles (the clearance counts them)
};

/// Role of a roadmap waypoint.
enum class WaypointKind : std::uint8_t { Start = 0, Goal = 1, Inspection = 2, Critical = 3 };

/// "start", "goal", "inspection", "critical".
const char* to_string(WaypointKind kind);
const char* to_string(UnknownSpace policy);

/// An inspection the mission may do: its waypoint is where the pattern starts (a helix's entry
/// point, a station's position).
struct InspectionSpec {
  std::string name;            ///< target and waypoint name (PPDDL object name)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, world frame
  bool required = true;        ///< the mission's goal needs it
  double duration_s = 0.0;     ///< time the inspection takes from and back to its waypoint (s), >= 0
};

/// A waypoint named by the user (a known critical spot).
struct NamedWaypoint {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m
};

/// The fixed waypoints of a mission.
struct MissionSpec {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();   ///< m
  std::vector<InspectionSpec> targets;
  std::vector<NamedWaypoint> critical_waypoints;
  /// Throws std::invalid_argument: names must be PPDDL names (a letter, then letters, digits,
  /// '_' or '-'), unique case-insensitively, not "start"/"goal"; positions finite; durations >= 0.
  void validate() const;
};

/// How the roadmap is built. Lengths in m, speeds in m/s.
struct RoadmapOptions {
  double vehicle_radius_m = 0.4;       ///< radius of the sphere bounding the vehicle, > 0
  double margin_m = 0.0;               ///< clearance required beyond the radius, >= 0
  double critical_clearance_m = 3.0;   ///< passages narrower than this (clearance) are critical, > radius + margin
  double max_edge_length_m = 40.0;     ///< longest edge, > 0
  double nav_sigma_m = 0.25;           ///< horizontal navigation error per axis, >= 0
  double nav_vertical_sigma_m = 0.05;  ///< vertical navigation error, >= 0
  double nav_correlation_length_m = 6.0;  ///< distance over which the error stays correlated, > 0
  UnknownSpace unknown_space = UnknownSpace::Risk;
  double unknown_probability = 0.5;    ///< occupancy probability of unknown voxels under Risk, [0, 1]
  /// Distance through doubtful space of risk q = 1 over which one hidden obstacle is met on
  /// average (the map term's length scale), > 0.
  double unknown_hazard_length_m = 100.0;
  double cruise_speed_mps = 0.6;       ///< nominal speed in open water, > 0
  double slow_speed_mps = 0.2;         ///< nominal speed at the free-space limit, (0, cruise]
  /// Find critical waypoints in narrow passages automatically (see build_roadmap()).
  bool find_critical = true;
  double critical_grid_m = 1.0;        ///< spacing of the candidate grid, > 0
  /// Non-maximum suppression radius between critical waypoints and from the fixed waypoints;
  /// 0 means critical_clearance_m.
  double critical_suppression_m = 0.0;
  std::size_t max_critical = 0;        ///< most automatic critical waypoints kept (0: no limit)
  /// Sample spacing along edges; 0 means half the map resolution (larger values are capped there).
  double sample_spacing_m = 0.0;
  std::size_t threads = 0;             ///< threads for the edge checks (0: all cores); results do not depend on it
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct RoadmapWaypoint {
  std::string name;
  WaypointKind kind = WaypointKind::Critical;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m
  double clearance_m = 0.0;     ///< c at the position (capped at the distance-field range)
  bool automatic = false;       ///< a critical waypoint found in the map (not named by the user)
  bool required = false;        ///< Inspection: the goal needs it
  double inspection_time_s = 0.0;  ///< Inspection: its duration
};

/// An undirected straight edge between waypoints `a` < `b` (indices into Roadmap::waypoints).
/// Length, clearance and time are the same both ways; the collision probability is computed from
/// `a` towards `b` (its segments start at `a`).
struct RoadmapEdge {
  std::size_t a = 0, b = 0;
  double length_m = 0.0;
  double min_clearance_m = 0.0;        ///< smallest c over the samples (capped at the field's range)
  double travel_time_s = 0.0;          ///< by the speed law
  double collision_probability = 0.0;  ///< the combined model
  double nav_probability = 0.0;        ///< the navigation term alone
  double map_probability = 0.0;        ///< the map (occupancy) term alone
  std::size_t samples = 0;             ///< sample points checked
  std::size_t unknown_voxels = 0;      ///< never-observed voxels the vehicle sweeps
};

/// What a ground action of the generated model does.
enum class ActionKind : std::uint8_t { Move = 0, Inspect = 1 };
/// "move", "inspect".
const char* to_string(ActionKind kind);

/// One ground action of the PPDDL model generated from the roadmap.
struct RoadmapAction {
  std::string name;              ///< the PPDDL action name, as the model's domain writes it
  ActionKind kind = ActionKind::Move;
  std::size_t edge = 0;          ///< Move: index into Roadmap::edges
  std::size_t from = 0, to = 0;  ///< Move: waypoint indices, the edge's endpoints in the direction of travel
  std::size_t waypoint = 0;      ///< Inspect: the target's waypoint (of kind Inspection)
};

/// Figures of a roadmap build.
struct RoadmapStats {
  double resolution_m = 0.0;
  std::size_t candidates = 0;          ///< grid points tested for critical waypoints
  std::size_t passage_points = 0;      ///< of those, in narrow passages (before suppression)
  std::size_t pairs_tested = 0;        ///< waypoint pairs within max_edge_length
  std::size_t edges_blocked = 0;       ///< pairs whose segment is not free
  double clearance_s = 0.0;            ///< distance field and occupancy grid
  double critical_s = 0.0;             ///< critical waypoint search
  double edges_s = 0.0;                ///< edge checks and probabilities
  std::vector<std::string> warnings;   ///< e.g. optional targets dropped as unreachable
};

/// An unreachable or blocked waypoint. what() names it; waypoint() is its name.
class RoadmapError : public std::runtime_error {
 public:
  RoadmapError(std::string waypoint, const std::string& message);
  const std::string& waypoint() const { return waypoint_; }

 private:
  std::string waypoint_;
};

class Roadmap {
 public:
  std::vector<RoadmapWaypoint> waypoints;
  std::vector<RoadmapEdge> edges;
  /// The ground actions of the model generated from this roadmap (GeneratedModel::action_table());
  /// empty for a roadmap that has no model yet.
  std::vector<RoadmapAction> actions;
  RoadmapOptions options;  ///< the options it was built with
  RoadmapStats stats;

  /// Index of the waypoint named `name` (case-insensitive), or -1.
  int find(const std::string& name) const;
  /// Index into `actions` of the action named `name` (case-insensitive, as PPDDL names are), or -1.
  int find_action(const std::string& name) const;
  std::size_t num_critical() const;
  std::size_t num_automatic() const;
  /// Edges incident to waypoint `i` (indices into `edges`).
  std::vector<std::size_t> incident(std::size_t i) const;

  /// The JSON form, docs/formats.md (format "riskplan.roadmap", version 1): the options,
  /// waypoints, edges (waypoints by index), the action table and the build's figures. Numbers
  /// keep every bit (from_json(to_json()) gives back the same values). Throws
  /// std::invalid_argument for a roadmap that is not consistent (an edge or action naming a
  /// waypoint or edge that does not exist, a non-finite number).
  std::string to_json() const;
  /// Reads to_json() output; `file` names the source in messages. Throws ArtifactError
  /// (errors.hpp, a std::invalid_argument) naming the file, the key path and what is wrong.
  static Roadmap from_json(const std::string& text, const std::string& file = "roadmap JSON");
  /// Writes to_json() atomically (write_file_atomically); throws FileError on I/O errors.
  void save(const std::string& path) const;
  /// Throws FileError when the file cannot be read, ArtifactError when it is not a roadmap.
  static Roadmap load(const std::string& path);
};

/// Builds the roadmap of `mission` on `map`.
///
/// Waypoints: start, goal, one per target (at InspectionSpec::position), the named critical
/// waypoints, and — with options.find_critical — critical waypoints in narrow passages: grid
/// points (spacing critical_grid_m) in the mission's depth band (the z range of the fixed
/// waypoints) over their horizontal bounding box grown by critical_clearance_m, whose clearance c
/// satisfies radius + margin < c < critical_clearance_m, whose voxel the map has observed free
/// (unless UnknownSpace::Free: a point in unknown space may lie inside a structure whose walls the
/// survey missed), and which lie between two obstacles: c is
/// a local maximum along one of the horizontal lines through the point (x, y or a diagonal; it
/// falls on both sides, so obstacles bound the point from both sides — the medial axis of the
/// free space). Of these, the widest (largest c) are kept greedily, each suppressing the others
/// within critical_suppression_m, and none within that radius of a fixed waypoint; they are named
/// passage_1, passage_2, ... by decreasing clearance.
///
/// Edges: every pair within max_edge_length_m whose straight segment is free at every sample.
///
/// Throws RoadmapError naming the waypoint when a fixed waypoint is not free for the vehicle, or
/// when the goal or a required target cannot be reached from the start through the edges (an
/// optional target that cannot be reached is dropped with a warning in stats). Throws
/// std::invalid_argument for bad options or mission.
/// Complexity: O(pairs · length / spacing) for the edges plus the distance field over the region.
Roadmap build_roadmap(const OccupancyMap& map, const MissionSpec& mission, const RoadmapOptions& options = {});

/// Standard normal CDF Phi(x).
double normal_cdf(double x);

/// The collision probability of the model above for clearance profiles given directly (for tests
/// and for callers with their own geometry). `clearance_m[i]` is c at sample i, samples
/// `spacing_m` apart from the edge's start; `lateral` selects the geometry of each sample: with
/// `two_sided` true both sides of the horizontal cross-track axis are at distance c (a passage),
/// else one side (a wall); the vertical axis is taken as open. `unknown_q[i]` is the largest voxel
/// risk q the ball touches at sample i (0 for none). Returns p.
double collision_probability(const std::vector<double>& clearance_m, double spacing_m, bool two_sided,
                             const std::vector<double>& unknown_q, const RoadmapOptions& options);

}  // namespace riskplan::mapping
