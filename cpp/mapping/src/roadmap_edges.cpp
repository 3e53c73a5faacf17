// The roadmap's edges and the collision model: sampling a straight edge through the clearance
// grid, the navigation term (sphere-traced cross-track probes, correlated segments), the map
// term (voxel risk swept by the vehicle's ball), the speed law, and the edge checks of all
// waypoint pairs. The model is documented in roadmap.hpp.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "parallel.hpp"
#include "roadmap_field.hpp"

namespace riskplan::mapping {
namespace detail {

/// Unknown-space risk u for the policy.
double unknown_risk(const RoadmapOptions& o) {
  switch (o.unknown_space) {
    case UnknownSpace::Risk: return o.unknown_probability;
    case UnknownSpace::Free: return 0.0;
    case UnknownSpace::Occupied: return 1.0;
  }
  return o.unknown_probability;
}

namespace {

/// Distance along u from p to the first point where the vehicle would touch an obstacle
/// (clearance below the radius), searched up to t_max by sphere tracing; inf when none.
double probe(const Field& field, const Eigen::Vector3d& p, const Eigen::Vector3d& u, double radius, double t_max) {
  const double min_step = field.resolution() / 8.0;
  double t = 0.0, free_t = 0.0;
  while (t <= t_max) {
    const double c = field.clearance(p + t * u);
    if (!(c >= radius)) {  // blocked, or outside the field (unknown ground truth: count it as blocked)
      // Bisect between the last free and this blocked parameter.
      double a = free_t, b = t;
      for (int it = 0; it < 4 && b - a > 1e-3; ++it) {
        const double m = 0.5 * (a + b);
        const double cm = field.clearance(p + m * u);
        (cm >= radius ? a : b) = m;
      }
      return b;
    }
    free_t = t;
    // The interpolated field is at most sqrt(3)-Lipschitz: this step cannot jump over contact.
    t += std::max((c - radius) / kSqrt3, min_step);
  }
  return kInf;
}

/// Per-sample navigation term: sum over the two cross-track axes of both tails.
double sample_nav_probability(const Field& field, const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double c,
                              const RoadmapOptions& o) {
  const double r = o.vehicle_radius_m;
  const double sigma_max = std::max(o.nav_sigma_m, o.nav_vertical_sigma_m);
  if (!(sigma_max > 0.0)) return 0.0;
  if ((c - r) / kSqrt3 >= kProbeSigmas * sigma_max) return 0.0;
  // Cross-track axes: horizontal h = normalise(z x dir), and w = dir x h.
  Eigen::Vector3d h = Eigen::Vector3d::UnitZ().cross(dir);
  if (h.norm() < 1e-9) h = Eigen::Vector3d::UnitX();
  h.normalize();
  Eigen::Vector3d w = dir.cross(h).normalized();
  double total = 0.0;
  for (const Eigen::Vector3d& axis : {h, w}) {
    const double horiz2 = axis.x() * axis.x() + axis.y() * axis.y();
    const double sigma = std::sqrt(o.nav_sigma_m * o.nav_sigma_m * horiz2 + o.nav_vertical_sigma_m * o.nav_vertical_sigma_m * axis.z() * axis.z());
    if (!(sigma > 0.0)) continue;
    const double t_max = kProbeSigmas * sigma;
    for (double s : {1.0, -1.0}) {
      const double e = probe(field, p, s * axis, r, t_max);
      if (std::isfinite(e)) total += normal_cdf(-e / sigma);
    }
  }
  return std::min(1.0, total);
}

/// The navigation term: samples at arc length i * spacing are grouped into segments of the
/// correlation length; the worst sample of a segment counts for it; segments are independent.
double nav_term(const std::vector<double>& p_nav, double spacing, double correlation_length) {
  double log_free = 0.0, worst = 0.0;
  long segment = -1;
  for (std::size_t i = 0; i < p_nav.size(); ++i) {
    // Sample i at arc length s lies in segment floor(s / L); a sample exactly on a boundary closes
    // the segment before it (an edge of exactly k L has k segments).
    const double s = static_cast<double>(i) * spacing;
    const long seg = std::max(0L, static_cast<long>(std::ceil(s / correlation_length - 1e-9)) - 1);
    if (seg != segment) {
      if (segment >= 0) log_free += std::log1p(-std::min(1.0, worst));
      segment = seg;
      worst = 0.0;
    }
    worst = std::max(worst, p_nav[i]);
  }
  if (segment >= 0) log_free += std::log1p(-std::min(1.0, worst));
  return -std::expm1(log_free);
}

/// The map term: hidden obstacles are met at rate q / hazard_length per metre, q the largest
/// voxel risk the vehicle's ball touches (taken over each interval's two end samples).
double map_term(const std::vector<double>& q, double spacing, double hazard_length) {
  double h = 0.0;
  for (std::size_t i = 0; i + 1 < q.size(); ++i) h += std::max(q[i], q[i + 1]) * spacing;
  if (q.size() == 1) h = 0.0;
  return -std::expm1(-h / hazard_length);
}

double combine(double p_nav, double p_map) { return 1.0 - (1.0 - p_nav) * (1.0 - p_map); }

double speed(double c, const RoadmapOptions& o) {
  const double lo = o.vehicle_radius_m + o.margin_m;
  const double span = o.critical_clearance_m - lo;
  const double f = span > 0.0 ? std::clamp((c - lo) / span, 0.0, 1.0) : 1.0;
  return o.slow_speed_mps + (o.cruise_speed_mps - o.slow_speed_mps) * f;
}

/// Evaluates the straight edge a-b. Returns false when it is not free for the vehicle.
bool evaluate_edge(const Field& field, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const RoadmapOptions& o,
                   double spacing_cap, RoadmapEdge& e) {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  e.length_m = len;
  const std::size_t intervals = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / spacing_cap - 1e-9)));
  const double spacing = len / static_cast<double>(intervals);
  const Eigen::Vector3d dir = len > 0.0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitX();
  const double need = o.vehicle_radius_m + o.margin_m;
  const double u = unknown_risk(o);
  std::vector<double> c(intervals + 1), p_nav(intervals + 1), q(intervals + 1), c_slow(intervals + 1);
  std::vector<std::size_t> unknown;
  double min_c = kInf;
  for (std::size_t i = 0; i <= intervals; ++i) {
    const Eigen::Vector3d p = a + (static_cast<double>(i) * spacing) * dir;
    c[i] = std::min(field.clearance(p), field.clearance_cap());
    if (!(c[i] >= need)) {
      e.min_clearance_m = std::isnan(c[i]) ? 0.0 : c[i];
      e.samples = i + 1;
      return false;
    }
    min_c = std::min(min_c, c[i]);
    c_slow[i] = std::min(c[i], std::max(0.0, field.cautious_clearance(p)));
    double worst = 0.0;
    field.for_ball_voxels(p, o.vehicle_radius_m, [&](std::size_t idx) {
      const float pr = field.probability(idx);
      if (std::isnan(pr)) unknown.push_back(idx);
      worst = std::max(worst, field.voxel_risk(pr, u));
    });
    q[i] = worst;
  }
  for (std::size_t i = 0; i <= intervals; ++i)
    p_nav[i] = sample_nav_probability(field, a + (static_cast<double>(i) * spacing) * dir, dir, c[i], o);
  double time = 0.0;
  for (std::size_t i = 0; i < intervals; ++i) time += spacing / speed(0.5 * (c_slow[i] + c_slow[i + 1]), o);
  std::sort(unknown.begin(), unknown.end());
  unknown.erase(std::unique(unknown.begin(), unknown.end()), unknown.end());
  e.min_clearance_m = min_c;
  e.travel_time_s = time;
  e.samples = intervals + 1;
  e.unknown_voxels = unknown.size();
  e.nav_probability = nav_term(p_nav, spacing, o.nav_correlation_length_m);
  e.map_probability = map_term(q, spacing, o.unknown_hazard_length_m);
  e.collision_probability = combine(e.nav_probability, e.map_probability);
  return true;
}

}  // namespace

void add_edges(const Field& field, const RoadmapOptions& o, Roadmap& rm) {
  const double res = field.resolution();
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < rm.waypoints.size(); ++a)
    for (std::size_t b = a + 1; b < rm.waypoints.size(); ++b)
      if ((rm.waypoints[a].position - rm.waypoints[b].position).norm() <= o.max_edge_length_m) pairs.emplace_back(a, b);
  rm.stats.pairs_tested = pairs.size();
  const double spacing_cap = o.sample_spacing_m > 0.0 ? std::min(o.sample_spacing_m, 0.5 * res) : 0.5 * res;
  std::vector<RoadmapEdge> result(pairs.size());
  std::vector<char> ok(pairs.size(), 0);
  parallel_for(pairs.size(), o.threads, 4, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      RoadmapEdge& e = result[i];
      e.a = pairs[i].first;
      e.b = pairs[i].second;
      ok[i] = evaluate_edge(field, rm.waypoints[e.a].position, rm.waypoints[e.b].position, o, spacing_cap, e) ? 1 : 0;
    }
  });
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (ok[i]) rm.edges.push_back(result[i]);
    else ++rm.stats.edges_blocked;
  }
}

}  // namespace detail

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double collision_probability(const std::vector<double>& clearance_m, double spacing_m, bool two_sided,
                             const std::vector<double>& unknown_q, const RoadmapOptions& options) {
  options.validate();
  if (unknown_q.size() != clearance_m.size())
    throw std::invalid_argument("collision_probability: clearance_m and unknown_q must have the same length");
  if (!(spacing_m > 0.0)) throw std::invalid_argument("collision_probability: spacing_m must be > 0");
  std::vector<double> p_nav(clearance_m.size());
  const double sigma = options.nav_sigma_m;
  for (std::size_t i = 0; i < clearance_m.size(); ++i) {
    const double e = clearance_m[i] - options.vehicle_radius_m;
    if (e <= 0.0) {
      p_nav[i] = 1.0;
    } else if (sigma > 0.0) {
      p_nav[i] = std::min(1.0, (two_sided ? 2.0 : 1.0) * normal_cdf(-e / sigma));
    }
  }
  return detail::combine(detail::nav_term(p_nav, spacing_m, options.nav_correlation_length_m),
                         detail::map_term(unknown_q, spacing_m, options.unknown_hazard_length_m));
}

}  // namespace riskplan::mapping
