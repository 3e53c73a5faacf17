#pragma once
// A dense copy of the octree over the planning region: the state of every voxel (unknown, free,
// occupied) and the exact Euclidean distance transform (between voxel centres) to the obstacle
// voxels. It answers the unknown-space part of the collision check and the clearance queries.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/types.hpp"

namespace octomap {
class OcTree;
}

namespace riskplan::motion::detail {

class Grid {
 public:
  enum : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };
  /// Cells aligned with the octree's voxels covering `region` (grown to whole voxels).
  Grid(const octomap::OcTree& tree, const mapping::Aabb& region, bool unknown_is_obstacle);

  double resolution() const { return res_; }
  mapping::Aabb bounds() const;
  std::uint8_t state_at(const Eigen::Vector3i& c) const;  // Unknown outside the grid
  /// Clearance c(p): trilinear distance between voxel centres less half a voxel; NaN outside.
  double clearance(const Eigen::Vector3d& p) const;
  /// Whether an unknown voxel (or space outside the grid) lies within `radius` of p.
  bool unknown_within(const Eigen::Vector3d& p, double radius) const;
  bool contains(const Eigen::Vector3d& p) const;

 private:
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * dims_[1] + static_cast<std::size_t>(j)) * dims_[0] + static_cast<std::size_t>(i);
  }
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims_[0] && j < dims_[1] && k < dims_[2];
  }
  double res_ = 0.5;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero();  // voxel index of cell (0, 0, 0): x in [lo * res, (lo + 1) * res)
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> state_;
  std::vector<float> dist_;  // m
};

}  // namespace riskplan::motion::detail
