// Sonar geometry, ranges against closed forms, max/min range, noise statistics, the incidence
// dropout law, determinism across thread counts, and survey path sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "helpers.hpp"
#include "riskplan/mapping/sonar.hpp"

namespace riskplan::mapping {
namespace {

using Eigen::Vector3d;
using Poses = Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor>;
constexpr double kPi = 3.14159265358979323846;

double deg(double d) { return d * kPi / 180.0; }

SonarModel ideal() {
  SonarModel s;
  s.range_noise_sigma_m = 0.0;
  s.dropout_normal = 0.0;
  s.dropout_grazing = 0.0;
  return s;
}

Poses one_pose(double x, double y, double z, double yaw, double pitch) {
  Poses p(1, 5);
  p << x, y, z, yaw, pitch;
  return p;
}

/// A wall whose face is the plane x = at (1 m thick, 200 m wide and high).
Scene wall(double at) {
  Scene s;
  s.add_box({at + 1.0, 0, 0}, {1.0, 100.0, 100.0}, 0.0, "wall");
  return s;
}

TEST(SonarGeometry, BeamsSpanTheFieldOfView) {
  const SonarModel s;
  EXPECT_EQ(s.beams, 512u);
  EXPECT_DOUBLE_EQ(s.horizontal_fov_deg, 90.0);
  EXPECT_DOUBLE_EQ(s.vertical_fov_deg, 20.0);
  EXPECT_DOUBLE_EQ(s.max_range_m, 60.0);
  EXPECT_DOUBLE_EQ(s.range_noise_sigma_m, 0.027);
  const Vector3d first = s.beam_direction(0), last = s.beam_direction(s.beams - 1);
  EXPECT_NEAR(std::atan2(first.y(), first.x()), deg(-45), 1e-12);
  EXPECT_NEAR(std::atan2(last.y(), last.x()), deg(45), 1e-12);
  const Vector3d b1 = s.beam_direction(1);
  EXPECT_NEAR(std::acos(first.dot(b1)), deg(90.0 / 511.0), 1e-9);
  const Vector3d lo = s.ray_direction(256, 0), hi = s.ray_direction(256, s.elevation_rays - 1);
  EXPECT_NEAR(std::asin(lo.z()), deg(-10), 1e-12);
  EXPECT_NEAR(std::asin(hi.z()), deg(10), 1e-12);
  for (std::size_t e = 0; e < s.elevation_rays; ++e) EXPECT_NEAR(s.ray_direction(3, e).norm(), 1.0, 1e-12);
  // Orientation: yaw turns x to y; positive pitch tilts the sonar down.
  EXPECT_NEAR((sonar_rotation(kPi / 2, 0) * Vector3d::UnitX() - Vector3d::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((sonar_rotation(0, deg(30)) * Vector3d::UnitX() - Vector3d(std::cos(deg(30)), 0, -0.5)).norm(), 0.0, 1e-12);
}

TEST(SonarRanges, PlaneAtKnownDistance) {
  SonarModel s = ideal();
  s.elevation_rays = 3;  // -10, 0, +10 degrees: the 0 ray is the nearest return
  const Scene scene = wall(20.0);
  const SonarScan scan = sonar_survey(scene, s, one_pose(0, 0, 0, 0, 0), 1);
  ASSERT_EQ(scan.pings, 1u);
  ASSERT_EQ(scan.beams, 512u);
  EXPECT_EQ(scan.rays, 512u * 3u);
  for (std::size_t b = 0; b < scan.beams; ++b) {
    const Vector3d axis = s.beam_direction(b);
    const double az = std::atan2(axis.y(), axis.x());
    ASSERT_EQ(scan.status[b], static_cast<std::uint8_t>(BeamStatus::Hit)) << b;
    EXPECT_EQ(scan.hit[b], 1);
    const Vector3d e = scan.endpoints.row(static_cast<Eigen::Index>(b)).transpose();
    EXPECT_NEAR(e.norm(), 20.0 / std::cos(az), 1e-9) << b;
    EXPECT_NEAR(e.x(), 20.0, 1e-9);
    EXPECT_NEAR(scan.incidence_rad[b], std::abs(az), 1e-9);
  }
  // Turned to face +y, at a wall y = 15 (same plane rotated): range 15/cos(az).
  Scene side;
  side.add_box({0, 16, 0}, {100, 1, 100});
  const SonarScan turned = sonar_survey(side, s, one_pose(0, 0, 0, kPi / 2, 0), 1);
  for (std::size_t b = 0; b < turned.beams; b += 37) {
    const Vector3d axis = s.beam_direction(b);
    EXPECT_NEAR(turned.endpoints.row(static_cast<Eigen::Index>(b)).norm(), 15.0 / axis.x(), 1e-9);
  }
}

TEST(SonarRanges, PitchDownOntoTheSeafloor) {
  SonarModel s = ideal();
  s.beams = 1;
  s.elevation_rays = 1;
  Scene floor;
  floor.add_seafloor(-10);
  const SonarScan scan = sonar_survey(floor, s, one_pose(3, 4, 0, 0, deg(30)), 1);
  ASSERT_EQ(scan.hit[0], 1);
  EXPECT_NEAR((scan.endpoints.row(0).transpose() - Vector3d(3 + 20 * std::cos(deg(30)), 4, -10)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(scan.incidence_rad[0], deg(60), 1e-9);
  // Pitched up, nothing below the horizon reaches the seafloor within range.
  const SonarScan up = sonar_survey(floor, s, one_pose(0, 0, 0, 0, deg(-30)), 1);
  EXPECT_EQ(up.status[0], static_cast<std::uint8_t>(BeamStatus::NoReturn));
}

TEST(SonarRanges, NoReturnBeyondMaxRangeAndInsideTheBlindZone) {
  const SonarModel s = ideal();
  const SonarScan far = sonar_survey(wall(70.0), s, one_pose(0, 0, 0, 0, 0), 1);
  for (std::size_t b = 0; b < far.beams; ++b) {
    EXPECT_EQ(far.status[b], static_cast<std::uint8_t>(BeamStatus::NoReturn));
    EXPECT_EQ(far.hit[b], 0);
    const Vector3d e = far.endpoints.row(static_cast<Eigen::Index>(b)).transpose();
    EXPECT_NEAR((e - 60.0 * s.beam_direction(b)).norm(), 0.0, 1e-9);  // max range on the axis
    EXPECT_TRUE(std::isnan(far.true_points(static_cast<Eigen::Index>(b), 0)));
  }
  // A wall at 59.5 m: only beams with 59.5 / (cos az cos el) <= 60 return.
  SonarModel one = s;
  one.elevation_rays = 1;
  const SonarScan edge = sonar_survey(wall(59.5), one, one_pose(0, 0, 0, 0, 0), 1);
  std::size_t hits = 0, expected = 0;
  for (std::size_t b = 0; b < edge.beams; ++b) {
    hits += edge.hit[b];
    expected += 59.5 / one.beam_direction(b).x() <= 60.0 ? 1 : 0;
  }
  EXPECT_EQ(hits, expected);
  EXPECT_GT(hits, 50u);
  EXPECT_LT(hits, 100u);
  const SonarScan near = sonar_survey(wall(0.5), s, one_pose(0, 0, 0, 0, 0), 1);
  for (std::size_t b = 0; b < near.beams; ++b)
    EXPECT_EQ(near.status[b], static_cast<std::uint8_t>(BeamStatus::TooClose)) << b;
}

TEST(SonarNoise, RangeErrorsHaveTheConfiguredSigma) {
  SonarModel s;
  s.dropout_normal = 0.0;
  s.dropout_grazing = 0.0;
  Poses poses(100, 5);
  for (int i = 0; i < 100; ++i) poses.row(i) << 0, 0.1 * i, 0, 0, 0;
  const SonarScan scan = sonar_survey(wall(20.0), s, poses, 42);
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (Eigen::Index i = 0; i < scan.endpoints.rows(); ++i) {
    ASSERT_EQ(scan.hit[static_cast<std::size_t>(i)], 1);
    const Vector3d o = scan.origins.row(i / static_cast<Eigen::Index>(scan.beams)).transpose();
    const double r = (scan.endpoints.row(i).transpose() - o).norm() - (scan.true_points.row(i).transpose() - o).norm();
    sum += r;
    sum2 += r * r;
    ++n;
  }
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  EXPECT_LT(std::abs(mean), 4 * 0.027 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(sd, 0.027, 0.027 * 0.02);
}

TEST(SonarDropout, GrowsWithIncidenceAsTheLawSays) {
  const SonarModel s;
  EXPECT_NEAR(s.dropout_probability(0.0), 0.02, 1e-12);
  EXPECT_NEAR(s.dropout_probability(deg(90)), 0.95, 1e-12);
  EXPECT_NEAR(s.dropout_probability(deg(60)), 0.02 + 0.93 * std::pow(2.0 / 3.0, 4), 1e-12);
  for (double a = 0; a < 89; a += 1) EXPECT_LE(s.dropout_probability(deg(a)), s.dropout_probability(deg(a + 1)));
  // Empirically: pitches from 5 to 85 degrees over a flat seafloor cover incidences 0-90.
  Scene floor;
  floor.add_seafloor(-8);
  Poses poses(60, 5);
  for (int i = 0; i < 60; ++i) poses.row(i) << 0.5 * i, 0, 0, 0.1 * i, deg(5 + 80.0 * i / 59.0);
  const SonarScan scan = sonar_survey(floor, s, poses, 7);
  std::vector<double> dropped(9, 0), total(9, 0), law(9, 0);
  for (std::size_t i = 0; i < scan.status.size(); ++i) {
    const auto st = static_cast<BeamStatus>(scan.status[i]);
    if (st != BeamStatus::Hit && st != BeamStatus::Dropout) continue;
    const double inc = scan.incidence_rad[i];
    const auto bin = std::min<std::size_t>(8, static_cast<std::size_t>(inc / deg(10)));
    total[bin] += 1;
    dropped[bin] += st == BeamStatus::Dropout ? 1 : 0;
    law[bin] += s.dropout_probability(inc);
  }
  double previous = -1;
  for (std::size_t b = 0; b < 9; ++b) {
    if (total[b] < 500) continue;
    const double rate = dropped[b] / total[b], expected = law[b] / total[b];
    const double sd = std::sqrt(expected * (1 - expected) / total[b]);
    EXPECT_NEAR(rate, expected, 5 * sd + 1e-3) << "incidence bin " << b * 10 << " deg, n = " << total[b];
    EXPECT_GT(rate, previous - 3 * sd) << b;
    previous = rate;
  }
  ASSERT_GT(total[7], 500);
  EXPECT_GT(dropped[7] / total[7], 0.3);
  EXPECT_LT(dropped[1] / std::max(1.0, total[1]), 0.05);
}

Scene field() {
  Scene s;
  for (double x : {-2.0, 2.0})
    for (double y : {-2.0, 2.0}) s.add_cylinder({20 + x, y, -4}, 1.0, 8.0, {0, 0, 1}, "quad");
  s.add_box({30, 15, -5}, {4, 3, 3}, 0.4, "platform");
  s.add_sphere({10, -12, -6}, 2.0, "ball");
  s.add_capsule({35, -10, -7}, {45, -5, -7}, 1.5, "pipe");
  s.add_seafloor(-8);
  return s;
}

Poses lawnmower(int n) {
  Poses p(n, 5);
  for (int i = 0; i < n; ++i) p.row(i) << -10 + 0.7 * i, -20 + (i % 7) * 5.0, -2, 0.05 * i, deg(15);
  return p;
}

TEST(SonarDeterminism, BitIdenticalForAnyThreadCount) {
  const Scene scene = field();
  const SonarModel s;
  const Poses poses = lawnmower(48);
  const SonarScan one = sonar_survey(scene, s, poses, 123, 1);
  std::size_t hits = 0, drops = 0;
  for (auto st : one.status) {
    hits += st == static_cast<std::uint8_t>(BeamStatus::Hit);
    drops += st == static_cast<std::uint8_t>(BeamStatus::Dropout);
  }
  EXPECT_GT(hits, 1000u);
  EXPECT_GT(drops, 50u);
  for (std::size_t threads : {2u, 3u, 8u, 0u}) {
    const SonarScan other = sonar_survey(scene, s, poses, 123, threads);
    ASSERT_EQ(other.endpoints.size(), one.endpoints.size());
    EXPECT_EQ(std::memcmp(other.endpoints.data(), one.endpoints.data(), sizeof(double) * static_cast<std::size_t>(one.endpoints.size())), 0)
        << threads << " threads";
    EXPECT_EQ(other.status, one.status);
    EXPECT_EQ(std::memcmp(other.true_points.data(), one.true_points.data(), sizeof(double) * static_cast<std::size_t>(one.true_points.size())), 0);
  }
  // Ping i's draws depend on (seed, i) only: a prefix survey reproduces the prefix.
  const SonarScan prefix = sonar_survey(scene, s, poses.topRows(17), 123, 2);
  EXPECT_EQ(std::memcmp(prefix.endpoints.data(), one.endpoints.data(), sizeof(double) * static_cast<std::size_t>(prefix.endpoints.size())), 0);
  // Another seed changes the noise.
  const SonarScan other_seed = sonar_survey(scene, s, poses, 124, 2);
  EXPECT_NE(std::memcmp(other_seed.endpoints.data(), one.endpoints.data(), sizeof(double) * static_cast<std::size_t>(one.endpoints.size())), 0);
}

TEST(SonarSurvey, AStopCheckIsCalledBetweenPingsAndEndsTheSurvey) {
  const Scene scene = field();
  const SonarModel s;
  const Poses poses = lawnmower(24);
  // One thread: the check runs before each chunk of 2 pings.
  int calls = 0;
  const SonarScan all = sonar_survey(scene, s, poses, 5, 1, [&calls] { ++calls; });
  EXPECT_EQ(calls, 12);
  EXPECT_EQ(all.status, sonar_survey(scene, s, poses, 5, 1).status);
  // One thread: the second check stops it. More threads: the calling thread's first check (the
  // others may take every chunk before its second one).
  int n = 0;
  const auto stop_second = [&n] {
    if (++n == 2) throw std::runtime_error("stop requested");
  };
  EXPECT_THROW(sonar_survey(scene, s, poses, 5, 1, stop_second), std::runtime_error);
  EXPECT_EQ(n, 2);
  for (std::size_t threads : {2u, 4u}) {
    int m = 0;
    const auto stop_first = [&m] {
      ++m;
      throw std::runtime_error("stop requested");
    };
    EXPECT_THROW(sonar_survey(scene, s, poses, 5, threads, stop_first), std::runtime_error) << threads << " threads";
    EXPECT_EQ(m, 1);
  }
}

TEST(SonarSurvey, PosesAlongAPolyline) {
  Points path(4, 3);
  path << 0, 0, 0, 10, 0, 0, 10, 10, 0, 10, 10, -4;
  const Poses p = survey_poses(path, 1.0, 2.0, deg(20));  // a ping every 0.5 m over 24 m
  ASSERT_EQ(p.rows(), 49);
  EXPECT_NEAR((p.row(5).head<3>() - Eigen::RowVector3d(2.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p(5, 3), 0.0, 1e-12);
  EXPECT_NEAR(p(5, 4), deg(20), 1e-12);
  EXPECT_NEAR((p.row(30).head<3>() - Eigen::RowVector3d(10, 5, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p(30, 3), kPi / 2, 1e-12);
  // The vertical last leg keeps the previous heading.
  EXPECT_NEAR((p.row(48).head<3>() - Eigen::RowVector3d(10, 10, -4)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p(46, 3), kPi / 2, 1e-12);
  const Poses single = survey_poses(path.topRows(1), 1.0, 2.0);
  EXPECT_EQ(single.rows(), 1);
  EXPECT_THROW(survey_poses(path, 0.0, 2.0), std::invalid_argument);
  EXPECT_THROW(survey_poses(path, 1.0, -1.0), std::invalid_argument);
}

TEST(SonarModelValidate, NamesTheField) {
  SonarModel s;
  s.beams = 0;
  try {
    s.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SonarModel.beams"), std::string::npos) << e.what();
  }
  s = SonarModel{};
  s.max_range_m = 0.5;
  EXPECT_THROW(sonar_survey(field(), s, one_pose(0, 0, 0, 0, 0), 1), std::invalid_argument);
  s = SonarModel{};
  s.dropout_grazing = 1.5;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace riskplan::mapping
