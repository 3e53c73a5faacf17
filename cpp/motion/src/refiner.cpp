// Plan refinement: FCL collision checks against the octree, OMPL move queries with a per-query
// seed, helices and stations, and the timed trajectory (see refiner.hpp).
#include "riskplan/motion/refiner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <sstream>

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "grid.hpp"
#include "riskplan/mapping/occupancy_map.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace riskplan::motion {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(double x) {
  std::ostringstream os;
  os.precision(6);
  os << x;
  return os.str();
}
std::string fmt_point(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os.precision(4);
  os << '(' << p[0] << ", " << p[1] << ", " << p[2] << ')';
  return os.str();
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxCapsule = 2.0;
constexpr std::size_t kBitStarIterationsPerIteration = 20;  // see RefineOptions::max_iterations  // longest capsule piece (m): keeps its bounding box tight

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
std::uint64_t hash_str(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

// Serializes OMPL queries: they reseed OMPL's process-wide seed generator.
std::mutex& ompl_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

const char* to_string(PlannerKind k) {
  switch (k) {
    case PlannerKind::RRTConnect: return "rrt_connect";
    case PlannerKind::RRTstar: return "rrt_star";
    case PlannerKind::InformedRRTstar: return "informed_rrt_star";
    case PlannerKind::BITstar: return "bit_star";
  }
  return "?";
}

PlannerKind planner_kind(const std::string& name) {
  for (PlannerKind k : {PlannerKind::RRTConnect, PlannerKind::RRTstar, PlannerKind::InformedRRTstar, PlannerKind::BITstar})
    if (name == to_string(k)) return k;
  throw std::invalid_argument("planner: expected one of rrt_connect, rrt_star, informed_rrt_star, bit_star, got '" + name + "'");
}

const char* to_string(UnknownSpace u) { return u == UnknownSpace::Obstacle ? "obstacle" : "free"; }

const char* to_string(ActionSpec::Kind k) {
  switch (k) {
    case ActionSpec::Kind::Move: return "move";
    case ActionSpec::Kind::Helix: return "helix";
    case ActionSpec::Kind::Station: return "station";
  }
  return "?";
}

void RefineOptions::validate() const {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("RefineOptions.") + name + ": expected a finite value > 0, got " + fmt(v));
  };
  pos(vehicle_radius_m, "vehicle_radius_m");
  pos(time_limit_s, "time_limit_s");
  pos(max_clearance_m, "max_clearance_m");
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m))
    throw std::invalid_argument("RefineOptions.margin_m: expected a finite value >= 0, got " + fmt(margin_m));
  if (max_iterations < 1) throw std::invalid_argument("RefineOptions.max_iterations: expected at least 1");
  if (!(helix_max_expansion_m >= 0.0) || !std::isfinite(helix_max_expansion_m))
    throw std::invalid_argument("RefineOptions.helix_max_expansion_m: expected a finite value >= 0, got " + fmt(helix_max_expansion_m));
  TimingOptions t = timing;
  t.free_clearance_m = collision_radius_m();
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("RefineOptions.timing: ") + e.what());
  }
}

void HelixSpec::validate() const {
  if (!center.allFinite()) throw std::invalid_argument("HelixSpec.center: expected finite coordinates");
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) throw std::invalid_argument("HelixSpec.radius_m: expected > 0, got " + fmt(radius_m));
  if (!(turns > 0.0) || !std::isfinite(turns)) throw std::invalid_argument("HelixSpec.turns: expected > 0, got " + fmt(turns));
  if (!std::isfinite(dz_m)) throw std::invalid_argument("HelixSpec.dz_m: expected a finite value");
  if (points < 2 || points > kMaxHelixPoints)
    throw std::invalid_argument("HelixSpec.points: expected 2 to " + std::to_string(kMaxHelixPoints) + " vertices, got " +
                                std::to_string(points));
  if (!std::isfinite(start_angle_rad)) throw std::invalid_argument("HelixSpec.start_angle_rad: expected a finite value");
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) throw std::invalid_argument("HelixSpec.speed_mps: expected > 0, got " + fmt(speed_mps));
}

Eigen::Vector3d HelixSpec::point(double u) const {
  const double a = 2.0 * kPi * turns * u + start_angle_rad;
  return {center[0] + radius_m * std::cos(a), center[1] + radius_m * std::sin(a), center[2] + u * dz_m};
}

Points HelixSpec::vertices() const {
  validate();
  Points p(points, 3);
  for (int i = 0; i < points; ++i) p.row(i) = point(static_cast<double>(i) / (points - 1)).transpose();
  return p;
}

double HelixSpec::length_m() const {
  return turns * std::sqrt((dz_m / turns) * (dz_m / turns) + (2.0 * kPi * radius_m) * (2.0 * kPi * radius_m));
}

ActionSpec ActionSpec::move(std::string name, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double speed_mps) {
  ActionSpec a;
  a.kind = Kind::Move;
  a.name = std::move(name);
  a.from = from;
  a.to = to;
  a.speed_mps = speed_mps;
  return a;
}
ActionSpec ActionSpec::inspect_helix(std::string name, const HelixSpec& helix) {
  ActionSpec a;
  a.kind = Kind::Helix;
  a.name = std::move(name);
  a.helix = helix;
  return a;
}
ActionSpec ActionSpec::inspect_station(std::string name, const Eigen::Vector3d& position, double dwell_s) {
  ActionSpec a;
  a.kind = Kind::Station;
  a.name = std::move(name);
  a.to = position;
  a.dwell_s = dwell_s;
  return a;
}
Eigen::Vector3d ActionSpec::start() const {
  switch (kind) {
    case Kind::Move: return from;
    case Kind::Helix: return helix.point(0.0);
    case Kind::Station: return to;
  }
  return from;
}
Eigen::Vector3d ActionSpec::end() const { return kind == Kind::Move ? to : start(); }

// ---------------------------------------------------------------------------------------------

struct Refiner::Impl {
  RefineOptions o;
  double R = 0.5;           // collision radius
  double spacing = 0.0625;  // unknown-space check spacing along motions
  std::shared_ptr<const octomap::OcTree> octree;
  std::shared_ptr<fcl::OcTreed> fcl_tree;
  std::unique_ptr<fcl::CollisionObjectd> tree_obj;
  std::unique_ptr<detail::Grid> grid;
  mapping::Aabb bounds;
  double setup_s = 0.0;

  bool fcl_free(const std::shared_ptr<fcl::CollisionGeometryd>& g, const fcl::Transform3d& tf) const {
    fcl::CollisionObjectd obj(g, tf);
    fcl::CollisionRequestd req;  // one contact is enough
    fcl::CollisionResultd res;
    fcl::collide(tree_obj.get(), &obj, req, res);
    return !res.isCollision();
  }
  bool in_bounds(const Eigen::Vector3d& p) const {
    return p.allFinite() && (p.array() >= bounds.min.array()).all() && (p.array() <= bounds.max.array()).all();
  }
  bool sphere_free(const Eigen::Vector3d& p, double r) const {
    if (!in_bounds(p)) return false;
    if (o.unknown_space == UnknownSpace::Obstacle && grid->unknown_within(p, r)) return false;
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = p;
    return fcl_free(std::make_shared<fcl::Sphered>(r), tf);
  }
  // The sphere of radius r swept from a to b: capsules for the octree, inflated spheres for unknown space.
  bool capsule_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const {
    if (!in_bounds(a) || !in_bounds(b)) return false;
    const double len = (b - a).norm();
    if (len < 1e-9) return sphere_free(a, r);
    if (o.unknown_space == UnknownSpace::Obstacle) {
      const int m = std::max(1, static_cast<int>(std::ceil(len / spacing)));
      const double h = 0.5 * len / m;
      for (int i = 0; i <= m; ++i)
        if (grid->unknown_within(a + (b - a) * (static_cast<double>(i) / m), r + h)) return false;
    }
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / kMaxCapsule)));
    const Eigen::Vector3d dir = (b - a) / len;
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir);
    const double pl = len / pieces;
    auto cap = std::make_shared<fcl::Capsuled>(r, pl);
    for (int i = 0; i < pieces; ++i) {
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = q.toRotationMatrix();
      tf.translation() = a + dir * (pl * (i + 0.5));
      if (!fcl_free(cap, tf)) return false;
    }
    return true;
  }
  bool polyline_free(const std::vector<Eigen::Vector3d>& p) const {
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
      if (!capsule_free(p[i], p[i + 1], R)) return false;
    return p.size() != 1 || sphere_free(p[0], R);
  }
  std::string why(const Eigen::Vector3d& p) const {
    if (!p.allFinite()) return "not a finite point";
    if (!in_bounds(p))
      return "outside the planning region " + fmt_point(bounds.min) + " - " + fmt_point(bounds.max);
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = p;
    if (!fcl_free(std::make_shared<fcl::Sphered>(R), tf))
      return "an occupied voxel lies within the vehicle radius + margin (" + fmt(R) + " m)";
    if (o.unknown_space == UnknownSpace::Obstacle && grid->unknown_within(p, R))
      return "a voxel the map has never observed lies within the vehicle radius + margin (" + fmt(R) +
             " m; unknown space counts as an obstacle)";
    return "";
  }
  double clearance(const Eigen::Vector3d& p) const {
    const double c = grid->clearance(p);
    return std::isnan(c) ? c : std::min(c, o.max_clearance_m);
  }

  // One OMPL query from a to b; empty when no exact solution was found.
  std::vector<Eigen::Vector3d> plan(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::uint64_t seed, ActionReport& rep) const;
};

namespace {

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const Refiner::Impl& impl) : ob::StateValidityChecker(si), impl_(impl) {}
  bool isValid(const ob::State* s) const override {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return impl_.sphere_free({v[0], v[1], v[2]}, impl_.R);
  }

 private:
  const Refiner::Impl& impl_;
};

class Motion : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, const Refiner::Impl& impl) : ob::MotionValidator(si), impl_(impl) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = impl_.capsule_free(vec(s1), vec(s2), impl_.R);
    if (ok) ++valid_;
    else ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    // The last free point, at the unknown-space spacing.
    const Eigen::Vector3d a = vec(s1), b = vec(s2);
    const double len = (b - a).norm();
    const int m = std::max(1, static_cast<int>(std::ceil(len / impl_.spacing)));
    double t_ok = 0.0;
    for (int i = 1; i <= m; ++i) {
      const double t = static_cast<double>(i) / m;
      if (!impl_.capsule_free(a, a + (b - a) * t, impl_.R)) break;
      t_ok = t;
    }
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, t_ok, last_valid.first);
    last_valid.second = t_ok;
    return false;
  }

 private:
  static Eigen::Vector3d vec(const ob::State* s) {
    const auto* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return {v[0], v[1], v[2]};
  }
  const Refiner::Impl& impl_;
};

}  // namespace

std::vector<Eigen::Vector3d> Refiner::Impl::plan(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::uint64_t seed,
                                                 ActionReport& rep) const {
  std::lock_guard<std::mutex> lock(ompl_mutex());
  const ompl::msg::LogLevel saved = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  struct Restore {
    ompl::msg::LogLevel l;
    ~Restore() { ompl::msg::setLogLevel(l); }
  } restore{saved};
  // Every OMPL RNG made from here on draws its seed from the reseeded generator, in the fixed
  // order this query creates them.
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967291ull) + 1u);
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds rb(3);
  for (int k = 0; k < 3; ++k) {
    rb.setLow(k, bounds.min[k]);
    rb.setHigh(k, bounds.max[k]);
  }
  space->setBounds(rb);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity>(si, *this));
  si->setMotionValidator(std::make_shared<Motion>(si, *this));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::RealVectorStateSpace> s(space), g(space);
  for (int k = 0; k < 3; ++k) {
    s[k] = a[k];
    g[k] = b[k];
  }
  pdef->setStartAndGoalStates(s, g);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  // An optimizing planner may stop early once within 1% of the straight-line lower bound.
  objective->setCostThreshold(ob::Cost(1.01 * (b - a).norm()));
  pdef->setOptimizationObjective(objective);
  ob::PlannerPtr planner;
  switch (o.planner) {
    case PlannerKind::RRTConnect: planner = std::make_shared<og::RRTConnect>(si); break;
    case PlannerKind::RRTstar: planner = std::make_shared<og::RRTstar>(si); break;
    case PlannerKind::InformedRRTstar: planner = std::make_shared<og::InformedRRTstar>(si); break;
    case PlannerKind::BITstar: planner = std::make_shared<og::BITstar>(si); break;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto t0 = Clock::now();
  std::size_t iterations = 0;
  bool timed_out = false;
  const bool optimizing = o.planner != PlannerKind::RRTConnect;
  const std::size_t max_it = o.max_iterations;
  const double limit = o.time_limit_s;
  // The optimizing planners count their own iterations (deterministic, unlike the clock).
  std::function<std::size_t()> planner_iterations = [&iterations]() { return ++iterations; };
  if (auto* rrt = dynamic_cast<og::RRTstar*>(planner.get())) planner_iterations = [rrt]() { return std::size_t{rrt->numIterations()}; };
  // BIT*'s iterations are single edges taken from its queue, far cheaper than an RRT* sample.
  if (auto* bit = dynamic_cast<og::BITstar*>(planner.get()))
    planner_iterations = [bit]() { return std::size_t{bit->numIterations()} / kBitStarIterationsPerIteration; };
  ob::PlannerTerminationCondition ptc([&]() {
    if (since(t0) >= limit) {
      timed_out = true;
      return true;
    }
    return optimizing && planner_iterations() >= max_it;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  rep.hit_time_limit = timed_out;
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) return {};
  auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
  og::PathGeometric p(*path);
  if (o.simplify) {
    og::PathSimplifier simp(si);
    simp.reduceVertices(p);
    simp.shortcutPath(p);
    simp.reduceVertices(p);
  }
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < p.getStateCount(); ++i) {
    const auto* v = p.getState(i)->as<ob::RealVectorStateSpace::StateType>()->values;
    out.emplace_back(v[0], v[1], v[2]);
  }
  // OMPL's path starts and ends at the query's states; pin them exactly.
  if (!out.empty()) {
    out.front() = a;
    out.back() = b;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

Refiner::Refiner(const mapping::OccupancyMap& map, const RefineOptions& options) : impl_(std::make_unique<Impl>()) {
  const auto t0 = Clock::now();
  options.validate();
  Impl& m = *impl_;
  m.o = options;
  m.o.timing.free_clearance_m = options.collision_radius_m();
  m.R = options.collision_radius_m();
  m.octree = map.octree();
  if (!m.octree || m.octree->size() == 0) throw std::invalid_argument("Refiner: the map is empty");
  const double res = m.octree->getResolution();
  m.spacing = res / 8.0;
  mapping::Aabb region = map.known_bounds();
  if (region.empty()) throw std::invalid_argument("Refiner: the map has no known voxels");
  if (!options.bounds.empty()) {
    region.min = region.min.cwiseMax(options.bounds.min);
    region.max = region.max.cwiseMin(options.bounds.max);
    if (region.empty()) throw std::invalid_argument("RefineOptions.bounds: does not overlap the map's known space");
  }
  m.bounds = region;
  // The grid reaches one clearance cap beyond the region so the distance field sees obstacles there.
  mapping::Aabb grid_region = region;
  grid_region.min.array() -= options.max_clearance_m + res;
  grid_region.max.array() += options.max_clearance_m + res;
  m.grid = std::make_unique<detail::Grid>(*m.octree, grid_region, options.unknown_space == UnknownSpace::Obstacle);
  m.fcl_tree = std::make_shared<fcl::OcTreed>(m.octree);
  m.tree_obj = std::make_unique<fcl::CollisionObjectd>(m.fcl_tree, fcl::Transform3d::Identity());
  m.setup_s = since(t0);
}

Refiner::~Refiner() = default;
Refiner::Refiner(Refiner&&) noexcept = default;
Refiner& Refiner::operator=(Refiner&&) noexcept = default;

const RefineOptions& Refiner::options() const { return impl_->o; }
double Refiner::setup_s() const { return impl_->setup_s; }
mapping::Aabb Refiner::bounds() const { return impl_->bounds; }

std::vector<bool> Refiner::is_free(const PointsRef& points) const {
  std::vector<bool> out(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) out[i] = impl_->sphere_free(points.row(i).transpose(), impl_->R);
  return out;
}

bool Refiner::segment_free(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const { return impl_->capsule_free(a, b, impl_->R); }

std::vector<double> Refiner::clearance(const PointsRef& points) const {
  std::vector<double> out(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) out[i] = impl_->clearance(points.row(i).transpose());
  return out;
}

std::string Refiner::why_blocked(const Eigen::Vector3d& p) const { return impl_->why(p); }

PlanResult Refiner::refine_plan(const std::string& plan_id, const std::vector<ActionSpec>& actions) const {
  const auto t_plan = Clock::now();
  const Impl& m = *impl_;
  PlanResult res;
  res.plan_id = plan_id;
  if (actions.empty()) throw std::invalid_argument("refine_plan: plan '" + plan_id + "' has no actions");
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const ActionSpec& a = actions[i];
    if (a.kind == ActionSpec::Kind::Helix) {
      try {
        a.helix.validate();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("refine_plan: action " + std::to_string(i) + " (" + a.name + "): " + e.what());
      }
    }
    if (!a.start().allFinite() || !a.end().allFinite())
      throw std::invalid_argument("refine_plan: action " + std::to_string(i) + " (" + a.name + ") has non-finite positions");
    if (a.kind == ActionSpec::Kind::Station && !(a.dwell_s >= 0.0))
      throw std::invalid_argument("refine_plan: action " + std::to_string(i) + " (" + a.name + "): dwell_s must be >= 0");
    if (i > 0 && (a.start() - actions[i - 1].end()).norm() > 1e-6)
      throw std::invalid_argument("refine_plan: action " + std::to_string(i) + " (" + a.name + ") starts at " + fmt_point(a.start()) +
                                  ", not where action " + std::to_string(i - 1) + " (" + actions[i - 1].name + ") ends, " +
                                  fmt_point(actions[i - 1].end()));
  }
  const std::uint64_t plan_seed = splitmix(m.o.seed ^ splitmix(hash_str(plan_id)));
  // Refines a move from p to q; fills rep; returns the path or empty with rep.reason.
  auto move_path = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, std::uint64_t seed, ActionReport& rep,
                       const std::string& what) -> std::vector<Eigen::Vector3d> {
    if ((q - p).norm() < 1e-9) {
      rep.method = rep.method.empty() ? "straight" : rep.method;
      return {p};
    }
    if (m.o.try_straight_line && m.capsule_free(p, q, m.R)) {
      if (rep.method.empty()) rep.method = "straight";
      return {p, q};
    }
    std::vector<Eigen::Vector3d> path = m.plan(p, q, seed, rep);
    rep.method = to_string(m.o.planner);
    if (path.empty()) {
      rep.reason = "no path found " + what + " from " + fmt_point(p) + " to " + fmt_point(q) +
                   (rep.hit_time_limit ? " within the time budget of " + fmt(m.o.time_limit_s) + " s"
                                       : " within " + std::to_string(m.o.max_iterations) + " iterations");
      return {};
    }
    if (!m.polyline_free(path)) {  // OMPL's own checks are ours; this would be a bug
      rep.reason = "the planned path " + what + " failed its validation";
      return {};
    }
    return path;
  };

  // Runs of the trajectory: consecutive motions are one run; a station ends a run (stop + hold).
  std::vector<PathRun> runs(1);
  auto append = [&](const std::vector<Eigen::Vector3d>& path, std::int32_t action, double speed) {
    PathRun& run = runs.back();
    for (std::size_t k = 0; k < path.size(); ++k) {
      if (run.vertices.empty()) {
        run.vertices.push_back(path[k]);
        continue;
      }
      if (k == 0 && (path[0] - run.vertices.back()).norm() < 1e-9) continue;
      run.vertices.push_back(path[k]);
      run.segment_action.push_back(action);
      run.segment_speed_mps.push_back(speed);
    }
  };
  const double vmax = m.o.timing.max_speed_mps;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const auto t0 = Clock::now();
    const ActionSpec& a = actions[i];
    ActionReport rep;
    rep.index = i;
    rep.name = a.name;
    rep.kind = a.kind;
    const std::uint64_t seed = splitmix(plan_seed + 0x1000 * (i + 1));
    std::vector<Eigen::Vector3d> path;
    const std::string start_why = m.why(a.start());
    if (!start_why.empty()) {
      rep.reason = std::string(i == 0 ? "the plan's start " : "its start ") + fmt_point(a.start()) + " is not free: " + start_why;
    } else if (a.kind == ActionSpec::Kind::Move) {
      const std::string target_why = m.why(a.to);
      rep.straight_length_m = (a.to - a.from).norm();
      if (!target_why.empty()) rep.reason = "its target " + fmt_point(a.to) + " is not free: " + target_why;
      else path = move_path(a.from, a.to, seed, rep, "");
      if (!path.empty()) append(path, static_cast<std::int32_t>(i), a.speed_mps > 0.0 ? std::min(a.speed_mps, vmax) : vmax);
    } else if (a.kind == ActionSpec::Kind::Helix) {
      rep.method = "helix";
      rep.straight_length_m = a.helix.length_m();
      // The nominal helix, else (when it is not free) the same helix pushed outwards in steps of
      // half a voxel up to helix_max_expansion_m, entered radially from the inspection waypoint.
      const double step = 0.5 * m.octree->getResolution();
      const int max_k = static_cast<int>(std::floor(m.o.helix_max_expansion_m / step + 1e-9));
      std::vector<Eigen::Vector3d> h;
      std::string first_reason;
      for (int k = 0; k <= max_k; ++k) {
        HelixSpec hs = a.helix;
        hs.radius_m += k * step;
        const Points hv = hs.vertices();
        std::vector<Eigen::Vector3d> cand;
        if (k > 0) cand.push_back(a.helix.point(0.0));
        for (Eigen::Index j = 0; j < hv.rows(); ++j) cand.push_back(hv.row(j).transpose());
        std::string why_not;
        for (std::size_t j = 0; j < cand.size() && why_not.empty(); ++j) {
          const std::string w = m.why(cand[j]);
          if (!w.empty()) why_not = "helix vertex " + std::to_string(j) + " " + fmt_point(cand[j]) + " is not free: " + w;
          else if (j + 1 < cand.size() && !m.capsule_free(cand[j], cand[j + 1], m.R))
            why_not = "the helix between vertices " + std::to_string(j) + " and " + std::to_string(j + 1) + " " + fmt_point(cand[j]) +
                      " - " + fmt_point(cand[j + 1]) + " is not free";
        }
        if (why_not.empty()) {
          h = cand;
          if (k > 0) {
            rep.method = "helix r=" + fmt(hs.radius_m);
            rep.helix_radius_m = hs.radius_m;
          } else {
            rep.helix_radius_m = hs.radius_m;
          }
          break;
        }
        if (k == 0) first_reason = why_not;
      }
      if (h.empty()) {
        rep.reason = first_reason + (max_k > 0 ? " (nor with the radius enlarged by up to " + fmt(max_k * step) + " m)" : "");
      } else {
        // Back from the helix's end to its entry point (the inspection waypoint).
        ActionReport back;
        back.method = "helix";
        std::vector<Eigen::Vector3d> ret = move_path(h.back(), h.front(), seed + 1, back, "back to the helix's entry point");
        rep.hit_time_limit = back.hit_time_limit;
        if (ret.empty()) {
          rep.reason = back.reason;
        } else {
          if (back.method != "helix" && back.method != "straight") rep.method += "+" + back.method;
          path = h;
          path.insert(path.end(), ret.begin() + 1, ret.end());
          const double v = std::min(a.helix.speed_mps, vmax);
          append(path, static_cast<std::int32_t>(i), v);
          rep.straight_length_m += (h.back() - h.front()).norm();
        }
      }
    } else {  // Station
      rep.method = "station";
      path = {a.to};
      append(path, static_cast<std::int32_t>(i), vmax);
      runs.back().hold_s = a.dwell_s;
      runs.back().hold_action = static_cast<std::int32_t>(i);
      PathRun next;
      next.vertices.push_back(a.to);
      runs.push_back(next);
    }
    rep.planning_s = since(t0);
    rep.ok = rep.reason.empty();
    rep.path = path;
    rep.vertices = path.size();
    for (std::size_t k = 0; k + 1 < path.size(); ++k) rep.path_length_m += (path[k + 1] - path[k]).norm();
    res.actions.push_back(rep);
    if (!rep.ok) {
      res.failed_action = static_cast<long>(i);
      res.reason = "action " + std::to_string(i) + " (" + a.name + "): " + rep.reason;
      res.refine_s = since(t_plan);
      return res;
    }
  }
  // Blends: check each against the map; shrink those that are not free.
  const auto t_timing = Clock::now();
  const double res_m = m.octree->getResolution();
  for (PathRun& run : runs) {
    const std::size_t n = run.vertices.size();
    if (n < 3) continue;
    run.corner_radius_m.assign(n - 2, m.o.timing.corner_radius_m);
    for (int attempt = 0; attempt < 12; ++attempt) {
      const BlendedPath bp = blend_run(run, m.o.timing);
      bool changed = false;
      for (std::size_t k = 0; k + 2 < n; ++k) {
        const auto [first, last] = bp.blend_range[k];
        if (first > last) continue;
        bool ok = true;
        for (std::size_t j = first; j < last && ok; ++j) {
          const double c = (bp.points[j + 1] - bp.points[j]).norm();
          const double kappa = std::max(bp.curvature[j], bp.curvature[j + 1]);
          ok = m.capsule_free(bp.points[j], bp.points[j + 1], m.R + kappa * c * c / 8.0 + 1e-9);
        }
        if (!ok) {
          double& r = run.corner_radius_m[k];
          const double used = 0.5 * (bp.s[last] - bp.s[first]);  // about the blend distance d
          r = std::min(r, used) * 0.5;
          if (r < res_m / 8.0) r = 0.0;
          changed = true;
          ++res.blends_reduced;
        }
      }
      if (!changed) break;
    }
  }
  // A last run that is only the point after a final station: drop it.
  if (runs.size() > 1 && runs.back().vertices.size() == 1 && runs.back().hold_s == 0.0) runs.pop_back();
  const ClearanceFn cl = [&m](const Points& p) {
    std::vector<double> c(static_cast<std::size_t>(p.rows()));
    for (Eigen::Index i = 0; i < p.rows(); ++i) c[i] = m.clearance(p.row(i).transpose());
    return c;
  };
  res.trajectory = time_parameterize(runs, m.o.timing, cl, plan_id);
  for (const ActionSpec& a : actions) res.trajectory.action_names.push_back(a.name);
  res.timing_s = since(t_timing);
  // A negative clearance means the trajectory passes through a voxel the distance field calls
  // occupied although the collision checks found it free: the map disagrees with itself (a
  // corrupt map). Never report such a plan as refined.
  if (res.trajectory.min_clearance_m < 0.0) {
    const Trajectory& tr = res.trajectory;
    std::size_t worst = 0;
    double worst_c = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < tr.size(); ++k) {
      const double c = m.clearance(tr.position.row(static_cast<Eigen::Index>(k)).transpose());
      if (c < worst_c) {
        worst_c = c;
        worst = k;
      }
    }
    const auto action = static_cast<std::size_t>(tr.size() > 0 ? tr.action[worst] : 0);
    res.failed_action = static_cast<long>(action);
    res.reason = "action " + std::to_string(action) + " (" + actions[action].name + "): the trajectory's clearance is " +
                 fmt(tr.min_clearance_m) + " m (near " + fmt_point(tr.position.row(static_cast<Eigen::Index>(worst)).transpose()) +
                 "): it passes through a voxel the distance field finds occupied and the collision checks free "
                 "(an inconsistent or corrupt map)";
    res.trajectory = Trajectory{};
    res.refine_s = since(t_plan);
    return res;
  }
  res.ok = true;
  res.refine_s = since(t_plan);
  return res;
}

}  // namespace riskplan::motion
