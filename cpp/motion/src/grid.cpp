#include "grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <octomap/OcTree.h>

namespace riskplan::motion::detail {
namespace {

// Felzenszwalb & Huttenlocher's 1-D squared distance transform of the n samples f[0], f[stride],
// ... in place ("no obstacle" is a large finite value, so the arithmetic stays finite).
constexpr double kFar = 1e20;
void dt1d(float* f, int n, std::size_t stride, std::vector<double>& g, std::vector<double>& z, std::vector<int>& v) {
  g.resize(n);
  z.resize(n + 1);
  v.resize(n);
  for (int q = 0; q < n; ++q) g[q] = f[q * stride];
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s;
    while (true) {
      const int p = v[k];
      s = ((g[q] + static_cast<double>(q) * q) - (g[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s <= z[k]) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    f[q * stride] = static_cast<float>(std::min(kFar, dq * dq + g[v[k]]));
  }
}

}  // namespace

Grid::Grid(const octomap::OcTree& tree, const mapping::Aabb& region, bool unknown_is_obstacle) : res_(tree.getResolution()) {
  if (region.empty()) throw std::invalid_argument("Refiner: the planning region is empty (an empty map?)");
  for (int a = 0; a < 3; ++a) {
    lo_[a] = static_cast<int>(std::floor(region.min[a] / res_ + 1e-9));
    const int hi = static_cast<int>(std::ceil(region.max[a] / res_ - 1e-9));
    dims_[a] = std::max(1, hi - lo_[a]);
  }
  const std::size_t n = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  if (n > 200'000'000) throw std::invalid_argument("Refiner: the planning region has too many voxels (" + std::to_string(n) + ")");
  state_.assign(n, Unknown);
  // Every leaf of the tree that meets the region marks the cells it covers.
  const octomap::point3d bmin(static_cast<float>((lo_[0] + 0.5) * res_), static_cast<float>((lo_[1] + 0.5) * res_),
                              static_cast<float>((lo_[2] + 0.5) * res_));
  const octomap::point3d bmax(static_cast<float>((lo_[0] + dims_[0] - 0.5) * res_), static_cast<float>((lo_[1] + dims_[1] - 0.5) * res_),
                              static_cast<float>((lo_[2] + dims_[2] - 0.5) * res_));
  for (auto it = tree.begin_leafs_bbx(bmin, bmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const std::uint8_t s = tree.isNodeOccupied(*it) ? Occupied : Free;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    int a0[3], a1[3];
    for (int a = 0; a < 3; ++a) {
      a0[a] = std::max(0, static_cast<int>(std::lround((c(a) - half) / res_)) - lo_[a]);
      a1[a] = std::min(dims_[a], static_cast<int>(std::lround((c(a) + half) / res_)) - lo_[a]);
    }
    for (int k = a0[2]; k < a1[2]; ++k)
      for (int j = a0[1]; j < a1[1]; ++j)
        for (int i = a0[0]; i < a1[0]; ++i) state_[index(i, j, k)] = s;
  }
  // Exact squared EDT (in voxels) to obstacle cells, separable over the three axes.
  dist_.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    const bool obstacle = state_[c] == Occupied || (unknown_is_obstacle && state_[c] == Unknown);
    dist_[c] = obstacle ? 0.0f : static_cast<float>(kFar);
  }
  std::vector<double> d, z;
  std::vector<int> v;
  for (int k = 0; k < dims_[2]; ++k)
    for (int j = 0; j < dims_[1]; ++j) dt1d(&dist_[index(0, j, k)], dims_[0], 1, d, z, v);
  for (int k = 0; k < dims_[2]; ++k)
    for (int i = 0; i < dims_[0]; ++i) dt1d(&dist_[index(i, 0, k)], dims_[1], dims_[0], d, z, v);
  const std::size_t plane = static_cast<std::size_t>(dims_[0]) * dims_[1];
  for (int j = 0; j < dims_[1]; ++j)
    for (int i = 0; i < dims_[0]; ++i) dt1d(&dist_[index(i, j, 0)], dims_[2], plane, d, z, v);
  // Lines without obstacles keep kFar: a distance far beyond any clearance cap.
  for (auto& x : dist_) x = std::sqrt(x) * static_cast<float>(res_);
}

mapping::Aabb Grid::bounds() const {
  mapping::Aabb b;
  b.min = lo_.cast<double>() * res_;
  b.max = (lo_ + dims_).cast<double>() * res_;
  return b;
}

bool Grid::contains(const Eigen::Vector3d& p) const {
  const mapping::Aabb b = bounds();
  return (p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all();
}

std::uint8_t Grid::state_at(const Eigen::Vector3i& c) const {
  const Eigen::Vector3i l = c - lo_;
  return inside(l[0], l[1], l[2]) ? state_[index(l[0], l[1], l[2])] : static_cast<std::uint8_t>(Unknown);
}

double Grid::clearance(const Eigen::Vector3d& p) const {
  if (!contains(p) || !p.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d u = p / res_ - lo_.cast<double>() - Eigen::Vector3d::Constant(0.5);
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double fl = std::floor(u[a]);
    i0[a] = static_cast<int>(fl);
    f[a] = u[a] - fl;
  }
  double acc = 0.0;
  for (int c = 0; c < 8; ++c) {
    int idx[3];
    double w = 1.0;
    for (int a = 0; a < 3; ++a) {
      const int bit = (c >> a) & 1;
      idx[a] = std::clamp(i0[a] + bit, 0, dims_[a] - 1);
      w *= bit ? f[a] : 1.0 - f[a];
    }
    if (w == 0.0) continue;
    const float d = dist_[index(idx[0], idx[1], idx[2])];
    acc += w * static_cast<double>(d);
  }
  return acc - 0.5 * res_;
}

bool Grid::unknown_within(const Eigen::Vector3d& p, double radius) const {
  const double r2 = radius * radius;
  int a0[3], a1[3];
  for (int a = 0; a < 3; ++a) {
    a0[a] = static_cast<int>(std::floor((p[a] - radius) / res_));
    a1[a] = static_cast<int>(std::floor((p[a] + radius) / res_));
  }
  for (int k = a0[2]; k <= a1[2]; ++k)
    for (int j = a0[1]; j <= a1[1]; ++j)
      for (int i = a0[0]; i <= a1[0]; ++i) {
        const int li = i - lo_[0], lj = j - lo_[1], lk = k - lo_[2];
        const bool unknown = !inside(li, lj, lk) || state_[index(li, lj, lk)] == Unknown;
        if (!unknown) continue;
        // Distance from p to the voxel's cube.
        const int c[3] = {i, j, k};
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
          const double lo = c[a] * res_, hi = lo + res_;
          const double e = p[a] < lo ? lo - p[a] : (p[a] > hi ? p[a] - hi : 0.0);
          d2 += e * e;
        }
        if (d2 < r2) return true;
      }
  return false;
}

}  // namespace riskplan::motion::detail
