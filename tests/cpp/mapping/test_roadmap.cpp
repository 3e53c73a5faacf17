// The roadmap: the collision model against closed forms, waypoints and edges on a synthetic map
// (two boxes with a known gap), blocked and unreachable targets, the JSON round trip.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "helpers.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/mapping/roadmap.hpp"
#include "riskplan/mapping/scene.hpp"

using namespace riskplan::mapping;
using riskplan::mapping::testing::TempDir;

namespace {

double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// Closed form for a straight segment at constant clearance c: n = ceil(length / L) independent
/// segments, each failing with 2 Phi(-(c - r)/sigma) (two walls) or Phi (one wall), and a constant
/// voxel risk q met as a hazard of rate q / H per metre.
double closed_form(double length, double L, double c, double r, double sigma, bool two_sided, double q = 0.0,
                   double H = 100.0) {
  const double n = std::ceil(length / L - 1e-12);
  const double pi = (two_sided ? 2.0 : 1.0) * phi(-(c - r) / sigma);
  return 1.0 - std::pow(1.0 - pi, n) * std::exp(-q * length / H);
}

double profile(double length, double spacing, double c, bool two_sided, const RoadmapOptions& o, double q = 0.0) {
  const std::size_t n = static_cast<std::size_t>(std::llround(length / spacing)) + 1;
  return collision_probability(std::vector<double>(n, c), spacing, two_sided, std::vector<double>(n, q), o);
}

TEST(CollisionModel, ConstantClearanceMatchesClosedForm) {
  RoadmapOptions o;
  o.vehicle_radius_m = 0.4;
  o.nav_sigma_m = 0.25;
  o.nav_correlation_length_m = 6.0;
  for (double length : {2.0, 6.0, 10.0, 24.0, 30.5}) {
    for (double c : {0.6, 1.0, 1.25, 2.0}) {
      for (bool two : {true, false}) {
        const double got = profile(length, 0.25, c, two, o);
        const double want = closed_form(length, 6.0, c, 0.4, 0.25, two);
        EXPECT_NEAR(got, want, 1e-12 + 1e-9 * want) << "length " << length << " c " << c << " two-sided " << two;
      }
    }
  }
  // The brief's numbers: a 2.5 m passage (c = 1.25 m) for a 0.4 m vehicle and sigma 0.25 m.
  EXPECT_NEAR(profile(6.0, 0.25, 1.25, true, o), 2.0 * phi(-0.85 / 0.25), 1e-12);
  EXPECT_NEAR(normal_cdf(-0.85 / 0.25), phi(-3.4), 1e-15);
}

TEST(CollisionModel, MonotoneInClearanceAndSigma) {
  RoadmapOptions o;
  double last = 2.0;
  for (double c = 0.45; c < 3.0; c += 0.05) {
    const double p = profile(10.0, 0.25, c, true, o);
    if (last > 1e-13) EXPECT_LT(p, last) << "c " << c;  // strictly, until it underflows
    else EXPECT_LE(p, last) << "c " << c;
    last = p;
  }
  last = -1.0;
  for (double sigma = 0.05; sigma < 1.0; sigma += 0.05) {
    o.nav_sigma_m = sigma;
    const double p = profile(10.0, 0.25, 1.0, true, o);
    EXPECT_GT(p, last) << "sigma " << sigma;
    last = p;
  }
  // Zero navigation error: no risk while the clearance exceeds the radius.
  o.nav_sigma_m = 0.0;
  EXPECT_EQ(profile(10.0, 0.25, 0.5, true, o), 0.0);
  // A longer edge at the same clearance never has a smaller probability.
  o.nav_sigma_m = 0.25;
  EXPECT_GE(profile(20.0, 0.25, 1.0, true, o), profile(10.0, 0.25, 1.0, true, o));
}

TEST(CollisionModel, UnknownSpaceRaisesIt) {
  RoadmapOptions o;
  const double base = profile(12.0, 0.25, 1.2, true, o, 0.0);
  const double with = profile(12.0, 0.25, 1.2, true, o, 0.3);
  EXPECT_GT(with, base);
  EXPECT_NEAR(with, closed_form(12.0, 6.0, 1.2, 0.4, 0.25, true, 0.3), 1e-12);
  // Monotone in the voxel risk and in the hazard length.
  EXPECT_GT(profile(12.0, 0.25, 1.2, true, o, 0.6), with);
  o.unknown_hazard_length_m = 50.0;
  EXPECT_NEAR(profile(12.0, 0.25, 1.2, true, o, 0.3), closed_form(12.0, 6.0, 1.2, 0.4, 0.25, true, 0.3, 50.0), 1e-12);
  EXPECT_GT(profile(12.0, 0.25, 1.2, true, o, 0.3), with);
  // One doubtful sample counts for the two intervals next to it: 2 * 0.25 m at q = 0.5.
  o.unknown_hazard_length_m = 100.0;
  std::vector<double> c(49, 5.0), q(49, 0.0);
  q[10] = 0.5;
  EXPECT_NEAR(collision_probability(c, 0.25, true, q, o), -std::expm1(-0.5 * 0.5 / 100.0), 1e-15);
}

TEST(CollisionModel, OptionsAreValidated) {
  RoadmapOptions o;
  o.nav_sigma_m = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = RoadmapOptions{};
  o.critical_clearance_m = 0.3;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("critical_clearance_m"), std::string::npos);
  }
}

// ----------------------------------------------------------------------------------------------
// A synthetic map: two boxes 2 m apart (a passage along x at y = 0) and optional extra walls,
// mapped by an omnidirectional range sensor at a grid of origins (ray casting on the true scene).
// ----------------------------------------------------------------------------------------------

Points fibonacci_sphere(std::size_t n) {
  Points d(static_cast<Eigen::Index>(n), 3);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    const double r = std::sqrt(1.0 - z * z);
    const double a = golden * static_cast<double>(i);
    d.row(static_cast<Eigen::Index>(i)) << r * std::cos(a), r * std::sin(a), z;
  }
  return d;
}

OccupancyMap survey(const Scene& scene, const std::vector<Eigen::Vector3d>& origins, double resolution = 0.25,
                    std::size_t rays = 4000, double range = 14.0) {
  OccupancyMap map(resolution);
  const Points dirs = fibonacci_sphere(rays);
  for (const Eigen::Vector3d& o : origins) {
    if (scene.distance(o) < 0.3) continue;
    Points orig(dirs.rows(), 3);
    orig.rowwise() = o.transpose();
    const RaycastResult r = scene.raycast_batch(orig, dirs, range, 1);
    Points ends(dirs.rows(), 3);
    for (Eigen::Index i = 0; i < dirs.rows(); ++i) {
      const double t = std::isfinite(r.distance[static_cast<std::size_t>(i)]) ? r.distance[static_cast<std::size_t>(i)] : range * 1.5;
      ends.row(i) = o.transpose() + t * dirs.row(i);
    }
    map.insert_ping(o, ends, range);
  }
  return map;
}

Scene two_boxes() {
  Scene s;
  // y in [-4, -1] and [1, 4]: a 2 m gap along x for x in [-2, 2], z in [-3, 3].
  s.add_box({0, -2.5, 0}, {2, 1.5, 3}, 0.0, "box_a");
  s.add_box({0, 2.5, 0}, {2, 1.5, 3}, 0.0, "box_b");
  return s;
}

std::vector<Eigen::Vector3d> origin_grid(double half = 10.0, double step = 2.0) {
  std::vector<Eigen::Vector3d> out;
  for (double x = -half; x <= half + 1e-9; x += step)
    for (double y = -half; y <= half + 1e-9; y += step)
      for (double z : {-1.0, 1.0}) {
        const bool in_a_box = std::abs(x) < 2.3 && std::abs(y) > 0.7 && std::abs(y) < 4.3;
        if (!in_a_box) out.emplace_back(x, y, z);  // a sensor inside a solid would see its inside
      }
  return out;
}

MissionSpec gap_mission() {
  MissionSpec m;
  m.start = {-8, 0, 0};
  m.goal = {8, 0, 0};
  m.targets.push_back(InspectionSpec{"north", {0, 8, 0}, true, 30.0});
  m.targets.push_back(InspectionSpec{"south", {0, -8, 0}, false, 10.0});
  return m;
}

RoadmapOptions gap_options() {
  RoadmapOptions o;
  o.unknown_space = UnknownSpace::Free;
  o.critical_clearance_m = 2.0;
  o.max_edge_length_m = 30.0;
  return o;
}

class GapMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(two_boxes());
    map_ = new OccupancyMap(survey(*scene_, origin_grid(10.0, 2.5), 0.5, 2000, 14.0));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete scene_;
  }
  static Scene* scene_;
  static OccupancyMap* map_;
};
Scene* GapMap::scene_ = nullptr;
OccupancyMap* GapMap::map_ = nullptr;

const RoadmapEdge* find_edge(const Roadmap& rm, const std::string& a, const std::string& b) {
  const int ia = rm.find(a), ib = rm.find(b);
  for (const RoadmapEdge& e : rm.edges)
    if ((static_cast<int>(e.a) == ia && static_cast<int>(e.b) == ib) || (static_cast<int>(e.a) == ib && static_cast<int>(e.b) == ia)) return &e;
  return nullptr;
}

TEST_F(GapMap, CriticalWaypointInTheGapAndNoEdgeThroughAWall) {
  const Roadmap rm = build_roadmap(*map_, gap_mission(), gap_options());
  ASSERT_EQ(rm.find("start"), 0);
  ASSERT_GE(rm.find("goal"), 0);
  // At least one automatic critical waypoint, all of them inside the gap, on its medial plane.
  ASSERT_GE(rm.num_automatic(), 1u);
  for (const RoadmapWaypoint& w : rm.waypoints) {
    if (!w.automatic) continue;
    EXPECT_EQ(w.kind, WaypointKind::Critical);
    EXPECT_LE(std::abs(w.position.y()), 0.5) << w.name;
    EXPECT_LE(std::abs(w.position.x()), 2.5) << w.name;
    // Clearance: 1 m to each box, measured to the near face of the surface voxels (on a 0.5 m
    // map the face y = -1 falls in the voxel [-1, -0.5): up to one voxel less).
    EXPECT_GE(w.clearance_m, 0.45) << w.name;
    EXPECT_LE(w.clearance_m, 1.1) << w.name;
    EXPECT_EQ(w.name.rfind("passage_", 0), 0u);
  }
  // The edge from north to south would cross both boxes: absent. Start-goal runs through the gap.
  EXPECT_EQ(find_edge(rm, "north", "south"), nullptr);
  const RoadmapEdge* through = find_edge(rm, "start", "goal");
  ASSERT_NE(through, nullptr);
  EXPECT_NEAR(through->length_m, 16.0, 1e-9);
  EXPECT_GE(through->min_clearance_m, 0.45);
  EXPECT_LE(through->min_clearance_m, 1.1);
  EXPECT_GT(through->collision_probability, 0.0);
  // Around the boxes (start - north, in open water) is safer per metre than through the gap.
  const RoadmapEdge* open = find_edge(rm, "start", "north");
  ASSERT_NE(open, nullptr);
  EXPECT_LT(open->collision_probability, 1e-3);
  EXPECT_LT(open->collision_probability, 0.1 * through->collision_probability);
  EXPECT_GT(open->min_clearance_m, through->min_clearance_m);
  // Slower near the boxes: the gap edge takes longer than its length at cruise speed.
  EXPECT_GT(through->travel_time_s, through->length_m / rm.options.cruise_speed_mps + 1.0);
  EXPECT_LT(through->travel_time_s, through->length_m / rm.options.slow_speed_mps);
  EXPECT_LT(open->travel_time_s / open->length_m, through->travel_time_s / through->length_m);
  EXPECT_GE(open->travel_time_s, open->length_m / rm.options.cruise_speed_mps - 1e-9);
  // The passage model: two walls at ~1 m for r = 0.4, sigma = 0.25, in ceil(16/6) = 3 segments, of
  // which the gap (4 m long) touches at most two.
  const double c = through->min_clearance_m;
  const double per = 2.0 * phi(-(c - 0.4) / 0.25);
  EXPECT_GE(through->collision_probability, per * 0.5);
  EXPECT_LE(through->collision_probability, 1.0 - std::pow(1.0 - per * 1.05, 3.0));
  // Every edge is free at every sample and within the length limit.
  for (const RoadmapEdge& e : rm.edges) {
    EXPECT_GE(e.min_clearance_m, rm.options.vehicle_radius_m);
    EXPECT_LE(e.length_m, rm.options.max_edge_length_m);
    EXPECT_GE(e.collision_probability, e.nav_probability - 1e-15);
    EXPECT_GE(e.collision_probability, e.map_probability - 1e-15);
  }
}

TEST(Roadmap, UnknownSpaceAsRiskFreeOrObstacle) {
  // A map of the west only: origins at x <= -6 with a 3 m sensor range know x < -3 at most.
  const Scene scene = two_boxes();
  OccupancyMap partial(0.25);
  const Points dirs = fibonacci_sphere(3000);
  for (const Eigen::Vector3d& o : origin_grid()) {
    if (o.x() > -6.0) continue;
    Points orig(dirs.rows(), 3);
    orig.rowwise() = o.transpose();
    const RaycastResult r = scene.raycast_batch(orig, dirs, 50.0, 1);
    Points ends(dirs.rows(), 3);
    for (Eigen::Index i = 0; i < dirs.rows(); ++i) {
      const double d = r.distance[static_cast<std::size_t>(i)];
      ends.row(i) = o.transpose() + (std::isfinite(d) ? d : 50.0) * dirs.row(i);
    }
    partial.insert_ping(o, ends, 3.0);
  }
  MissionSpec m;
  m.start = {-8, 0, 0};
  m.goal = {-6, -6, 0};
  m.targets.push_back(InspectionSpec{"far", {-7, 6, 0}, true, 1.0});
  m.critical_waypoints.push_back(NamedWaypoint{"east", {-1.5, 7, 0}});  // beyond the known space
  RoadmapOptions free_o;
  free_o.unknown_space = UnknownSpace::Free;
  free_o.find_critical = false;
  RoadmapOptions risk_o = free_o;
  risk_o.unknown_space = UnknownSpace::Risk;
  risk_o.unknown_probability = 0.5;
  const Roadmap f = build_roadmap(partial, m, free_o);
  const Roadmap r = build_roadmap(partial, m, risk_o);
  // Inside the known space both policies agree.
  const RoadmapEdge* kf = find_edge(f, "start", "goal");
  const RoadmapEdge* kr = find_edge(r, "start", "goal");
  ASSERT_NE(kf, nullptr);
  ASSERT_NE(kr, nullptr);
  EXPECT_EQ(kr->unknown_voxels, 0u);
  EXPECT_EQ(kf->collision_probability, kr->collision_probability);
  // Into the unknown: risk under Risk, none under Free.
  const RoadmapEdge* ef = find_edge(f, "start", "east");
  const RoadmapEdge* er = find_edge(r, "start", "east");
  ASSERT_NE(ef, nullptr);
  ASSERT_NE(er, nullptr);
  EXPECT_GT(er->unknown_voxels, 0u);
  EXPECT_EQ(ef->map_probability, 0.0);
  // Part of the edge runs through unknown space at q = 0.5: 0 < p_map <= 1 - exp(-0.5 L / H).
  EXPECT_GT(er->map_probability, 0.0);
  EXPECT_LE(er->map_probability, -std::expm1(-0.5 * er->length_m / risk_o.unknown_hazard_length_m) + 1e-12);
  EXPECT_GT(er->collision_probability, ef->collision_probability);
  risk_o.unknown_probability = 0.2;
  const Roadmap r2 = build_roadmap(partial, m, risk_o);  // kept: er2 points into it
  const RoadmapEdge* er2 = find_edge(r2, "start", "east");
  ASSERT_NE(er2, nullptr);
  EXPECT_LT(er2->collision_probability, er->collision_probability);
  // Unknown space as obstacles: the east waypoint itself is not free.
  RoadmapOptions occ_o = free_o;
  occ_o.unknown_space = UnknownSpace::Occupied;
  try {
    build_roadmap(partial, m, occ_o);
    FAIL() << "expected a RoadmapError";
  } catch (const RoadmapError& e) {
    EXPECT_EQ(e.waypoint(), "east");
    EXPECT_NE(std::string(e.what()).find("unknown space counts as occupied"), std::string::npos) << e.what();
  }
}

TEST(Roadmap, BlockedTargetIsNamed) {
  // A target inside a closed cage of walls: free where it is, but no edge leaves the cage.
  Scene s = two_boxes();
  const Eigen::Vector3d c(0, 12, 0);
  const double h = 1.5, t = 0.25;
  s.add_box(c + Eigen::Vector3d(h, 0, 0), {t, h + t, h + t}, 0.0, "cage");
  s.add_box(c - Eigen::Vector3d(h, 0, 0), {t, h + t, h + t}, 0.0, "cage");
  s.add_box(c + Eigen::Vector3d(0, h, 0), {h + t, t, h + t}, 0.0, "cage");
  s.add_box(c - Eigen::Vector3d(0, h, 0), {h + t, t, h + t}, 0.0, "cage");
  s.add_box(c + Eigen::Vector3d(0, 0, h), {h + t, h + t, t}, 0.0, "cage");
  s.add_box(c - Eigen::Vector3d(0, 0, h), {h + t, h + t, t}, 0.0, "cage");
  std::vector<Eigen::Vector3d> origins = origin_grid(12.0, 4.0);
  origins.push_back(c);  // the inside is observed too
  const OccupancyMap map = survey(s, origins, 0.5, 3000, 16.0);
  MissionSpec m = gap_mission();
  m.targets.push_back(InspectionSpec{"caged", c, true, 5.0});
  RoadmapOptions o = gap_options();
  o.find_critical = false;
  try {
    build_roadmap(map, m, o);
    FAIL() << "expected a RoadmapError";
  } catch (const RoadmapError& e) {
    EXPECT_EQ(e.waypoint(), "caged");
    const std::string what = e.what();
    EXPECT_NE(what.find("target 'caged'"), std::string::npos) << what;
    EXPECT_NE(what.find("no collision-free path"), std::string::npos) << what;
  }
  // Optional, it is dropped with a warning instead.
  m.targets.back().required = false;
  const Roadmap rm = build_roadmap(map, m, o);
  EXPECT_EQ(rm.find("caged"), -1);
  ASSERT_EQ(rm.stats.warnings.size(), 1u);
  EXPECT_NE(rm.stats.warnings[0].find("caged"), std::string::npos);
}

TEST_F(GapMap, WaypointInsideAStructureIsNamed) {
  MissionSpec m = gap_mission();
  // 0.2 m from box_b's face: the vehicle (r = 0.4 m) does not fit. (A point deep inside a
  // structure is unknown space, which only UnknownSpace::Occupied makes an obstacle.)
  m.critical_waypoints.push_back(NamedWaypoint{"inside", {0, 1.2, 0}});
  try {
    build_roadmap(*map_, m, gap_options());
    FAIL() << "expected a RoadmapError";
  } catch (const RoadmapError& e) {
    EXPECT_EQ(e.waypoint(), "inside");
    EXPECT_NE(std::string(e.what()).find("not free for the vehicle"), std::string::npos);
  }
}

TEST(Roadmap, MissionNamesAreChecked) {
  OccupancyMap map(0.5);
  MissionSpec m;
  m.targets.push_back(InspectionSpec{"Start", {1, 0, 0}, true, 0.0});
  EXPECT_THROW(build_roadmap(map, m), std::invalid_argument);
  m.targets[0].name = "1bad";
  EXPECT_THROW(build_roadmap(map, m), std::invalid_argument);
  m.targets[0].name = "ok";
  m.critical_waypoints.push_back(NamedWaypoint{"OK", {2, 0, 0}});
  EXPECT_THROW(build_roadmap(map, m), std::invalid_argument);
}

TEST_F(GapMap, DeterministicAcrossThreadCounts) {
  RoadmapOptions o = gap_options();
  o.threads = 1;
  const Roadmap one = build_roadmap(*map_, gap_mission(), o);
  o.threads = 2;
  const Roadmap two = build_roadmap(*map_, gap_mission(), o);
  ASSERT_EQ(one.waypoints.size(), two.waypoints.size());
  ASSERT_EQ(one.edges.size(), two.edges.size());
  for (std::size_t i = 0; i < one.waypoints.size(); ++i) EXPECT_EQ(one.waypoints[i].position, two.waypoints[i].position);
  for (std::size_t i = 0; i < one.edges.size(); ++i) {
    EXPECT_EQ(one.edges[i].a, two.edges[i].a);
    EXPECT_EQ(one.edges[i].b, two.edges[i].b);
    EXPECT_EQ(one.edges[i].collision_probability, two.edges[i].collision_probability);
    EXPECT_EQ(one.edges[i].travel_time_s, two.edges[i].travel_time_s);
  }
}

TEST_F(GapMap, JsonRoundTrip) {
  const Roadmap rm = build_roadmap(*map_, gap_mission(), gap_options());
  TempDir dir;
  const std::string path = dir.file("roadmap.json");
  rm.save(path);
  const Roadmap back = Roadmap::load(path);
  ASSERT_EQ(back.waypoints.size(), rm.waypoints.size());
  ASSERT_EQ(back.edges.size(), rm.edges.size());
  for (std::size_t i = 0; i < rm.waypoints.size(); ++i) {
    EXPECT_EQ(back.waypoints[i].name, rm.waypoints[i].name);
    EXPECT_EQ(back.waypoints[i].kind, rm.waypoints[i].kind);
    EXPECT_EQ(back.waypoints[i].position, rm.waypoints[i].position);
    EXPECT_EQ(back.waypoints[i].clearance_m, rm.waypoints[i].clearance_m);
    EXPECT_EQ(back.waypoints[i].automatic, rm.waypoints[i].automatic);
    EXPECT_EQ(back.waypoints[i].required, rm.waypoints[i].required);
    EXPECT_EQ(back.waypoints[i].inspection_time_s, rm.waypoints[i].inspection_time_s);
  }
  for (std::size_t i = 0; i < rm.edges.size(); ++i) {
    EXPECT_EQ(back.edges[i].a, rm.edges[i].a);
    EXPECT_EQ(back.edges[i].b, rm.edges[i].b);
    EXPECT_EQ(back.edges[i].length_m, rm.edges[i].length_m);
    EXPECT_EQ(back.edges[i].min_clearance_m, rm.edges[i].min_clearance_m);
    EXPECT_EQ(back.edges[i].travel_time_s, rm.edges[i].travel_time_s);
    EXPECT_EQ(back.edges[i].collision_probability, rm.edges[i].collision_probability);
    EXPECT_EQ(back.edges[i].nav_probability, rm.edges[i].nav_probability);
    EXPECT_EQ(back.edges[i].map_probability, rm.edges[i].map_probability);
    EXPECT_EQ(back.edges[i].samples, rm.edges[i].samples);
    EXPECT_EQ(back.edges[i].unknown_voxels, rm.edges[i].unknown_voxels);
  }
  EXPECT_EQ(back.options.unknown_space, rm.options.unknown_space);
  EXPECT_EQ(back.to_json(), rm.to_json());
  // Bad files name what is wrong.
  riskplan::mapping::testing::write_text(dir.file("bad.json"), "{\"format\": \"riskplan.roadmap\", \"version\": 1, \"resolution_m\": 0.5, \"waypoints\": [], \"edges\": []");
  try {
    Roadmap::load(dir.file("bad.json"));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  std::string text = rm.to_json();
  text.replace(text.find("\"kind\": \"goal\""), 14, "\"kind\": \"nope\"");
  EXPECT_THROW(Roadmap::from_json(text), std::invalid_argument);
  EXPECT_THROW(Roadmap::load(dir.file("missing.json")), std::runtime_error);
}

}  // namespace

namespace riskplan::mapping {
namespace {

TEST_F(GapMap, ClearancesAgreeWithDynamicEdt3d) {
  // The roadmap's dense distance field (its own exact transform) against OccupancyMap::clearance
  // (dynamicEDT3D), trilinearly interpolated between voxel centres the same way.
  const Roadmap rm = build_roadmap(*map_, gap_mission(), gap_options());
  ClearanceOptions co;
  co.max_distance_m = 10.0;
  const double res = map_->resolution();
  std::size_t compared = 0;
  for (const RoadmapWaypoint& w : rm.waypoints) {
    if (!(w.clearance_m < 1.9)) continue;  // below any cap of the roadmap's field
    Points corners(8, 3);
    std::array<double, 3> f;
    std::array<double, 3> base;
    for (int a = 0; a < 3; ++a) {
      const double g = w.position[a] / res - 0.5;
      base[a] = std::floor(g);
      f[a] = g - base[a];
    }
    for (int c = 0; c < 8; ++c)
      for (int a = 0; a < 3; ++a) corners(c, a) = (base[a] + ((c >> a) & 1) + 0.5) * res;
    const std::vector<double> d = map_->clearance(corners, co);
    double acc = 0.0;
    for (int c = 0; c < 8; ++c) {
      double wgt = 1.0;
      for (int a = 0; a < 3; ++a) wgt *= ((c >> a) & 1) ? f[a] : 1.0 - f[a];
      acc += wgt * d[static_cast<std::size_t>(c)];
    }
    EXPECT_NEAR(w.clearance_m, acc - 0.5 * res, 1e-4) << w.name;
    ++compared;
  }
  EXPECT_GE(compared, 2u);
}

}  // namespace
}  // namespace riskplan::mapping
