// The roadmap: its options and mission checks, lookups, and build_roadmap(), which runs the
// stages of roadmap_clearance.cpp (the clearance grid, critical waypoints) and roadmap_edges.cpp
// (edges with the collision model), then keeps what the start reaches. The JSON form is in
// roadmap_json.cpp; the model is documented in roadmap.hpp.
#include "riskplan/mapping/roadmap.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <set>
#include <string>
#include <utility>

#include "riskplan/mapping/occupancy_map.hpp"
#include "roadmap_field.hpp"
#include "text.hpp"

namespace riskplan::mapping {
namespace {

using detail::fmt;
using detail::fmt_point;
using detail::kProbeSigmas;
using detail::kSqrt3;
using detail::lower;
using detail::ppddl_name;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The waypoints the start reaches through the edges (by index).
std::vector<char> reachable(const Roadmap& rm) {
  std::vector<std::vector<std::size_t>> adj(rm.waypoints.size());
  for (const RoadmapEdge& e : rm.edges) {
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  std::vector<char> seen(rm.waypoints.size(), 0);
  std::queue<std::size_t> q;
  q.push(0);
  seen[0] = 1;
  while (!q.empty()) {
    const std::size_t v = q.front();
    q.pop();
    for (std::size_t w : adj[v])
      if (!seen[w]) {
        seen[w] = 1;
        q.push(w);
      }
  }
  return seen;
}

/// Throws RoadmapError for a goal or required target the start does not reach, warns of
/// optional targets, and drops every unreachable waypoint (optional targets, critical waypoints
/// in closed pockets), renumbering the edges.
void keep_reachable(Roadmap& rm) {
  const std::vector<char> seen = reachable(rm);
  for (std::size_t i = 0; i < rm.waypoints.size(); ++i) {
    if (seen[i]) continue;
    const RoadmapWaypoint& w = rm.waypoints[i];
    const std::size_t degree = rm.incident(i).size();
    const std::string why = " at " + fmt_point(w.position) + " cannot be reached from the start: no collision-free path (" +
                            std::to_string(degree) + " free edge" + (degree == 1 ? "" : "s") + " within " +
                            fmt(rm.options.max_edge_length_m) + " m, none leading to the start)";
    if (w.kind == WaypointKind::Goal) throw RoadmapError(w.name, "the goal" + why);
    if (w.kind == WaypointKind::Inspection && w.required) throw RoadmapError(w.name, "target '" + w.name + "'" + why);
    if (w.kind == WaypointKind::Inspection)
      rm.stats.warnings.push_back("optional target '" + w.name + "'" + why + "; dropped");
  }
  // Drop unreachable waypoints (optional targets, critical waypoints in closed pockets) and
  // renumber the edges.
  std::vector<long> remap(rm.waypoints.size(), -1);
  std::vector<RoadmapWaypoint> kept;
  for (std::size_t i = 0; i < rm.waypoints.size(); ++i)
    if (seen[i]) {
      remap[i] = static_cast<long>(kept.size());
      kept.push_back(rm.waypoints[i]);
    }
  std::vector<RoadmapEdge> kept_edges;
  for (RoadmapEdge e : rm.edges) {
    if (remap[e.a] < 0 || remap[e.b] < 0) continue;
    e.a = static_cast<std::size_t>(remap[e.a]);
    e.b = static_cast<std::size_t>(remap[e.b]);
    kept_edges.push_back(e);
  }
  rm.waypoints = std::move(kept);
  rm.edges = std::move(kept_edges);
}

}  // namespace

const char* to_string(WaypointKind kind) {
  switch (kind) {
    case WaypointKind::Start: return "start";
    case WaypointKind::Goal: return "goal";
    case WaypointKind::Inspection: return "inspection";
    case WaypointKind::Critical: return "critical";
  }
  return "critical";
}

const char* to_string(ActionKind kind) { return kind == ActionKind::Inspect ? "inspect" : "move"; }

const char* to_string(UnknownSpace policy) {
  switch (policy) {
    case UnknownSpace::Risk: return "risk";
    case UnknownSpace::Free: return "free";
    case UnknownSpace::Occupied: return "occupied";
  }
  return "risk";
}

RoadmapError::RoadmapError(std::string waypoint, const std::string& message)
    : std::runtime_error(message), waypoint_(std::move(waypoint)) {}

void MissionSpec::validate() const {
  if (!start.allFinite()) throw std::invalid_argument("mission.start: expected a finite position");
  if (!goal.allFinite()) throw std::invalid_argument("mission.goal: expected a finite position");
  std::set<std::string> seen = {"start", "goal"};
  auto check = [&](const std::string& what, const std::string& name, const Eigen::Vector3d& p) {
    if (!ppddl_name(name))
      throw std::invalid_argument(what + ": '" + name + "' is not a PPDDL name (a letter, then letters, digits, '_' or '-')");
    if (!seen.insert(lower(name)).second)
      throw std::invalid_argument(what + ": the name '" + name + "' is used twice (names are case-insensitive; 'start' and 'goal' are reserved)");
    if (!p.allFinite()) throw std::invalid_argument(what + " '" + name + "': expected a finite position");
  };
  for (std::size_t i = 0; i < targets.size(); ++i) {
    check("mission.targets[" + std::to_string(i) + "]", targets[i].name, targets[i].position);
    if (!(targets[i].duration_s >= 0.0) || !std::isfinite(targets[i].duration_s))
      throw std::invalid_argument("mission.targets[" + std::to_string(i) + "].duration_s: expected a finite number >= 0");
  }
  for (std::size_t i = 0; i < critical_waypoints.size(); ++i)
    check("mission.critical_waypoints[" + std::to_string(i) + "]", critical_waypoints[i].name, critical_waypoints[i].position);
}

void RoadmapOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("RoadmapOptions.") + name + ": expected a finite number > 0, got " + fmt(v));
  };
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("RoadmapOptions.") + name + ": expected a finite number >= 0, got " + fmt(v));
  };
  positive(vehicle_radius_m, "vehicle_radius_m");
  nonneg(margin_m, "margin_m");
  positive(critical_clearance_m, "critical_clearance_m");
  if (critical_clearance_m <= vehicle_radius_m + margin_m)
    throw std::invalid_argument("RoadmapOptions.critical_clearance_m: expected more than vehicle_radius_m + margin_m (" +
                                fmt(vehicle_radius_m + margin_m) + "), got " + fmt(critical_clearance_m));
  positive(max_edge_length_m, "max_edge_length_m");
  nonneg(nav_sigma_m, "nav_sigma_m");
  nonneg(nav_vertical_sigma_m, "nav_vertical_sigma_m");
  positive(nav_correlation_length_m, "nav_correlation_length_m");
  positive(unknown_hazard_length_m, "unknown_hazard_length_m");
  if (!(unknown_probability >= 0.0 && unknown_probability <= 1.0))
    throw std::invalid_argument("RoadmapOptions.unknown_probability: expected a number in [0, 1], got " + fmt(unknown_probability));
  positive(cruise_speed_mps, "cruise_speed_mps");
  positive(slow_speed_mps, "slow_speed_mps");
  if (slow_speed_mps > cruise_speed_mps)
    throw std::invalid_argument("RoadmapOptions.slow_speed_mps: expected at most cruise_speed_mps (" + fmt(cruise_speed_mps) + "), got " + fmt(slow_speed_mps));
  positive(critical_grid_m, "critical_grid_m");
  nonneg(critical_suppression_m, "critical_suppression_m");
  nonneg(sample_spacing_m, "sample_spacing_m");
}

int Roadmap::find(const std::string& name) const {
  const std::string key = lower(name);
  for (std::size_t i = 0; i < waypoints.size(); ++i)
    if (lower(waypoints[i].name) == key) return static_cast<int>(i);
  return -1;
}

int Roadmap::find_action(const std::string& name) const {
  const std::string key = lower(name);
  for (std::size_t i = 0; i < actions.size(); ++i)
    if (lower(actions[i].name) == key) return static_cast<int>(i);
  return -1;
}

std::size_t Roadmap::num_critical() const {
  return static_cast<std::size_t>(std::count_if(waypoints.begin(), waypoints.end(), [](const RoadmapWaypoint& w) { return w.kind == WaypointKind::Critical; }));
}
std::size_t Roadmap::num_automatic() const {
  return static_cast<std::size_t>(std::count_if(waypoints.begin(), waypoints.end(), [](const RoadmapWaypoint& w) { return w.automatic; }));
}
std::vector<std::size_t> Roadmap::incident(std::size_t i) const {
  std::vector<std::size_t> out;
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (edges[e].a == i || edges[e].b == i) out.push_back(e);
  return out;
}

// ----------------------------------------------------------------------------------------------
// build_roadmap
// ----------------------------------------------------------------------------------------------

Roadmap build_roadmap(const OccupancyMap& map, const MissionSpec& mission, const RoadmapOptions& options) {
  options.validate();
  mission.validate();
  Roadmap rm;
  rm.options = options;
  const double res = map.resolution();
  rm.stats.resolution_m = res;
  const RoadmapOptions& o = options;
  const double need = o.vehicle_radius_m + o.margin_m;

  // Fixed waypoints.
  auto add = [&](std::string name, WaypointKind kind, const Eigen::Vector3d& p) -> RoadmapWaypoint& {
    RoadmapWaypoint w;
    w.name = std::move(name);
    w.kind = kind;
    w.position = p;
    rm.waypoints.push_back(w);
    return rm.waypoints.back();
  };
  add("start", WaypointKind::Start, mission.start);
  add("goal", WaypointKind::Goal, mission.goal);
  for (const InspectionSpec& t : mission.targets) {
    RoadmapWaypoint& w = add(t.name, WaypointKind::Inspection, t.position);
    w.required = t.required;
    w.inspection_time_s = t.duration_s;
  }
  for (const NamedWaypoint& c : mission.critical_waypoints) add(c.name, WaypointKind::Critical, c.position);

  // The region: the fixed waypoints' bounding box, grown by what the passage search and the
  // probes look at, plus the distance-field range (obstacles outside the transform's box are not
  // seen by it).
  Aabb hull;
  for (const RoadmapWaypoint& w : rm.waypoints) hull.extend(w.position);
  const double sigma_max = std::max(o.nav_sigma_m, o.nav_vertical_sigma_m);
  const double max_d = std::max(o.critical_clearance_m, need + kProbeSigmas * kSqrt3 * sigma_max) + 2.0 * res;
  const double grow_h = (o.find_critical ? 3.0 * o.critical_clearance_m + o.critical_grid_m : 0.0) + kProbeSigmas * sigma_max + max_d + res;
  const double grow_v = o.critical_grid_m + kProbeSigmas * sigma_max + max_d + res;
  Aabb region = hull;
  region.min -= Eigen::Vector3d(grow_h, grow_h, grow_v);
  region.max += Eigen::Vector3d(grow_h, grow_h, grow_v);

  auto t0 = Clock::now();
  const detail::Field field(map, region, max_d, o.unknown_space == UnknownSpace::Occupied, o.unknown_space == UnknownSpace::Risk);
  rm.stats.clearance_s = seconds_since(t0);

  for (RoadmapWaypoint& w : rm.waypoints) {
    const double c = field.clearance(w.position);
    w.clearance_m = std::isnan(c) ? 0.0 : std::min(c, field.clearance_cap());
    if (!(c >= need)) {
      const std::string what = w.kind == WaypointKind::Inspection ? "target '" + w.name + "'" : "waypoint '" + w.name + "'";
      throw RoadmapError(w.name, what + " at " + fmt_point(w.position) + " is not free for the vehicle: clearance " +
                                     fmt(w.clearance_m) + " m < vehicle radius + margin " + fmt(need) + " m" +
                                     (o.unknown_space == UnknownSpace::Occupied ? " (unknown space counts as occupied)" : ""));
    }
  }

  // Critical waypoints in narrow passages.
  t0 = Clock::now();
  if (o.find_critical) detail::add_critical_waypoints(field, hull, o, rm);
  rm.stats.critical_s = seconds_since(t0);

  // Edges.
  t0 = Clock::now();
  detail::add_edges(field, o, rm);
  rm.stats.edges_s = seconds_since(t0);

  keep_reachable(rm);
  return rm;
}

}  // namespace riskplan::mapping
