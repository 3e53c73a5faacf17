// The roadmap's clearance and critical waypoints: the dense clearance and occupancy grid (Field)
// built from the octree, and the search for critical waypoints in narrow passages (the medial
// axis of the free space). The model is documented in roadmap.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "riskplan/mapping/occupancy_map.hpp"
#include "roadmap_field.hpp"
#include "text.hpp"

namespace riskplan::mapping::detail {

Field::Field(const OccupancyMap& map, const Aabb& region, double max_distance, bool unknown_as_occupied, bool cautious)
    : max_d_(max_distance) {
  res_ = map.resolution();
  for (int a = 0; a < 3; ++a) {
    lo_[a] = static_cast<long>(std::floor(region.min[a] / res_));
    const long hi = static_cast<long>(std::floor(region.max[a] / res_));
    n_[a] = hi - lo_[a] + 1;
  }
  const double cells = static_cast<double>(n_[0]) * static_cast<double>(n_[1]) * static_cast<double>(n_[2]);
  if (cells > 2e8)
    throw std::invalid_argument("build_roadmap: the mission region spans " + fmt(cells) +
                                " voxels (limit 2e8); use a coarser map or fewer, closer waypoints");
  const std::size_t total = static_cast<std::size_t>(cells);
  prob_.assign(total, std::numeric_limits<float>::quiet_NaN());
  // Occupancy of every cell from one pass over the octree's leaves in the grid's box (a pruned
  // leaf fills the cells it covers): what OccupancyMap::probability() would return per cell.
  const auto tree = map.octree();
  std::vector<std::uint8_t> occupied(total, 0), known(total, 0);
  const octomap::point3d bmin(static_cast<float>((static_cast<double>(lo_[0]) + 0.5) * res_),
                              static_cast<float>((static_cast<double>(lo_[1]) + 0.5) * res_),
                              static_cast<float>((static_cast<double>(lo_[2]) + 0.5) * res_));
  const octomap::point3d bmax(static_cast<float>((static_cast<double>(lo_[0] + n_[0]) - 0.5) * res_),
                              static_cast<float>((static_cast<double>(lo_[1] + n_[1]) - 0.5) * res_),
                              static_cast<float>((static_cast<double>(lo_[2] + n_[2]) - 0.5) * res_));
  for (auto it = tree->begin_leafs_bbx(bmin, bmax), end = tree->end_leafs_bbx(); it != end; ++it) {
    const octomap::point3d c = it.getCoordinate();
    const double half = 0.5 * it.getSize();
    std::array<long, 3> a0, a1;
    for (int a = 0; a < 3; ++a) {
      a0[a] = std::max(0L, std::lround((c(a) - half) / res_) - lo_[a]);
      a1[a] = std::min(n_[a], std::lround((c(a) + half) / res_) - lo_[a]);
    }
    const float pr = static_cast<float>(it->getOccupancy());
    const std::uint8_t occ = tree->isNodeOccupied(*it) ? 1 : 0;
    for (long k = a0[2]; k < a1[2]; ++k)
      for (long j = a0[1]; j < a1[1]; ++j)
        for (long i = a0[0]; i < a1[0]; ++i) {
          const std::size_t q = index(i, j, k);
          prob_[q] = pr;
          occupied[q] = occ;
          known[q] = 1;
        }
  }
  // Distances between voxel centres to the nearest obstacle cell of the grid, clamped at
  // max_distance: an exact Euclidean distance transform (what dynamicEDT3D computes over the
  // same box in OccupancyMap::clearance(), at a fraction of its cost).
  std::vector<std::uint8_t> obstacle(total);
  for (std::size_t q = 0; q < total; ++q) obstacle[q] = occupied[q] | (unknown_as_occupied && !known[q]);
  dist_ = distance_transform(obstacle);
  if (cautious && !unknown_as_occupied) {
    for (std::size_t q = 0; q < total; ++q) obstacle[q] = occupied[q] | !known[q];
    dist_cautious_ = distance_transform(obstacle);
  }
  p_min_ = tree->getClampingThresMin();
  p_threshold_ = tree->getOccupancyThres();
}

std::vector<float> Field::distance_transform(const std::vector<std::uint8_t>& obstacle) const {
  const std::size_t total = obstacle.size();
  constexpr double kFar = 1e20;
  std::vector<double> d(total);
  for (std::size_t q = 0; q < total; ++q) d[q] = obstacle[q] ? 0.0 : kFar;
  const long nmax = std::max({n_[0], n_[1], n_[2]});
  std::vector<double> f(static_cast<std::size_t>(nmax)), out(static_cast<std::size_t>(nmax)), z(static_cast<std::size_t>(nmax) + 1);
  std::vector<long> v(static_cast<std::size_t>(nmax));
  auto pass = [&](long n, std::size_t first, std::size_t stride) {
    for (long i = 0; i < n; ++i) f[static_cast<std::size_t>(i)] = d[first + static_cast<std::size_t>(i) * stride];
    long k = 0;
    v[0] = 0;
    z[0] = -kFar;
    z[1] = kFar;
    for (long q = 1; q < n; ++q) {
      const double fq = f[static_cast<std::size_t>(q)] + static_cast<double>(q) * static_cast<double>(q);
      double sq;
      for (;;) {
        const long p = v[static_cast<std::size_t>(k)];
        sq = (fq - (f[static_cast<std::size_t>(p)] + static_cast<double>(p) * static_cast<double>(p))) / (2.0 * static_cast<double>(q - p));
        if (sq <= z[static_cast<std::size_t>(k)] && k > 0) --k;
        else break;
      }
      if (sq <= z[static_cast<std::size_t>(k)]) {  // k == 0: replace the first parabola
        v[0] = q;
        z[1] = kFar;
        continue;
      }
      ++k;
      v[static_cast<std::size_t>(k)] = q;
      z[static_cast<std::size_t>(k)] = sq;
      z[static_cast<std::size_t>(k) + 1] = kFar;
    }
    k = 0;
    for (long q = 0; q < n; ++q) {
      while (z[static_cast<std::size_t>(k) + 1] < static_cast<double>(q)) ++k;
      const long p = v[static_cast<std::size_t>(k)];
      const double dq = static_cast<double>(q - p);
      out[static_cast<std::size_t>(q)] = std::min(kFar, f[static_cast<std::size_t>(p)] + dq * dq);
    }
    for (long i = 0; i < n; ++i) d[first + static_cast<std::size_t>(i) * stride] = out[static_cast<std::size_t>(i)];
  };
  const std::size_t sx = 1, sy = static_cast<std::size_t>(n_[0]), sz = static_cast<std::size_t>(n_[0] * n_[1]);
  for (long k = 0; k < n_[2]; ++k)
    for (long j = 0; j < n_[1]; ++j) pass(n_[0], static_cast<std::size_t>(k) * sz + static_cast<std::size_t>(j) * sy, sx);
  for (long k = 0; k < n_[2]; ++k)
    for (long i = 0; i < n_[0]; ++i) pass(n_[1], static_cast<std::size_t>(k) * sz + static_cast<std::size_t>(i), sy);
  for (long j = 0; j < n_[1]; ++j)
    for (long i = 0; i < n_[0]; ++i) pass(n_[2], static_cast<std::size_t>(j) * sy + static_cast<std::size_t>(i), sz);
  std::vector<float> dist(total);
  for (std::size_t q = 0; q < total; ++q) dist[q] = static_cast<float>(std::min(std::sqrt(d[q]) * res_, max_d_));
  return dist;
}

namespace {

struct Candidate {
  Eigen::Vector3d p;
  double c;
};

/// Distance along the horizontal unit vector u to the first occupied voxel (field distance below
/// one voxel), up to t_max; inf when none.
double ray_to_obstacle(const Field& field, const Eigen::Vector3d& p, const Eigen::Vector3d& u, double t_max) {
  const double res = field.resolution();
  double t = 0.0;
  while (t <= t_max) {
    const double d = field.distance(p + t * u);
    if (std::isnan(d)) return kInf;
    if (d <= res) return t;
    t += std::max((d - res) / kSqrt3, res / 4.0);
  }
  return kInf;
}

std::vector<Candidate> passage_points(const Field& field, const Aabb& box, const RoadmapOptions& o, std::size_t& tested) {
  const double h = o.critical_grid_m;
  const double need = o.vehicle_radius_m + o.margin_m;
  const double cc = o.critical_clearance_m;
  const double delta = 0.1 * h;
  const std::array<Eigen::Vector3d, 4> axes = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                               Eigen::Vector3d(M_SQRT1_2, M_SQRT1_2, 0), Eigen::Vector3d(M_SQRT1_2, -M_SQRT1_2, 0)};
  auto count = [h](double lo, double hi) { return static_cast<long>(std::floor((hi - lo) / h + 1e-9)) + 1; };
  const long nx = count(box.min.x(), box.max.x()), ny = count(box.min.y(), box.max.y()), nz = count(box.min.z(), box.max.z());
  std::vector<Candidate> out;
  tested = 0;
  for (long k = 0; k < nz; ++k)
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i) {
        const Eigen::Vector3d p(box.min.x() + static_cast<double>(i) * h, box.min.y() + static_cast<double>(j) * h,
                                box.min.z() + static_cast<double>(k) * h);
        ++tested;
        const double c = field.clearance(p);
        if (!(c > need && c < cc)) continue;
        // Only where the map has seen free water (unless unknown space is declared free): a point
        // in unknown space may lie inside a structure whose walls the survey did not see.
        if (o.unknown_space != UnknownSpace::Free && !field.observed_free(p)) continue;
        bool passage = false;
        for (const Eigen::Vector3d& ax : axes) {
          const double cp = field.clearance(p + h * ax), cm = field.clearance(p - h * ax);
          if (std::isnan(cp) || std::isnan(cm)) continue;
          const bool ridge = (c >= cm - 1e-9 && c > cp + delta) || (c >= cp - 1e-9 && c > cm + delta);
          if (!ridge) continue;
          // Obstacles on both sides along this line, within twice the critical clearance.
          const double wp = ray_to_obstacle(field, p, ax, 2.0 * cc), wm = ray_to_obstacle(field, p, -ax, 2.0 * cc);
          if (std::isfinite(wp) && std::isfinite(wm)) {
            passage = true;
            break;
          }
        }
        if (passage) out.push_back({p, c});
      }
  return out;
}

}  // namespace

void add_critical_waypoints(const Field& field, const Aabb& hull, const RoadmapOptions& o, Roadmap& rm) {
  const std::size_t fixed = rm.waypoints.size();
  Aabb box = hull;
  box.min.head<2>() -= Eigen::Vector2d::Constant(o.critical_clearance_m);
  box.max.head<2>() += Eigen::Vector2d::Constant(o.critical_clearance_m);
  std::vector<Candidate> cand = passage_points(field, box, o, rm.stats.candidates);
  rm.stats.passage_points = cand.size();
  // Widest first; ties by position, so the result does not depend on the scan order.
  std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
    if (a.c != b.c) return a.c > b.c;
    for (int k = 0; k < 3; ++k)
      if (a.p[k] != b.p[k]) return a.p[k] < b.p[k];
    return false;
  });
  const double radius = o.critical_suppression_m > 0.0 ? o.critical_suppression_m : o.critical_clearance_m;
  std::vector<Eigen::Vector3d> kept;
  for (const RoadmapWaypoint& w : rm.waypoints) kept.push_back(w.position);
  std::set<std::string> names;
  for (const RoadmapWaypoint& w : rm.waypoints) names.insert(lower(w.name));
  std::size_t counter = 0;
  for (const Candidate& c : cand) {
    if (o.max_critical > 0 && rm.waypoints.size() - fixed >= o.max_critical) break;
    bool suppressed = false;
    for (const Eigen::Vector3d& k : kept)
      if ((k - c.p).norm() < radius) {
        suppressed = true;
        break;
      }
    if (suppressed) continue;
    std::string name;
    do name = "passage_" + std::to_string(++counter);
    while (names.count(name));
    names.insert(name);
    RoadmapWaypoint w;
    w.name = name;
    w.kind = WaypointKind::Critical;
    w.position = c.p;
    w.automatic = true;
    w.clearance_m = std::min(c.c, field.clearance_cap());
    rm.waypoints.push_back(w);
    kept.push_back(c.p);
  }
}

}  // namespace riskplan::mapping::detail
