#include <gtest/gtest.h>

#include <limits>

#include <cmath>

#include <octomap/OcTree.h>

#include "helpers.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/motion/refiner.hpp"

namespace riskplan::motion {
namespace {

using test::Cell;

// 20 x 10 x 6 m of observed water with a 1 m thick wall across x = 10 that has a 2 x 2 m hole at
// y in [6, 8], z in [2, 4]; a 1 m cube of never-observed water at (5, 5, 3) in front of it; and a
// closed box (walls of one voxel) around (15, 8, 1.5).
Cell wall_world(const Eigen::Vector3d& c) {
  if (c.x() > 9.5 && c.x() < 10.5) {
    const bool hole = c.y() > 6 && c.y() < 8 && c.z() > 2 && c.z() < 4;
    return hole ? Cell::Free : Cell::Occupied;
  }
  if ((c - Eigen::Vector3d(5, 5, 3)).cwiseAbs().maxCoeff() < 0.5) return Cell::Unknown;
  const Eigen::Vector3d d = (c - Eigen::Vector3d(15, 8, 1.5)).cwiseAbs();
  if (d.maxCoeff() < 1.5) return d.maxCoeff() > 1.0 ? Cell::Occupied : Cell::Free;
  return Cell::Free;
}

const mapping::OccupancyMap& wall_map() {
  static const mapping::OccupancyMap m = test::make_map({0, 0, 0}, {20, 10, 6}, 0.5, wall_world, "wall");
  return m;
}

RefineOptions options(PlannerKind k = PlannerKind::RRTConnect) {
  RefineOptions o;
  o.vehicle_radius_m = 0.4;
  o.margin_m = 0.1;
  o.planner = k;
  // The iteration cap ends the optimizing planners (deterministically); the time budget is only a
  // backstop, generous enough for the sanitizer build, where a run takes several seconds.
  o.time_limit_s = 60.0;
  o.max_iterations = 1500;
  o.seed = 7;
  return o;
}

void expect_collision_free(const Refiner& r, const Trajectory& tr) {
  const auto tree = wall_map().octree();
  EXPECT_EQ(test::first_collision(*tree, tr, r.options().collision_radius_m(), r.options().unknown_space == UnknownSpace::Obstacle), "");
}

TEST(Refiner, ChecksAgreeWithOctoMapSearch) {
  Refiner r(wall_map(), options());
  const auto tree = wall_map().octree();
  // A lattice of points, finer than the voxels: the FCL + grid check against the independent one.
  int disagreements = 0, blocked = 0, n = 0;
  for (double x = 0.7; x < 19.3; x += 0.23)
    for (double y = 0.7; y < 9.3; y += 0.37)
      for (double z = 0.7; z < 5.3; z += 0.41) {
        Points p(1, 3);
        p << x, y, z;
        const bool free = r.is_free(p)[0];
        const bool hit = test::sphere_hits(*tree, {x, y, z}, 0.5, true);
        disagreements += free == hit;
        blocked += hit;
        ++n;
      }
  EXPECT_EQ(disagreements, 0) << "of " << n << " points";
  EXPECT_GT(blocked, n / 10);
}

TEST(Refiner, StraightMoveWhenFree) {
  Refiner r(wall_map(), options());
  const auto res = r.refine_plan("P", {ActionSpec::move("m", {2, 2, 3}, {8, 2, 3})});
  ASSERT_TRUE(res.ok) << res.reason;
  EXPECT_EQ(res.actions[0].method, "straight");
  EXPECT_NEAR(res.trajectory.length_m, 6.0, 1e-9);
  expect_collision_free(r, res.trajectory);
}

class PlannerTest : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(PlannerTest, ThroughTheHoleCollisionFreeAndDeterministic) {
  Refiner r(wall_map(), options(GetParam()));
  const std::vector<ActionSpec> plan{ActionSpec::move("cross", {3, 2, 3}, {17, 2, 3})};
  const auto a = r.refine_plan("P1", plan);
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_EQ(a.actions[0].method, to_string(GetParam()));
  EXPECT_FALSE(a.actions[0].hit_time_limit);
  expect_collision_free(r, a.trajectory);
  // The path goes through the hole.
  bool through = false;
  for (Eigen::Index i = 0; i < a.trajectory.position.rows(); ++i) {
    const auto p = a.trajectory.position.row(i);
    through |= std::abs(p(0) - 10) < 0.5 && p(1) > 6 && p(1) < 8;
  }
  EXPECT_TRUE(through);
  EXPECT_GT(a.actions[0].path_length_m, 14.0);
  // Another query in between must not change the result.
  (void)r.refine_plan("other", {ActionSpec::move("m", {3, 8, 3}, {17, 3, 2})});
  const auto b = r.refine_plan("P1", plan);
  ASSERT_TRUE(b.ok);
  EXPECT_FALSE(b.actions[0].hit_time_limit);
  ASSERT_EQ(a.actions[0].path.size(), b.actions[0].path.size());
  for (std::size_t i = 0; i < a.actions[0].path.size(); ++i) EXPECT_EQ(a.actions[0].path[i], b.actions[0].path[i]);
  EXPECT_EQ(a.trajectory.position, b.trajectory.position);
  // And a fresh refiner (same seed) gives the same again.
  Refiner r2(wall_map(), options(GetParam()));
  const auto c = r2.refine_plan("P1", plan);
  ASSERT_TRUE(c.ok);
  EXPECT_EQ(a.trajectory.position, c.trajectory.position);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerTest,
                         ::testing::Values(PlannerKind::RRTConnect, PlannerKind::RRTstar, PlannerKind::InformedRRTstar, PlannerKind::BITstar),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Refiner, SeedChangesThePath) {
  auto o = options();
  const std::vector<ActionSpec> plan{ActionSpec::move("cross", {3, 2, 3}, {17, 2, 3})};
  Refiner r1(wall_map(), o);
  o.seed = 8;
  Refiner r2(wall_map(), o);
  const auto a = r1.refine_plan("P1", plan), b = r2.refine_plan("P1", plan);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_NE(a.actions[0].path, b.actions[0].path);
}

TEST(Refiner, UnknownSpaceAsTheOptionsSay) {
  // The straight line through the unknown cube: blocked under Obstacle, taken under Free.
  const std::vector<ActionSpec> plan{ActionSpec::move("m", {2, 5, 3}, {8, 5, 3})};
  Refiner ob(wall_map(), options());
  const auto a = ob.refine_plan("P", plan);
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_NE(a.actions[0].method, "straight");
  expect_collision_free(ob, a.trajectory);
  auto o = options();
  o.unknown_space = UnknownSpace::Free;
  Refiner fr(wall_map(), o);
  const auto b = fr.refine_plan("P", plan);
  ASSERT_TRUE(b.ok) << b.reason;
  EXPECT_EQ(b.actions[0].method, "straight");
  EXPECT_NE(test::first_collision(*wall_map().octree(), b.trajectory, 0.5, true), "");  // it does cross unknown space
}

TEST(Refiner, TargetInsideAnObstacleIsReported) {
  Refiner r(wall_map(), options());
  const auto res = r.refine_plan("P", {ActionSpec::move("a", {2, 2, 3}, {5, 2, 3}), ActionSpec::move("into-wall", {5, 2, 3}, {10, 2, 3}),
                                       ActionSpec::move("after", {10, 2, 3}, {12, 2, 3})});
  EXPECT_FALSE(res.ok);
  EXPECT_EQ(res.failed_action, 1);
  ASSERT_EQ(res.actions.size(), 2u);
  EXPECT_TRUE(res.actions[0].ok);
  EXPECT_NE(res.reason.find("into-wall"), std::string::npos) << res.reason;
  EXPECT_NE(res.reason.find("occupied voxel"), std::string::npos) << res.reason;
  // The refiner still works for the next plan.
  EXPECT_TRUE(r.refine_plan("Q", {ActionSpec::move("a", {2, 2, 3}, {5, 2, 3})}).ok);
}

TEST(Refiner, ANegativeClearanceIsNeverOk) {
  // Inner nodes whose log-odds are NaN are "uncertain" to FCL, which skips what lies below them,
  // while the distance field reads the occupied leaves: the straight move into the wall passes
  // the collision checks with a negative clearance, and must be refused (not reported ok).
  mapping::OccupancyMap corrupt = wall_map();
  auto& tree = const_cast<octomap::OcTree&>(*corrupt.octree());
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it)
    if (tree.nodeHasChildren(&*it)) it->setLogOdds(std::numeric_limits<float>::quiet_NaN());
  RefineOptions o = options();
  o.unknown_space = UnknownSpace::Free;
  Refiner r(corrupt, o);
  ASSERT_EQ(r.why_blocked({10, 2, 3}), "") << "FCL sees the wall: the corruption does not reach it";
  const auto res = r.refine_plan("P", {ActionSpec::move("a", {2, 2, 3}, {5, 2, 3}), ActionSpec::move("through", {5, 2, 3}, {15, 2, 3})});
  EXPECT_FALSE(res.ok);
  EXPECT_EQ(res.failed_action, 1);
  EXPECT_EQ(res.trajectory.size(), 0u);
  EXPECT_NE(res.reason.find("action 1 (through): the trajectory's clearance is -"), std::string::npos) << res.reason;
  EXPECT_NE(res.reason.find("inconsistent or corrupt map"), std::string::npos) << res.reason;
  // The intact map: the same move is blocked by the collision checks, as before.
  Refiner intact(wall_map(), o);
  EXPECT_NE(intact.why_blocked({10, 2, 3}), "");
}

TEST(Refiner, NoPathWithinTheBudgetIsReported) {
  auto o = options();
  o.time_limit_s = 0.2;
  Refiner r(wall_map(), o);
  // Into the closed box: free inside, no way in.
  const auto res = r.refine_plan("P", {ActionSpec::move("into-box", {3, 2, 3}, {15, 8, 1.5})});
  EXPECT_FALSE(res.ok);
  EXPECT_EQ(res.failed_action, 0);
  EXPECT_TRUE(res.actions[0].hit_time_limit);
  EXPECT_NE(res.reason.find("no path found"), std::string::npos) << res.reason;
}

TEST(Refiner, MalformedPlansThrow) {
  Refiner r(wall_map(), options());
  EXPECT_THROW(r.refine_plan("P", {}), std::invalid_argument);
  EXPECT_THROW(r.refine_plan("P", {ActionSpec::move("a", {2, 2, 3}, {5, 2, 3}), ActionSpec::move("b", {6, 2, 3}, {7, 2, 3})}),
               std::invalid_argument);
  HelixSpec h;
  h.points = 1;
  EXPECT_THROW(r.refine_plan("P", {ActionSpec::inspect_helix("h", h)}), std::invalid_argument);
  auto o = options();
  o.margin_m = -1;
  EXPECT_THROW(Refiner(wall_map(), o), std::invalid_argument);
}

// A column (radius 1.5 m) at (10, 10) from the floor up in 20 x 20 x 12 m of water.
Cell column_world(const Eigen::Vector3d& c) {
  return std::hypot(c.x() - 10, c.y() - 10) < 1.5 ? Cell::Occupied : Cell::Free;
}

TEST(Helix, VerticesAndLengthMatchTheClosedForm) {
  HelixSpec h;
  h.center = {10, 10, 8};
  h.radius_m = 4;
  h.turns = 4;
  h.dz_m = -3;
  h.points = 50;
  h.start_angle_rad = -M_PI / 2;
  const Points v = h.vertices();
  ASSERT_EQ(v.rows(), 50);
  for (int i = 0; i < 50; ++i) {
    const double u = i / 49.0, a = 2 * M_PI * 4 * u - M_PI / 2;
    EXPECT_NEAR(v(i, 0), 10 + 4 * std::cos(a), 1e-12);
    EXPECT_NEAR(v(i, 1), 10 + 4 * std::sin(a), 1e-12);
    EXPECT_NEAR(v(i, 2), 8 - 3 * u, 1e-12);
  }
  EXPECT_NEAR(h.length_m(), 4 * std::sqrt(std::pow(3.0 / 4, 2) + std::pow(8 * M_PI, 2)), 1e-9);
  // The polyline's length tends to the closed form with many points.
  h.points = 20000;
  const Points w = h.vertices();
  double l = 0;
  for (int i = 0; i + 1 < w.rows(); ++i) l += (w.row(i + 1) - w.row(i)).norm();
  EXPECT_NEAR(l, h.length_m(), 1e-4);
}

TEST(Helix, InspectionAroundAColumn) {
  const auto map = test::make_map({0, 0, 0}, {20, 20, 12}, 0.5, column_world, "column");
  Refiner r(map, options());
  HelixSpec h;
  h.center = {10, 10, 8};
  h.radius_m = 4;
  h.turns = 4;
  h.dz_m = -3;
  h.start_angle_rad = -M_PI / 2;
  h.speed_mps = 0.4;
  const Eigen::Vector3d entry = h.point(0);
  const auto res = r.refine_plan("H", {ActionSpec::move("to", {10, 2, 8}, entry), ActionSpec::inspect_helix("inspect", h),
                                       ActionSpec::move("away", entry, {2, 2, 8})});
  ASSERT_TRUE(res.ok) << res.reason;
  const Trajectory& tr = res.trajectory;
  EXPECT_EQ(test::first_collision(*map.octree(), tr, 0.5, true), "");
  // Samples of the inspection lie on the helix (within the chord sagitta and the blends) and turn
  // about 4 times around the column.
  double turned = 0, prev = NAN;
  int on = 0;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    if (tr.action[i] != 1) continue;
    const Eigen::Vector3d p = tr.position.row(i).transpose();
    const double rho = std::hypot(p.x() - 10, p.y() - 10);
    if (p.z() > 8 - 3 - 1e-9 + 0.0 && p.z() < 8 + 1e-9 && std::abs(rho - 4) < 0.25) ++on;
    const double ang = std::atan2(p.y() - 10, p.x() - 10);
    if (!std::isnan(prev)) turned += std::remainder(ang - prev, 2 * M_PI);
    prev = ang;
    EXPECT_LE(tr.velocity.row(i).norm(), 0.6 + 1e-9);  // the helix limit (0.4) holds inside; blends into the next move may be faster
  }
  EXPECT_GT(on, 100);
  EXPECT_NEAR(turned / (2 * M_PI), 4.0, 0.1);
  EXPECT_NEAR(res.actions[1].straight_length_m, h.length_m() + 3.0, 1e-9);
  // A helix too tight for the column is reported.
  // A helix too tight for the column: reported without enlargement, pushed outwards with it.
  h.radius_m = 2.1;  // its entry point (on the y axis) is free, its diagonals are not
  auto o = options();
  o.helix_max_expansion_m = 0.0;
  Refiner strict(map, o);
  const std::vector<ActionSpec> tight{ActionSpec::move("to", {10, 2, 8}, h.point(0)), ActionSpec::inspect_helix("tight", h)};
  const auto bad = strict.refine_plan("H2", tight);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.reason.find("not free"), std::string::npos) << bad.reason;
  const auto wide = r.refine_plan("H2", tight);
  ASSERT_TRUE(wide.ok) << "reason: " << wide.reason;
  EXPECT_GT(wide.actions[1].helix_radius_m, 2.1);
  EXPECT_LE(wide.actions[1].helix_radius_m, 3.1 + 1e-9);
  EXPECT_NE(wide.actions[1].method.find("helix r="), std::string::npos);
  EXPECT_EQ(test::first_collision(*map.octree(), wide.trajectory, 0.5, true), "");
  h.radius_m = 0.5;  // inside the column: nothing within a metre is free
  EXPECT_FALSE(r.refine_plan("H3", {ActionSpec::inspect_helix("inside", h)}).ok);
}

}  // namespace
}  // namespace riskplan::motion
