#pragma once
// Synthetic occupancy maps for the motion tests, and a collision check that does not use FCL or
// the refiner's grid: OctoMap's own search() over the voxels around a point.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <unistd.h>
#include <string>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "riskplan/mapping/occupancy_map.hpp"
#include "riskplan/motion/trajectory.hpp"

namespace riskplan::motion::test {

enum class Cell { Unknown, Free, Occupied };

/// A map of resolution `res` over [lo, hi): every voxel centre c gets classify(c).
inline mapping::OccupancyMap make_map(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double res,
                                      const std::function<Cell(const Eigen::Vector3d&)>& classify, const std::string& name) {
  octomap::OcTree tree(res);
  for (double x = lo.x() + res / 2; x < hi.x(); x += res)
    for (double y = lo.y() + res / 2; y < hi.y(); y += res)
      for (double z = lo.z() + res / 2; z < hi.z(); z += res) {
        const Cell c = classify({x, y, z});
        if (c == Cell::Unknown) continue;
        octomap::OcTreeNode* n = tree.updateNode(octomap::point3d(x, y, z), c == Cell::Occupied);
        n->setLogOdds(c == Cell::Occupied ? tree.getClampingThresMaxLog() : tree.getClampingThresMinLog());
      }
  tree.updateInnerOccupancy();
  // Per process: ctest runs each test in its own process, two at a time, and several checkouts
  // may run their suites at once; a shared file name let one process read another's partial
  // write or find the file already removed (Refiner tests failed now and then under load).
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("riskplan_motion_" + name + "_" + std::to_string(::getpid()) + ".bt")).string();
  tree.writeBinary(path);
  auto map = mapping::OccupancyMap::load(path);
  std::remove(path.c_str());
  return map;
}

/// Whether a sphere of radius r at p touches an occupied voxel (or, with unknown_is_obstacle, a
/// voxel the tree has no node for), by OctoMap's search over the voxels of its bounding cube.
inline bool sphere_hits(const octomap::OcTree& tree, const Eigen::Vector3d& p, double r, bool unknown_is_obstacle) {
  const double res = tree.getResolution();
  for (double x = std::floor((p.x() - r) / res); x <= std::floor((p.x() + r) / res); x += 1)
    for (double y = std::floor((p.y() - r) / res); y <= std::floor((p.y() + r) / res); y += 1)
      for (double z = std::floor((p.z() - r) / res); z <= std::floor((p.z() + r) / res); z += 1) {
        const Eigen::Vector3d lo(x * res, y * res, z * res);
        const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(res);
        const Eigen::Vector3d q = p.cwiseMax(lo).cwiseMin(hi);
        if ((q - p).norm() >= r) continue;
        const Eigen::Vector3d c = lo + Eigen::Vector3d::Constant(res / 2);
        const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
        if (n == nullptr ? unknown_is_obstacle : tree.isNodeOccupied(n)) return true;
      }
  return false;
}

/// Checks every sample of a trajectory and points along the segments between samples, res/4
/// apart. Returns the first colliding point's description, or "".
inline std::string first_collision(const octomap::OcTree& tree, const Trajectory& tr, double r, bool unknown_is_obstacle) {
  const double step = tree.getResolution() / 4;
  for (Eigen::Index i = 0; i < tr.position.rows(); ++i) {
    const Eigen::Vector3d a = tr.position.row(i).transpose();
    const Eigen::Vector3d b = i + 1 < tr.position.rows() ? Eigen::Vector3d(tr.position.row(i + 1).transpose()) : a;
    const int m = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int k = 0; k < m; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / m);
      if (sphere_hits(tree, p, r, unknown_is_obstacle))
        return "sample " + std::to_string(i) + " (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
    }
  }
  return "";
}

}  // namespace riskplan::motion::test
