#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "riskplan/motion/timing.hpp"
#include "riskplan/motion/trajectory.hpp"

namespace riskplan::motion {
namespace {

TimingOptions opts() {
  TimingOptions o;
  o.max_speed_mps = 0.7;
  o.cruise_speed_mps = 0.6;
  o.slow_speed_mps = 0.2;
  o.critical_clearance_m = 3.0;
  o.free_clearance_m = 0.5;
  o.max_accel_mps2 = 0.3;
  o.corner_radius_m = 2.0;
  o.sample_rate_hz = 20.0;
  return o;
}

PathRun run(std::vector<Eigen::Vector3d> v, double speed = 0.7) {
  PathRun r;
  r.vertices = std::move(v);
  for (std::size_t i = 0; i + 1 < r.vertices.size(); ++i) {
    r.segment_action.push_back(static_cast<std::int32_t>(i));
    r.segment_speed_mps.push_back(speed);
  }
  return r;
}

// Finite differences of the samples: continuity of position and velocity, the speed and
// acceleration limits.
void check_dynamics(const Trajectory& tr, const TimingOptions& o, double vmax) {
  ASSERT_GE(tr.size(), 2u);
  EXPECT_EQ(tr.t.front(), 0.0);
  EXPECT_NEAR(tr.t.back(), tr.duration_s, 1e-12);
  EXPECT_NEAR(tr.velocity.row(0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(tr.velocity.row(tr.size() - 1).norm(), 0.0, 1e-9);
  for (std::size_t i = 0; i + 1 < tr.size(); ++i) {
    const double dt = tr.t[i + 1] - tr.t[i];
    ASSERT_GT(dt, 0.0);
    EXPECT_LE(dt, 1.0 / o.sample_rate_hz + 1e-9);
    const Eigen::Vector3d v0 = tr.velocity.row(i).transpose(), v1 = tr.velocity.row(i + 1).transpose();
    EXPECT_LE(v0.norm(), vmax + 1e-9) << "sample " << i;
    // Position: a step no longer than the fastest speed allows.
    EXPECT_LE((tr.position.row(i + 1) - tr.position.row(i)).norm(), vmax * dt + 1e-9) << "sample " << i;
    // The mean velocity over the step agrees with the sampled ones (velocity is the derivative).
    const Eigen::Vector3d mean = (tr.position.row(i + 1) - tr.position.row(i)).transpose() / dt;
    EXPECT_LE((mean - 0.5 * (v0 + v1)).norm(), 0.02) << "sample " << i;
    // Tangential acceleration within the limit, total within sqrt(2) of it (lateral on blends).
    if (dt > 1e-3) {
      EXPECT_LE(std::abs(v1.norm() - v0.norm()) / dt, o.max_accel_mps2 * (1 + 1e-6) + 1e-9) << "sample " << i;
      EXPECT_LE((v1 - v0).norm() / dt, std::sqrt(2.0) * o.max_accel_mps2 * 1.05 + 1e-6) << "sample " << i;
    }
  }
}

TEST(Timing, StraightLineProfile) {
  const auto o = opts();
  const Trajectory tr = time_parameterize({run({{0, 0, 0}, {20, 0, 0}})}, o, {});
  check_dynamics(tr, o, 0.6);
  // Trapezoid: accelerate to cruise (0.6 m/s at 0.3 m/s^2: 2 s, 0.6 m), cruise, brake.
  const double expected = 2 * 2.0 + (20.0 - 2 * 0.6) / 0.6;
  EXPECT_NEAR(tr.duration_s, expected, 0.01);
  EXPECT_NEAR(tr.length_m, 20.0, 1e-9);
  EXPECT_NEAR(tr.heading[tr.size() / 2], 0.0, 1e-12);
}

TEST(Timing, ClearanceLawSlowsNearStructures) {
  const auto o = opts();
  EXPECT_DOUBLE_EQ(o.clearance_speed(0.5), 0.2);
  EXPECT_DOUBLE_EQ(o.clearance_speed(0.1), 0.2);
  EXPECT_DOUBLE_EQ(o.clearance_speed(3.0), 0.6);
  EXPECT_DOUBLE_EQ(o.clearance_speed(10.0), 0.6);
  EXPECT_NEAR(o.clearance_speed(1.75), 0.4, 1e-12);
  // Clearance 1 m for x in [8, 12]: v <= 0.2 + 0.4 * 0.5 / 2.5 = 0.28 there.
  const ClearanceFn c = [](const Points& p) {
    std::vector<double> out(p.rows());
    for (Eigen::Index i = 0; i < p.rows(); ++i) out[i] = (p(i, 0) >= 8 && p(i, 0) <= 12) ? 1.0 : 5.0;
    return out;
  };
  const Trajectory tr = time_parameterize({run({{0, 0, 0}, {20, 0, 0}})}, o, c);
  check_dynamics(tr, o, 0.6);
  for (std::size_t i = 0; i < tr.size(); ++i)
    if (tr.position(i, 0) >= 8.05 && tr.position(i, 0) <= 11.95) EXPECT_LE(tr.velocity.row(i).norm(), 0.28 + 1e-9);
  EXPECT_NEAR(tr.min_clearance_m, 1.0, 1e-12);
}

TEST(Timing, CornerBlendsAndSegmentSpeeds) {
  auto o = opts();
  PathRun r = run({{0, 0, 0}, {10, 0, 0}, {10, 3, 0}, {10, 3, 4}});
  r.segment_speed_mps = {0.7, 0.3, 0.5};
  const BlendedPath bp = blend_run(r, o);
  // Corner 1: d = min(2, 10/2, 3/2) = 1.5; corner 2: d = min(2, 3/2, 4/2) = 1.5.
  ASSERT_EQ(bp.blend_range.size(), 2u);
  const auto [f1, l1] = bp.blend_range[0];
  EXPECT_NEAR((bp.points[f1] - Eigen::Vector3d(10, 0, 0)).norm(), 1.5, 1e-9);
  EXPECT_NEAR((bp.points[l1] - Eigen::Vector3d(10, 0, 0)).norm(), 1.5, 1e-9);
  // Tangent continuity along the whole blended path.
  for (std::size_t i = 0; i + 1 < bp.points.size(); ++i) EXPECT_GT(bp.tangents[i].dot(bp.tangents[i + 1]), 0.99) << i;
  const Trajectory tr = time_parameterize({r}, o, {});
  check_dynamics(tr, o, 0.6);
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const double lim = tr.action[i] == 1 ? 0.3 : (tr.action[i] == 2 ? 0.5 : 0.7);
    EXPECT_LE(tr.velocity.row(i).norm(), lim + 1e-9) << i;
  }
  // A zero radius stops at the corner.
  r.corner_radius_m = {0.0, 2.0};
  const Trajectory stop = time_parameterize({r}, o, {});
  check_dynamics(stop, o, 0.6);
  double vmin_at_corner = 1;
  for (std::size_t i = 0; i < stop.size(); ++i)
    if ((stop.position.row(i).transpose() - Eigen::Vector3d(10, 0, 0)).norm() < 0.01)
      vmin_at_corner = std::min(vmin_at_corner, stop.velocity.row(i).norm());
  EXPECT_LT(vmin_at_corner, 0.06);
}

TEST(Timing, SegmentSpeedsHoldAcrossStraightThroughVertices) {
  // Collinear vertices get no blend; a slower segment after one must be slow from the vertex on
  // (the hand-written routes slow down along straight lines, e.g. the paper's P1 at 0.2 m/s).
  const auto o = opts();
  PathRun r = run({{0, 0, 0}, {6, 0, 0}, {9, 0, 0}, {12, 0, 0}});
  r.segment_speed_mps = {0.6, 0.2, 0.5};
  const Trajectory tr = time_parameterize({r}, o, {});
  check_dynamics(tr, o, 0.6);
  bool slow_seen = false;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const double lim = tr.action[i] == 1 ? 0.2 : (tr.action[i] == 2 ? 0.5 : 0.6);
    EXPECT_LE(tr.velocity.row(i).norm(), lim + 1e-9) << "sample " << i << " of action " << tr.action[i];
    if (tr.position(i, 0) > 6.0 + 1e-9 && tr.position(i, 0) < 9.0 - 1e-9) {
      EXPECT_EQ(tr.action[i], 1) << i;
      slow_seen = true;
    }
  }
  EXPECT_TRUE(slow_seen);
  // 6 m from rest to 0.2 m/s at the vertex, 3 m at 0.2 m/s: the slow segment alone takes 15 s.
  double t_in = -1, t_out = -1;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    if (t_in < 0 && tr.action[i] == 1) t_in = tr.t[i];
    if (tr.action[i] == 1) t_out = tr.t[i];
  }
  EXPECT_NEAR(t_out - t_in, 15.0, 2.0 / o.sample_rate_hz + 1e-9);
}

TEST(Timing, HoldsAndRuns) {
  const auto o = opts();
  PathRun a = run({{0, 0, 0}, {5, 0, 0}});
  a.hold_s = 10.0;
  a.hold_action = 1;
  PathRun b = run({{5, 0, 0}, {5, 5, 0}});
  b.segment_action = {2};
  const Trajectory tr = time_parameterize({a, b}, o, {});
  check_dynamics(tr, o, 0.6);
  int held = 0;
  for (std::size_t i = 0; i < tr.size(); ++i)
    if (tr.action[i] == 1) {
      ++held;
      EXPECT_NEAR(tr.velocity.row(i).norm(), 0.0, 1e-12);
      EXPECT_NEAR((tr.position.row(i).transpose() - Eigen::Vector3d(5, 0, 0)).norm(), 0.0, 1e-9);
    }
  EXPECT_NEAR(held / o.sample_rate_hz, 10.0, 0.11);
  EXPECT_EQ(tr.action.front(), 0);
  EXPECT_EQ(tr.action.back(), 2);
  EXPECT_THROW(time_parameterize({a, run({{6, 0, 0}, {7, 0, 0}})}, o, {}), std::invalid_argument);
}

TEST(Timing, AReversalIsAStopNotACusp) {
  // Out and straight back: a blend of the corner would have a cusp at its apex (tangent and
  // curvature 0/0, NaN, found by UBSan in the refiner's clearance checks). The vehicle stops at
  // the far end instead: every sample finite, the turn reached, never passed, at rest there.
  const auto o = opts();
  for (const double far : {5.0, 4.0, 3.3}) {
    const Trajectory tr = time_parameterize({run({{0, 0, 0}, {far, 0, 0}, {0, 0, 0}})}, o, {});
    EXPECT_NO_THROW(tr.validate());
    EXPECT_TRUE(tr.position.allFinite());
    EXPECT_TRUE(tr.velocity.allFinite());
    check_dynamics(tr, o, 0.7);
    Eigen::Index at = 0;
    EXPECT_NEAR(tr.position.col(0).maxCoeff(&at), far, 0.01) << far;
    EXPECT_LE(tr.position.col(0).maxCoeff(), far + 1e-9);
    EXPECT_LE(tr.velocity.row(at).norm(), 0.05) << far;
    EXPECT_NEAR(tr.position.col(1).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  }
}

TEST(Timing, BadOptionsNameTheField) {
  auto o = opts();
  o.max_accel_mps2 = 0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_accel_mps2"), std::string::npos);
  }
  o = opts();
  o.slow_speed_mps = 0.65;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  PathRun bad = run({{0, 0, 0}, {1, 0, 0}});
  bad.segment_speed_mps = {};
  EXPECT_THROW(blend_run(bad, opts()), std::invalid_argument);
}

TEST(Timing, SampleAndProfileCountsAreBoundedBeforeTheyAreMade) {
  // The check counts duration x rate + 2, at least the samples made (i / rate below the
  // duration, and the end).
  auto o = opts();
  const Trajectory tr = time_parameterize({run({{0, 0, 0}, {20, 0, 0}})}, o, {});
  ASSERT_EQ(tr.size(), static_cast<std::size_t>(std::ceil(tr.duration_s * o.sample_rate_hz - 1e-9)) + 1);
  o.max_samples = static_cast<std::size_t>(std::ceil(tr.duration_s * o.sample_rate_hz + 2.0));
  EXPECT_EQ(time_parameterize({run({{0, 0, 0}, {20, 0, 0}})}, o, {}).size(), tr.size());
  o.max_samples = tr.size() - 1;
  EXPECT_THROW(time_parameterize({run({{0, 0, 0}, {20, 0, 0}})}, o, {}), std::invalid_argument);
  // A rate of 1e9 Hz would be some 1e10 samples.
  o = opts();
  o.sample_rate_hz = 1e9;
  try {
    time_parameterize({run({{0, 0, 0}, {20, 0, 0}})}, o, {});
    FAIL() << "3.7e10 samples were not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("samples at sample_rate_hz 1e+09 Hz, more than TimingOptions.max_samples (10000000)"),
              std::string::npos) << e.what();
  }
  // A run of 1e6 m has 2e7 speed-profile points at 0.05 m: refused before the profile is made.
  o = opts();
  try {
    time_parameterize({run({{0, 0, 0}, {1e6, 0, 0}})}, o, {});
    FAIL() << "2e7 profile points were not refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2e+07 speed-profile points at 0.05 m, more than TimingOptions.max_samples"),
              std::string::npos) << e.what();
  }
  o.max_samples = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(TrajectoryJson, RoundTripIsExact) {
  const auto o = opts();
  Trajectory tr = time_parameterize({run({{0, 0.1, -3}, {4, 1.7, -3.3}, {6, -2, -1}})}, o, {}, "P7");
  tr.action_names = {"move-a-b", "move-b-\"c\""};
  const std::string path =
      (std::filesystem::temp_directory_path() / ("riskplan_traj_test_" + std::to_string(::getpid()) + ".json")).string();
  tr.save(path);
  const Trajectory back = Trajectory::load(path);
  std::remove(path.c_str());
  EXPECT_EQ(back.plan_id, "P7");
  EXPECT_EQ(back.t, tr.t);
  EXPECT_EQ(back.position, tr.position);
  EXPECT_EQ(back.velocity, tr.velocity);
  EXPECT_EQ(back.heading, tr.heading);
  EXPECT_EQ(back.action, tr.action);
  EXPECT_EQ(back.action_names, tr.action_names);
  EXPECT_EQ(back.length_m, tr.length_m);
  EXPECT_EQ(back.duration_s, tr.duration_s);
  EXPECT_THROW(Trajectory::from_json("{\"format\": \"riskplan.roadmap\"}"), std::invalid_argument);
  std::string text = tr.to_json();
  text.replace(text.find("\"heading\": ["), 12, "\"heading\": [1, ");
  EXPECT_THROW(Trajectory::from_json(text), std::invalid_argument);
  EXPECT_THROW(Trajectory::load("/nonexistent/x.json"), std::runtime_error);
}

}  // namespace
}  // namespace riskplan::motion
