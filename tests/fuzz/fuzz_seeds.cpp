// Writes the seed corpora of the fuzz targets whose formats have no shipped files: small
// occupancy maps (.bt and .ot), a roadmap.json with its model's action table and a trajectory,
// each made and saved by the library itself so the seeds follow the current formats.
// Usage: fuzz_seeds <folder>; writes <folder>/map/, <folder>/roadmap/, <folder>/trajectory/.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include "riskplan/mapping/model_gen.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/motion/trajectory.hpp"

namespace {

using namespace riskplan;
using Eigen::Vector3d;

/// A wall of hits in front of a sensor at the origin, and free space up to it.
mapping::OccupancyMap wall_map(double resolution, int rows, double distance) {
  mapping::OccupancyMap map(resolution);
  mapping::Points points(rows * rows, 3);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < rows; ++j) points.row(i * rows + j) << distance, 0.5 * (i - rows / 2), 0.5 * (j - rows / 2);
  map.insert_ping(Vector3d(0.1, 0.1, 0.1), points, 2.0 * distance);
  return map;
}

mapping::RoadmapWaypoint waypoint(const char* name, mapping::WaypointKind kind, double x, double y) {
  mapping::RoadmapWaypoint w;
  w.name = name;
  w.kind = kind;
  w.position = {x, y, -12.5};
  w.clearance_m = 2.0 + 0.125 * x;
  w.required = kind == mapping::WaypointKind::Inspection;
  w.inspection_time_s = w.required ? 90.0 : 0.0;
  return w;
}

mapping::RoadmapEdge edge(std::size_t a, std::size_t b, double p) {
  mapping::RoadmapEdge e;
  e.a = a;
  e.b = b;
  e.length_m = 10.0 + static_cast<double>(a + b);
  e.min_clearance_m = 1.25;
  e.travel_time_s = e.length_m / 0.6;
  e.collision_probability = p;
  e.nav_probability = p / 2;
  e.map_probability = p / 2;
  e.samples = 21;
  e.unknown_voxels = b;
  return e;
}

mapping::Roadmap roadmap() {
  using mapping::WaypointKind;
  mapping::Roadmap rm;
  rm.waypoints = {waypoint("start", WaypointKind::Start, 0, 0), waypoint("goal", WaypointKind::Goal, 30, 0),
                  waypoint("t1", WaypointKind::Inspection, 10, 5), waypoint("c-1", WaypointKind::Critical, 20, -5)};
  rm.waypoints[3].automatic = true;
  rm.edges = {edge(0, 2, 0.0), edge(2, 3, 0.01), edge(1, 3, 1e-6), edge(0, 3, 0.25)};
  rm.stats.resolution_m = 0.5;
  rm.stats.candidates = 100;
  rm.stats.warnings = {"optional target 'x' cannot be reached; dropped"};
  rm.actions = mapping::generate_model(rm).action_table();
  return rm;
}

motion::Trajectory trajectory() {
  motion::Trajectory tr;
  tr.plan_id = "P1";
  tr.sample_rate_hz = 10.0;
  tr.t = {0.0, 0.1, 0.2, 0.25};
  tr.position = mapping::Points(4, 3);
  tr.position << 0.0, 0.0, -10.0, 0.05, 0.0, -10.0, 0.1, 0.01, -10.0, 0.125, 0.02, -10.0;
  tr.velocity = mapping::Points(4, 3);
  tr.velocity << 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.5, 0.1, 0.0, 0.5, 0.2, 0.0;
  tr.heading = {0.0, 0.0, std::atan2(0.1, 0.5), std::atan2(0.2, 0.5)};
  tr.action = {0, 0, 1, 1};
  tr.action_names = {"move-start-t1", "inspect-t1"};
  tr.length_m = 0.13;
  tr.duration_s = 0.25;
  tr.min_clearance_m = 1.5;
  return tr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds <folder>\n";
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  for (const char* sub : {"map", "roadmap", "trajectory"}) std::filesystem::create_directories(dir / sub);
  const mapping::OccupancyMap small = wall_map(0.5, 3, 2.0), larger = wall_map(0.25, 8, 3.5);
  small.save((dir / "map" / "small.bt").string());
  small.save((dir / "map" / "small.ot").string());
  larger.save((dir / "map" / "larger.bt").string());
  larger.save((dir / "map" / "larger.ot").string());
  roadmap().save((dir / "roadmap" / "roadmap.json").string());
  mapping::Roadmap no_model = roadmap();
  no_model.actions.clear();
  no_model.save((dir / "roadmap" / "no-model.json").string());
  motion::Trajectory tr = trajectory();
  tr.save((dir / "trajectory" / "P1.json").string());
  tr.min_clearance_m = std::nan("");
  tr.save((dir / "trajectory" / "unknown-clearance.json").string());
  return 0;
}
