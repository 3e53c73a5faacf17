// OccupancyMap: insertion semantics, .bt/.ot round trips (and OctoMap's own tools on our files),
// file errors, clearance against brute force, and map quality on a simple scene.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include <octomap/OcTree.h>

#include "helpers.hpp"
#include "riskplan/mapping/errors.hpp"
#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/mapping/scene.hpp"
#include "riskplan/mapping/sonar.hpp"

namespace riskplan::mapping {
namespace {

using Eigen::Vector3d;
using testing::read_bytes;
using testing::rows;
using testing::TempDir;
using testing::write_text;
using Poses = Eigen::Matrix<double, Eigen::Dynamic, 5, Eigen::RowMajor>;
constexpr double kPi = 3.14159265358979323846;

double prob(const OccupancyMap& m, const Vector3d& p) { return m.probability(rows({p}))[0]; }
VoxelState state(const OccupancyMap& m, const Vector3d& p) { return m.state(rows({p}))[0]; }

Scene box_on_seafloor() {
  Scene s;
  s.add_box({20, 0, -6}, {3, 3, 2}, 0.3, "box");
  s.add_seafloor(-8);
  return s;
}

Poses survey(int n) {
  // Two passes past the box, sonar tilted 20 degrees down.
  Poses p(n, 5);
  for (int i = 0; i < n; ++i) {
    const bool back = i >= n / 2;
    const double f = (back ? i - n / 2 : i) / static_cast<double>(n / 2);
    if (!back) p.row(i) << 0 + 30 * f, -12, -2, kPi / 4 * (1 - f), 20 * kPi / 180;
    else p.row(i) << 40 - 30 * f, 12, -2, -kPi + kPi / 4 * (1 - f), 20 * kPi / 180;
  }
  return p;
}

SonarModel small_sonar() {
  SonarModel s;
  s.beams = 128;
  s.elevation_rays = 6;
  s.max_range_m = 40;
  return s;
}

/// All full-resolution keys of the occupied (or free) leaves, packed and sorted.
std::vector<std::uint64_t> expanded(const octomap::OcTree& t, bool occupied) {
  std::vector<std::uint64_t> keys;
  const unsigned depth = t.getTreeDepth();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    if (t.isNodeOccupied(*it) != occupied) continue;
    const int n = 1 << (depth - it.getDepth());
    const octomap::OcTreeKey k = it.getIndexKey();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l)
          keys.push_back((std::uint64_t(k[0] + i) << 32) | (std::uint64_t(k[1] + j) << 16) | std::uint64_t(k[2] + l));
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::map<std::tuple<int, int, int, unsigned>, float> leaves(const octomap::OcTree& t) {
  std::map<std::tuple<int, int, int, unsigned>, float> out;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    const auto k = it.getKey();
    out[{k[0], k[1], k[2], it.getDepth()}] = it->getLogOdds();
  }
  return out;
}

std::string serialised(const OccupancyMap& m) {
  std::ostringstream os;
  m.octree()->write(os);
  return os.str();
}

const OccupancyMap& surveyed_map() {
  static const OccupancyMap map = [] {
    OccupancyMap m(0.5);
    m.insert_scan(sonar_survey(box_on_seafloor(), small_sonar(), survey(40), 3));
    return m;
  }();
  return map;
}

TEST(MapInsert, HitsFreeSpaceAndMaxRange) {
  OccupancyMap m(0.5);
  EXPECT_DOUBLE_EQ(m.resolution(), 0.5);
  const Vector3d o(0.25, 0.25, 0.25);
  m.insert_ping(o, rows({Vector3d(10.25, 0.25, 0.25)}), 20.0);
  EXPECT_NEAR(prob(m, {10.25, 0.25, 0.25}), 0.7, 1e-6);  // OctoMap's hit probability
  EXPECT_NEAR(prob(m, {5.25, 0.25, 0.25}), 0.4, 1e-6);   // one miss
  EXPECT_TRUE(std::isnan(prob(m, {-5.25, 0.25, 0.25})));
  EXPECT_EQ(state(m, {10.25, 0.25, 0.25}), VoxelState::Occupied);
  EXPECT_EQ(state(m, {5.25, 0.25, 0.25}), VoxelState::Free);
  EXPECT_EQ(state(m, {-5.25, 0.25, 0.25}), VoxelState::Unknown);
  EXPECT_EQ(state(m, {1e7, 0, 0}), VoxelState::Unknown);  // outside the octree's range
  EXPECT_EQ(m.num_occupied(), 1u);
  EXPECT_EQ(m.num_free(), 20u);
  // Beyond max range: free up to it, nothing after, no occupied endpoint.
  m.insert_ping(o, rows({Vector3d(0.25, 10.25, 0.25)}), 5.0);
  EXPECT_EQ(state(m, {0.25, 4.25, 0.25}), VoxelState::Free);
  EXPECT_EQ(state(m, {0.25, 6.25, 0.25}), VoxelState::Unknown);
  EXPECT_EQ(state(m, {0.25, 10.25, 0.25}), VoxelState::Unknown);
  EXPECT_THROW(m.insert_ping(o, rows({Vector3d(1, 1, 1)}), 0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyMap(-1.0), std::invalid_argument);
}

TEST(MapInsert, ScanNoReturnBeamsAreFreeToMaxRange) {
  SonarModel s;
  s.beams = 65;          // beam 32 on the x axis
  s.elevation_rays = 1;  // at elevation 0
  s.range_noise_sigma_m = 0;
  s.dropout_normal = s.dropout_grazing = 0;
  Poses pose(1, 5);
  pose << 0.25, 0.25, 0.25, 0, 0;
  Scene far;
  far.add_box({71, 0, 0}, {1, 100, 100});  // face at x = 70, beyond the 60 m range
  OccupancyMap m(0.5);
  m.insert_scan(sonar_survey(far, s, pose, 1));
  EXPECT_EQ(m.num_occupied(), 0u);
  EXPECT_EQ(state(m, {55.25, 0.25, 0.25}), VoxelState::Free);
  EXPECT_EQ(state(m, {59.25, 0.25, 0.25}), VoxelState::Free);
  EXPECT_EQ(state(m, {61.25, 0.25, 0.25}), VoxelState::Unknown);
  // A wall at 20 m: occupied at the face, free before, unknown behind.
  Scene near;
  near.add_box({21, 0, 0}, {1, 100, 100});
  OccupancyMap w(0.5);
  const SonarScan scan = sonar_survey(near, s, pose, 1);
  w.insert_scan(scan);
  EXPECT_EQ(state(w, {20.1, 0.25, 0.25}), VoxelState::Occupied);
  EXPECT_EQ(state(w, {10.25, 0.25, 0.25}), VoxelState::Free);
  EXPECT_EQ(state(w, {25.25, 0.25, 0.25}), VoxelState::Unknown);
  EXPECT_GE(w.num_occupied(), 40u);
  // Every beam dropped: nothing is inserted unless dropouts count as clear water.
  s.dropout_normal = s.dropout_grazing = 1.0;
  const SonarScan lost = sonar_survey(near, s, pose, 1);
  OccupancyMap a(0.5), b(0.5);
  a.insert_scan(lost);
  EXPECT_EQ(a.num_occupied() + a.num_free(), 0u);
  b.insert_scan(lost, /*dropouts_as_free=*/true);
  EXPECT_EQ(b.num_occupied(), 0u);
  EXPECT_EQ(state(b, {25.25, 0.25, 0.25}), VoxelState::Free);
}

TEST(MapFiles, OtRoundTripKeepsEveryLogOdds) {
  TempDir dir;
  const OccupancyMap& m = surveyed_map();
  ASSERT_GT(m.num_occupied(), 500u);
  m.save(dir.file("map.ot"));
  const OccupancyMap back = OccupancyMap::load(dir.file("map.ot"));
  EXPECT_DOUBLE_EQ(back.resolution(), 0.5);
  EXPECT_EQ(leaves(*back.octree()), leaves(*m.octree()));
  EXPECT_EQ(back.num_occupied(), m.num_occupied());
  EXPECT_EQ(back.num_free(), m.num_free());
}

TEST(MapFiles, LoadingSaysNothingOnStderr) {
  // OctoMap's .ot reader prints "Reading octree type OcTree" and "Done (N nodes)" on std::cerr;
  // a load keeps them off it (errors are one line of riskplan's), and std::cerr works after it.
  TempDir dir;
  const OccupancyMap& m = surveyed_map();
  m.save(dir.file("map.ot"));
  m.save(dir.file("map.bt"));
  write_text(dir.file("cut.ot"), read_bytes(dir.file("map.ot")).substr(0, 4000));
  std::ostringstream captured;
  std::streambuf* old = std::cerr.rdbuf(captured.rdbuf());
  const std::size_t ot = OccupancyMap::load(dir.file("map.ot")).num_occupied();
  const std::size_t bt = OccupancyMap::load(dir.file("map.bt")).num_occupied();
  bool refused = false;
  try {
    OccupancyMap::load(dir.file("cut.ot"));
  } catch (const MapFileError&) {
    refused = true;
  }
  std::cerr << "after";
  std::cerr.rdbuf(old);
  EXPECT_EQ(captured.str(), "after");
  EXPECT_EQ(ot, m.num_occupied());
  EXPECT_EQ(bt, m.num_occupied());
  EXPECT_TRUE(refused);
}

TEST(MapFiles, BtRoundTripKeepsTheOccupiedSetAndLeavesTheLiveTree) {
  TempDir dir;
  OccupancyMap m = surveyed_map();
  const std::string before = serialised(m);
  const std::size_t leaves_before = m.octree()->getNumLeafNodes();
  m.save(dir.file("map.bt"));
  EXPECT_EQ(serialised(m), before) << "saving .bt changed the live tree";
  EXPECT_EQ(m.octree()->getNumLeafNodes(), leaves_before);
  const OccupancyMap back = OccupancyMap::load(dir.file("map.bt"));
  EXPECT_EQ(expanded(*back.octree(), true), expanded(*m.octree(), true));
  EXPECT_EQ(expanded(*back.octree(), false), expanded(*m.octree(), false));
  // .bt holds maximum-likelihood values only.
  const VoxelSet occ = back.occupied_voxels();
  for (double p : occ.probabilities) EXPECT_NEAR(p, 0.971, 1e-3);
  // Saving over an existing file replaces it.
  OccupancyMap small(0.5);
  small.insert_ping({0, 0, 0}, rows({Vector3d(3, 0, 0)}), 10);
  small.save(dir.file("map.bt"));
  EXPECT_EQ(OccupancyMap::load(dir.file("map.bt")).num_occupied(), 1u);
}

TEST(MapFiles, OctoMapToolsReadOurFiles) {
  const std::string convert = RISKPLAN_OCTOMAP_CONVERT, bt2vrml = RISKPLAN_OCTOMAP_BT2VRML;
  ASSERT_FALSE(convert.empty() || bt2vrml.empty()) << "octomap-tools (convert_octree, bt2vrml) not found; scripts/setup.sh installs them";
  TempDir dir;
  const OccupancyMap& m = surveyed_map();
  m.save(dir.file("ours.bt"));
  m.save(dir.file("ours.ot"));
  const std::string quiet = " >" + dir.file("tool.log") + " 2>&1";
  // convert_octree reads our .bt and writes .ot; we read its output back.
  ASSERT_EQ(std::system((convert + " " + dir.file("ours.bt") + " " + dir.file("tool.ot") + quiet).c_str()), 0)
      << read_bytes(dir.file("tool.log"));
  const OccupancyMap from_bt = OccupancyMap::load(dir.file("tool.ot"));
  EXPECT_EQ(expanded(*from_bt.octree(), true), expanded(*m.octree(), true));
  // ... and our .ot into .bt.
  ASSERT_EQ(std::system((convert + " " + dir.file("ours.ot") + " " + dir.file("tool.bt") + quiet).c_str()), 0)
      << read_bytes(dir.file("tool.log"));
  EXPECT_EQ(expanded(*OccupancyMap::load(dir.file("tool.bt")).octree(), true), expanded(*m.octree(), true));
  // bt2vrml writes one Transform per occupied leaf of the (pruned) binary tree.
  ASSERT_EQ(std::system((bt2vrml + " " + dir.file("ours.bt") + quiet).c_str()), 0) << read_bytes(dir.file("tool.log"));
  const std::string wrl = read_bytes(dir.file("ours.bt.wrl"));
  std::size_t transforms = 0;
  for (std::size_t at = wrl.find("Transform {"); at != std::string::npos; at = wrl.find("Transform {", at + 1)) ++transforms;
  EXPECT_EQ(transforms, OccupancyMap::load(dir.file("ours.bt")).num_occupied());
  EXPECT_GT(transforms, 100u);
}

void expect_file_error(const std::string& path, const std::string& needle) {
  try {
    OccupancyMap::load(path);
    FAIL() << "no error loading " << path;
  } catch (const MapFileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(MapFiles, BadFilesGiveClearErrors) {
  TempDir dir;
  expect_file_error(dir.file("missing.bt"), "cannot open");
  std::filesystem::create_directories(dir.file("folder.ot"));
  expect_file_error(dir.file("folder.ot"), "is a directory");
  write_text(dir.file("junk.bt"), "hello\nworld\n");
  expect_file_error(dir.file("junk.bt"), "not an OctoMap .bt file");
  const OccupancyMap& m = surveyed_map();
  m.save(dir.file("good.bt"));
  m.save(dir.file("good.ot"));
  // The right content under the wrong format's extension.
  std::filesystem::copy_file(dir.file("good.bt"), dir.file("swapped.ot"));
  expect_file_error(dir.file("swapped.ot"), "not an OctoMap .ot file");
  // Truncated files are refused, not half-read (and do not hang).
  for (const char* name : {"good.bt", "good.ot"}) {
    const std::string data = read_bytes(dir.file(name));
    for (double f : {0.3, 0.9}) {
      const std::string cut = dir.file(std::string("cut_") + std::to_string(f) + "_" + name);
      write_text(cut, data.substr(0, static_cast<std::size_t>(static_cast<double>(data.size()) * f)));
      expect_file_error(cut, "");
    }
  }
  write_text(dir.file("header.bt"), "# Octomap OcTree binary file\nid OcTree\nsize 10\n");
  expect_file_error(dir.file("header.bt"), "no 'data' line");
  write_text(dir.file("color.ot"), "# Octomap OcTree file\nid ColorOcTree\nsize 1\nres 0.1\ndata\n");
  expect_file_error(dir.file("color.ot"), "expected 'OcTree'");
  EXPECT_THROW(OccupancyMap::load(dir.file("map.png")), std::invalid_argument);
  EXPECT_THROW(m.save(dir.file("map.txt")), std::invalid_argument);
  EXPECT_THROW(m.save(dir.file("no/such/dir/map.bt")), MapFileError);
  EXPECT_THROW(m.save(dir.file("folder.ot")), MapFileError);
}

TEST(MapFiles, NonFiniteLogOddsAreRefusedNamingTheVoxel) {
  // An .ot stores each node as its float log-odds and a child byte, depth first after "data\n":
  // the root's value comes first, the last leaf's value is 5 bytes from the end.
  TempDir dir;
  surveyed_map().save(dir.file("good.ot"));
  const std::string data = read_bytes(dir.file("good.ot"));
  const std::size_t root = data.find("\ndata\n") + 6;
  ASSERT_GT(root, 6u);
  ASSERT_EQ(OccupancyMap::load(dir.file("good.ot")).num_occupied(), surveyed_map().num_occupied());
  const auto with_value = [&](std::size_t at, float v, const char* name) {
    std::string bad = data;
    std::memcpy(&bad[at], &v, sizeof v);
    write_text(dir.file(name), bad);
    return dir.file(name);
  };
  try {
    OccupancyMap::load(with_value(root, std::numeric_limits<float>::quiet_NaN(), "nan_root.ot"));
    FAIL() << "a NaN log-odds was accepted";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("nan_root.ot"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has the log-odds nan, expected a finite number"), std::string::npos) << e.what();
  }
  try {
    OccupancyMap::load(with_value(data.size() - 5, std::numeric_limits<float>::infinity(), "inf_leaf.ot"));
    FAIL() << "an infinite log-odds was accepted";
  } catch (const MapFileError& e) {
    EXPECT_NE(std::string(e.what()).find("has the log-odds inf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(edge 0.5 m)"), std::string::npos) << e.what();
  }
}

TEST(MapFiles, FailedSaveLeavesTheExistingFileIntact) {
  TempDir dir;
  OccupancyMap small(0.5);
  small.insert_ping({0, 0, 0}, rows({Vector3d(3, 0, 0)}), 10);
  small.save(dir.file("map.ot"));
  const std::string original = read_bytes(dir.file("map.ot"));
  // Make writes fail part-way: a file size limit below the big map's size.
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  auto* previous = signal(SIGXFSZ, SIG_IGN);
  rlimit low = old;
  low.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &low), 0);
  bool threw = false;
  try {
    surveyed_map().save(dir.file("map.ot"));
  } catch (const MapFileError& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("map.ot"), std::string::npos);
  }
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, previous);
  EXPECT_TRUE(threw);
  EXPECT_EQ(read_bytes(dir.file("map.ot")), original);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(e.path().filename(), "map.ot") << "left behind: " << e.path();
  }
  EXPECT_EQ(files, 1u);
}

TEST(MapClearance, MatchesBruteForceOverOccupiedVoxels) {
  OccupancyMap m(0.5);
  // A 1.5 m cube of occupied voxels around (10, 0, 0), seen from the origin.
  Points cube(27, 3);
  int k = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int l = -1; l <= 1; ++l) cube.row(k++) << 10.25 + 0.5 * i, 0.25 + 0.5 * j, 0.25 + 0.5 * l;
  m.insert_ping({0.25, 0.25, 0.25}, cube, 30);
  // 8 of the voxels fill one 1 m parent cell with equal values, which OctoMap prunes into one leaf.
  ASSERT_EQ(m.num_occupied(), 20u);
  const std::vector<std::uint64_t> keys = expanded(*m.octree(), true);
  ASSERT_EQ(keys.size(), 27u);
  std::vector<Vector3d> centres;
  for (auto k : keys)
    centres.push_back((Eigen::Array3d(double(k >> 32), double((k >> 16) & 0xFFFF), double(k & 0xFFFF)) - 32768 + 0.5).matrix() * 0.5);
  ClearanceOptions opt;
  opt.max_distance_m = 3.0;
  opt.bounds.min = Vector3d(0, -5, -5);
  opt.bounds.max = Vector3d(16, 5, 5);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> ux(0.0, 16.0), uy(-5.0, 5.0);
  Points q(300, 3);
  for (int i = 0; i < 300; ++i) q.row(i) << ux(rng), uy(rng), uy(rng);
  const std::vector<double> d = m.clearance(q, opt);
  for (int i = 0; i < 300; ++i) {
    // Brute force from the query's voxel centre.
    const Vector3d c = ((q.row(i).transpose() / 0.5).array().floor() * 0.5 + 0.25).matrix();
    double best = 1e9;
    for (const auto& v : centres) best = std::min(best, (v - c).norm());
    EXPECT_NEAR(d[static_cast<std::size_t>(i)], std::min(best, 3.0), 1e-4) << q.row(i);
  }
  const auto known = m.clearance(rows({Vector3d(10.25, 0.25, 3.25), Vector3d(10.25, 0.25, 0.25), Vector3d(50, 0, 0)}), opt);
  EXPECT_NEAR(known[0], 2.5, 1e-4);
  EXPECT_NEAR(known[1], 0.0, 1e-6);
  EXPECT_TRUE(std::isnan(known[2]));  // outside the bounds
  // Unknown space as obstacles: brute force over the voxels within max distance.
  ClearanceOptions unk = opt;
  unk.unknown_as_occupied = true;
  for (const Vector3d& p : {Vector3d(5.25, 0.25, 0.25), Vector3d(2.25, 0.25, 0.25), Vector3d(8.75, 0.25, 0.75)}) {
    double best = 3.0;
    for (int i = -6; i <= 6; ++i)
      for (int j = -6; j <= 6; ++j)
        for (int l = -6; l <= 6; ++l) {
          const Vector3d c = p + 0.5 * Vector3d(i, j, l);
          if (state(m, c) != VoxelState::Free) best = std::min(best, (c - p).norm());
        }
    ASSERT_EQ(state(m, p), VoxelState::Free);
    EXPECT_NEAR(m.clearance(rows({p}), unk)[0], best, 1e-4) << p.transpose();
    EXPECT_LT(best, 1.5);
  }
  EXPECT_NEAR(m.clearance(rows({Vector3d(5.25, 0.25, 0.25)}), opt)[0], 3.0, 1e-4);
  // The cache follows the map: new obstacles change the answer.
  m.insert_ping({0.25, 0.25, 0.25}, rows({Vector3d(5.25, 0.25, 1.25)}), 30);
  EXPECT_NEAR(m.clearance(rows({Vector3d(5.25, 0.25, 0.25)}), opt)[0], 1.0, 1e-4);
  EXPECT_THROW(m.clearance(q, ClearanceOptions{0.0}), std::invalid_argument);
}

TEST(MapExport, VoxelsWithProbabilitiesAndSizes) {
  const OccupancyMap& m = surveyed_map();
  const VoxelSet occ = m.occupied_voxels(), fr = m.free_voxels();
  EXPECT_EQ(static_cast<std::size_t>(occ.centers.rows()), m.num_occupied());
  EXPECT_EQ(fr.sizes.size(), m.num_free());
  for (std::size_t i = 0; i < occ.probabilities.size(); ++i) {
    EXPECT_GT(occ.probabilities[i], 0.5);
    EXPECT_EQ(prob(m, occ.centers.row(static_cast<Eigen::Index>(i)).transpose()), occ.probabilities[i]);
  }
  for (double p : fr.probabilities) EXPECT_LE(p, 0.5);
  EXPECT_TRUE(std::any_of(fr.sizes.begin(), fr.sizes.end(), [](double s) { return s > 0.5; })) << "no pruned free nodes";
  for (double s : fr.sizes) EXPECT_NEAR(std::log2(s / 0.5), std::round(std::log2(s / 0.5)), 1e-9);
}

TEST(MapQualityTest, HighOnABoxOnTheSeafloorAndDropsWhenCorrupted) {
  const Scene scene = box_on_seafloor();
  const SonarScan scan = sonar_survey(scene, small_sonar(), survey(40), 3);
  const MapQuality good = map_quality(surveyed_map(), scene, scan);
  EXPECT_GT(good.precision, 0.95);
  EXPECT_GT(good.recall, 0.9);
  EXPECT_GT(good.visible_voxels, 1000u);
  EXPECT_EQ(good.occupied_voxels, expanded(*surveyed_map().octree(), true).size());
  // Clutter in open water lowers precision, not recall.
  OccupancyMap cluttered = surveyed_map();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(0, 40), uy(-10, 10), uz(-5, -1);
  Points junk(600, 3);
  for (int i = 0; i < 600; ++i) junk.row(i) << ux(rng), uy(rng), uz(rng);
  cluttered.insert_ping({20, 0, 30}, junk, 100);
  const MapQuality noisy = map_quality(cluttered, scene, scan);
  EXPECT_LT(noisy.precision, good.precision - 0.1);
  EXPECT_GE(noisy.recall, good.recall - 1e-9);
  // A map of the first half of the survey misses surface the whole survey saw.
  OccupancyMap half(0.5);
  half.insert_scan(sonar_survey(scene, small_sonar(), survey(40).topRows(20), 3));
  EXPECT_LT(map_quality(half, scene, scan).recall, good.recall - 0.2);
  // A map shifted by 2 m fails both.
  SonarScan shifted = scan;
  shifted.endpoints.col(2).array() += 2.0;
  OccupancyMap off(0.5);
  off.insert_scan(shifted);
  const MapQuality bad = map_quality(off, scene, scan);
  EXPECT_LT(bad.precision, 0.3);
  EXPECT_LT(bad.recall, 0.3);
  const MapQuality empty = map_quality(OccupancyMap(0.5), scene, scan);
  EXPECT_TRUE(std::isnan(empty.precision));
  EXPECT_EQ(empty.recall, 0.0);
}

TEST(MapBaseline, InsertScanMatchesRawOctoMapForAnyThreadCount) {
  const SonarScan scan = sonar_survey(box_on_seafloor(), small_sonar(), survey(40), 3);
  OccupancyMap raw_map;
  const double raw = octomap_insert_baseline_s(scan, 0.5, false, &raw_map);
  EXPECT_GT(raw, 0.0);
  const auto expected = leaves(*raw_map.octree());
  ASSERT_GT(expected.size(), 1000u);
  // Same clouds, same tree: serial (insertPointCloud itself) and pipelined key tracing.
  for (std::size_t threads : {1u, 2u, 3u, 5u}) {
    OccupancyMap m(0.5);
    m.insert_scan(scan, false, threads);
    EXPECT_EQ(leaves(*m.octree()), expected) << threads << " threads";
  }
  EXPECT_EQ(leaves(*surveyed_map().octree()), expected);
  OccupancyMap raw_free, ours_free(0.5);
  octomap_insert_baseline_s(scan, 0.5, true, &raw_free);
  ours_free.insert_scan(scan, true, 2);
  EXPECT_EQ(leaves(*ours_free.octree()), leaves(*raw_free.octree()));
}

TEST(MapInsert, AStopCheckEndsTheInsertionAndKeepsTheEarlierPings) {
  // The check runs before every batch of 8 pings; throwing on its third call stops the insertion
  // after 16 pings, for any thread count, with no thread left running (no std::terminate).
  const SonarScan scan = sonar_survey(box_on_seafloor(), small_sonar(), survey(40), 3);
  OccupancyMap prefix(0.5);
  prefix.insert_scan(sonar_survey(box_on_seafloor(), small_sonar(), survey(40).topRows(16), 3));
  ASSERT_GT(leaves(*prefix.octree()).size(), 100u);
  for (std::size_t threads : {1u, 2u, 3u}) {
    OccupancyMap m(0.5);
    int calls = 0;
    const auto stop_third = [&calls] {
      if (++calls == 3) throw std::runtime_error("stop requested");
    };
    EXPECT_THROW(m.insert_scan(scan, false, threads, stop_third), std::runtime_error) << threads << " threads";
    EXPECT_EQ(calls, 3);
    EXPECT_EQ(leaves(*m.octree()), leaves(*prefix.octree())) << threads << " threads";
  }
  // A check that never throws changes nothing.
  OccupancyMap all(0.5);
  int calls = 0;
  all.insert_scan(scan, false, 2, [&calls] { ++calls; });
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(leaves(*all.octree()), leaves(*surveyed_map().octree()));
}

TEST(MapSensorModel, HitMissClampingAndThresholdAreTheConfiguredOnes) {
  SensorModel sm;
  sm.prob_hit = 0.9;
  sm.prob_miss = 0.3;
  sm.clamp_min = 0.2;
  sm.clamp_max = 0.95;
  sm.occupancy_threshold = 0.6;
  OccupancyMap m(0.5, sm);
  const Vector3d o(0.25, 0.25, 0.25), hit(10.25, 0.25, 0.25), mid(5.25, 0.25, 0.25);
  m.insert_ping(o, rows({hit}), 20.0);
  EXPECT_NEAR(prob(m, hit), 0.9, 1e-6);
  EXPECT_NEAR(prob(m, mid), 0.3, 1e-6);
  // A second hit: log-odds add, 2 logit(0.9) -> 0.9878, clamped at 0.95; a second miss:
  // 2 logit(0.3) -> 0.155, clamped at 0.2.
  m.insert_ping(o, rows({hit}), 20.0);
  EXPECT_NEAR(prob(m, hit), 0.95, 1e-6);
  EXPECT_NEAR(prob(m, mid), 0.2, 1e-6);
  EXPECT_EQ(m.sensor_model().prob_hit, 0.9);
  // The threshold decides what a query calls occupied.
  OccupancyMap w(0.5, SensorModel{0.7, 0.4, 0.1192, 0.971, 0.75});
  w.insert_ping(o, rows({hit}), 20.0);
  EXPECT_NEAR(prob(w, hit), 0.7, 1e-6);
  EXPECT_EQ(state(w, hit), VoxelState::Free);
  w.set_sensor_model(SensorModel{});
  EXPECT_EQ(state(w, hit), VoxelState::Occupied);
  // Copies keep the model.
  const OccupancyMap copy(m);
  EXPECT_EQ(copy.sensor_model().clamp_max, 0.95);
  for (const SensorModel& bad : {SensorModel{0.5, 0.4, 0.1, 0.9, 0.5}, SensorModel{0.7, 0.5, 0.1, 0.9, 0.5},
                                 SensorModel{0.7, 0.4, 0.6, 0.9, 0.5}, SensorModel{0.7, 0.4, 0.1, 0.4, 0.5}})
    EXPECT_THROW(OccupancyMap(0.5, bad), std::invalid_argument);
}

/// Log-odds of every full-resolution voxel, by packed key.
std::map<std::uint64_t, float> full_resolution(const octomap::OcTree& t) {
  std::map<std::uint64_t, float> out;
  const unsigned depth = t.getTreeDepth();
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    const int n = 1 << (depth - it.getDepth());
    const octomap::OcTreeKey k = it.getIndexKey();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l)
          out[(std::uint64_t(k[0] + i) << 32) | (std::uint64_t(k[1] + j) << 16) | std::uint64_t(k[2] + l)] = it->getLogOdds();
  }
  return out;
}

TEST(MapBounds, CropKeepsExactlyTheVoxelsCentredInside) {
  const OccupancyMap& full = surveyed_map();
  Aabb b;
  b.min = Vector3d(12.1, -3.3, -7.9);  // not on voxel edges, cuts through pruned free space
  b.max = Vector3d(26.2, 4.6, -3.1);
  OccupancyMap cropped(0.5);
  cropped.set_bounds(b);
  cropped.insert_scan(sonar_survey(box_on_seafloor(), small_sonar(), survey(40), 3));
  const octomap::OcTree& t = *full.octree();
  std::map<std::uint64_t, float> expected;
  for (const auto& [k, v] : full_resolution(t)) {
    const octomap::OcTreeKey key(static_cast<octomap::key_type>(k >> 32), static_cast<octomap::key_type>((k >> 16) & 0xFFFF),
                                 static_cast<octomap::key_type>(k & 0xFFFF));
    const octomap::point3d c = t.keyToCoord(key);
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && c(a) >= b.min[a] && c(a) <= b.max[a];
    if (inside) expected[k] = v;
  }
  ASSERT_GT(expected.size(), 500u);
  const auto got = full_resolution(*cropped.octree());
  std::size_t missing = 0, extra = 0, differ = 0;
  for (const auto& [k, v] : expected) {
    const auto it = got.find(k);
    if (it == got.end()) ++missing;
    else if (it->second != v) ++differ;
  }
  for (const auto& [k, v] : got) extra += expected.count(k) == 0;
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(extra, 0u);
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(cropped.num_occupied(), 0u);
  // Cropping a full map afterwards gives the same voxels; empty bounds lift the limit.
  OccupancyMap later(full);
  later.set_bounds(b);
  EXPECT_EQ(full_resolution(*later.octree()), expected);
  later.set_bounds(Aabb{});
  EXPECT_TRUE(later.bounds().empty());
  Aabb bad;
  bad.min = Vector3d(0, 0, 0);
  bad.max = Vector3d(1, std::numeric_limits<double>::infinity(), 1);
  EXPECT_THROW(later.set_bounds(bad), std::invalid_argument);
}

}  // namespace
}  // namespace riskplan::mapping
