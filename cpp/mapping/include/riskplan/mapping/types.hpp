#pragma once
/// @file
/// Shared value types of riskplan::mapping: point sets as row-major (N, 3) Eigen matrices (the
/// layout of a C-contiguous NumPy float64 array, so the bindings map them without copies).

#include <limits>

#include <Eigen/Core>

namespace riskplan::mapping {

/// N points (or directions) in metres, one per row, world frame (x east/forward, y, z up).
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// A read-only view of an (N, 3) point set.
using PointsRef = Eigen::Ref<const Points>;

/// An axis-aligned box; empty when min > max in any coordinate.
struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return (min.array() > max.array()).any(); }
  void extend(const Eigen::Vector3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
};

}  // namespace riskplan::mapping
