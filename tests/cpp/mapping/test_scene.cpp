// Ray-primitive intersections against closed forms, the BVH against brute force, and distances.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "helpers.hpp"
#include "riskplan/mapping/scene.hpp"

namespace riskplan::mapping {
namespace {

using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_vec(const Vector3d& a, const Vector3d& b, double tol = 1e-9) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "got " << a.transpose() << ", expected " << b.transpose();
}

/// Sphere tracing with the scene's unsigned distance: an independent first-hit finder (it never
/// steps over a surface, from outside or inside).
double trace(const Scene& s, const Vector3d& o, const Vector3d& d, double max_range) {
  double t = 0.0;
  for (int i = 0; i < 200000 && t <= max_range; ++i) {
    const double dist = s.distance(Vector3d(o + t * d));
    if (dist < 1e-10) return t;
    t += dist;
  }
  return kInf;
}

/// Random rays aimed near the scene: the ray cast must agree with sphere tracing.
void check_against_tracing(const Scene& s, std::uint32_t seed, int rays = 1500, double spread = 6.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int i = 0; i < rays; ++i) {
    const Vector3d o(u(rng) * spread, u(rng) * spread, u(rng) * spread);
    const Vector3d target(u(rng) * 2.5, u(rng) * 2.5, u(rng) * 2.5);
    const Vector3d d = (target - o).normalized();
    const RayHit h = s.raycast(o, d, 50.0);
    const double t = trace(s, o, d, 50.0);
    if (std::isinf(t)) {
      // Tracing can stall just short of a grazing hit; only a clear miss must be a miss.
      if (!h.hit()) ++misses;
      continue;
    }
    ASSERT_TRUE(h.hit()) << "ray " << i << " from " << o.transpose() << " dir " << d.transpose() << " traced hit at " << t;
    EXPECT_NEAR(h.distance, t, 1e-6) << "ray " << i;
    EXPECT_NEAR(s.distance(h.point), 0.0, 1e-9);
    EXPECT_LE(h.normal.dot(d), 1e-12);
    EXPECT_NEAR(h.normal.norm(), 1.0, 1e-9);
    ++hits;
  }
  EXPECT_GT(hits, rays / 5);
  EXPECT_GT(misses, 0);
}

TEST(SceneSphere, ClosedForms) {
  Scene s;
  s.add_sphere({0, 0, 0}, 1.0, "ball");
  // Head-on: t = 4, outward normal against the ray.
  RayHit h = s.raycast({-5, 0, 0}, {1, 0, 0}, 100);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.distance, 4.0, 1e-12);
  expect_vec(h.point, {-1, 0, 0});
  expect_vec(h.normal, {-1, 0, 0});
  EXPECT_EQ(s.object_names()[static_cast<std::size_t>(h.object)], "ball");
  EXPECT_EQ(h.primitive, 0);
  // Offset b: t = 5 - sqrt(1 - b^2).
  for (double b : {0.3, 0.7, 0.99}) {
    h = s.raycast({-5, b, 0}, {1, 0, 0}, 100);
    ASSERT_TRUE(h.hit());
    EXPECT_NEAR(h.distance, 5.0 - std::sqrt(1 - b * b), 1e-9);
    expect_vec(h.normal, Vector3d(-std::sqrt(1 - b * b), b, 0), 1e-9);
  }
  // Grazing: just inside the silhouette hits, just outside misses.
  EXPECT_TRUE(s.raycast({-5, 1 - 1e-9, 0}, {1, 0, 0}, 100).hit());
  EXPECT_FALSE(s.raycast({-5, 1 + 1e-9, 0}, {1, 0, 0}, 100).hit());
  // From inside: the exit point, normal facing the ray (inward).
  h = s.raycast({0, 0, 0}, {0, 0, 1}, 100);
  EXPECT_NEAR(h.distance, 1.0, 1e-12);
  expect_vec(h.normal, {0, 0, -1});
  // Max range is inclusive; pointing away misses; unnormalised directions are normalised.
  EXPECT_TRUE(s.raycast({-5, 0, 0}, {1, 0, 0}, 4.0).hit());
  EXPECT_FALSE(s.raycast({-5, 0, 0}, {1, 0, 0}, 3.999).hit());
  EXPECT_FALSE(s.raycast({-5, 0, 0}, {-1, 0, 0}, 100).hit());
  EXPECT_NEAR(s.raycast({-5, 0, 0}, {7, 0, 0}, 100).distance, 4.0, 1e-12);
  const RayHit miss = s.raycast({-5, 3, 0}, {1, 0, 0}, 100);
  EXPECT_EQ(miss.object, -1);
  EXPECT_TRUE(std::isinf(miss.distance));
  EXPECT_TRUE(std::isnan(miss.point.x()));
}

TEST(SceneBox, OrientedClosedForms) {
  Scene s;
  // Yaw 90 degrees: the box's x half extent (1) lies along world y, its y (2) along world x.
  s.add_box({10, 0, 0}, {1, 2, 3}, kPi / 2);
  RayHit h = s.raycast({0, 0, 0}, {1, 0, 0}, 100);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.distance, 8.0, 1e-9);
  expect_vec(h.normal, {-1, 0, 0});
  h = s.raycast({10, -10, 0}, {0, 1, 0}, 100);
  EXPECT_NEAR(h.distance, 9.0, 1e-9);
  h = s.raycast({10, 0, 10}, {0, 0, -1}, 100);
  EXPECT_NEAR(h.distance, 7.0, 1e-9);
  expect_vec(h.normal, {0, 0, 1});
  // From inside: exit through the top at z = 3.
  h = s.raycast({10, 0, 0}, {0, 0, 1}, 100);
  EXPECT_NEAR(h.distance, 3.0, 1e-9);
  expect_vec(h.normal, {0, 0, -1});
  // Just past the edge along world y (half extent 1 there) misses.
  EXPECT_FALSE(s.raycast({0, 1.0 + 1e-9, 0}, {1, 0, 0}, 100).hit());
  EXPECT_TRUE(s.raycast({0, 1.0 - 1e-9, 0}, {1, 0, 0}, 100).hit());

  // Yaw 30 degrees, a ray along the face normal of the local +x face.
  Scene r;
  const double yaw = kPi / 6;
  r.add_box({0, 0, 0}, {1, 2, 0.5}, yaw);
  const Vector3d nx(std::cos(yaw), std::sin(yaw), 0);
  h = r.raycast(Vector3d(5 * nx), Vector3d(-nx), 100);
  EXPECT_NEAR(h.distance, 4.0, 1e-9);
  expect_vec(h.normal, nx);
  // Diagonal ray into the corner region checked against the slab formula in the box frame.
  const Vector3d o(-4, -3, 0.2), d = Vector3d(1, 0.9, 0.01).normalized();
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  const Vector3d lo = rot.transpose() * o, ld = rot.transpose() * d, half(1, 2, 0.5);
  double t_enter = -kInf, t_exit = kInf;
  for (int i = 0; i < 3; ++i) {
    double a = (-half[i] - lo[i]) / ld[i], b = (half[i] - lo[i]) / ld[i];
    t_enter = std::max(t_enter, std::min(a, b));
    t_exit = std::min(t_exit, std::max(a, b));
  }
  ASSERT_LT(t_enter, t_exit);
  EXPECT_NEAR(r.raycast(o, d, 100).distance, t_enter, 1e-9);
  check_against_tracing(r, 11);
}

TEST(SceneCylinder, SideCapsRimAndAxis) {
  Scene s;
  s.add_cylinder({0, 0, 0}, 1.0, 4.0);  // z in [-2, 2]
  RayHit h = s.raycast({-5, 0, 0}, {1, 0, 0}, 100);
  EXPECT_NEAR(h.distance, 4.0, 1e-12);
  expect_vec(h.normal, {-1, 0, 0});
  h = s.raycast({0.5, 0, 10}, {0, 0, -1}, 100);
  EXPECT_NEAR(h.distance, 8.0, 1e-12);
  expect_vec(h.normal, {0, 0, 1});
  EXPECT_FALSE(s.raycast({1.5, 0, 10}, {0, 0, -1}, 100).hit());
  // Rim: just below the top edge hits the side, just above passes over.
  EXPECT_NEAR(s.raycast({-5, 0, 2 - 1e-9}, {1, 0, 0}, 100).distance, 4.0, 1e-9);
  EXPECT_FALSE(s.raycast({-5, 0, 2 + 1e-9}, {1, 0, 0}, 100).hit());
  // Oblique through the side: x^2 + y^2 = 1 with y = 0.6 gives x = -0.8.
  h = s.raycast({-5, 0.6, 1}, {1, 0, 0}, 100);
  EXPECT_NEAR(h.distance, 5 - 0.8, 1e-12);
  // Inside: out through the side and through a cap.
  EXPECT_NEAR(s.raycast({0, 0, 0}, {0, 1, 0}, 100).distance, 1.0, 1e-12);
  h = s.raycast({0, 0, 0}, {0, 0, -1}, 100);
  EXPECT_NEAR(h.distance, 2.0, 1e-12);
  expect_vec(h.normal, {0, 0, 1});
  // A horizontal cylinder along x (the horizontal tanks).
  Scene x;
  x.add_cylinder({0, 0, 0}, 1.0, 6.0, {2, 0, 0});
  EXPECT_NEAR(x.raycast({0, 0, 10}, {0, 0, -1}, 100).distance, 9.0, 1e-12);
  EXPECT_NEAR(x.raycast({-10, 0.5, 0}, {1, 0, 0}, 100).distance, 7.0, 1e-12);
  EXPECT_FALSE(x.raycast({3.5, 0, 10}, {0, 0, -1}, 100).hit());
  check_against_tracing(s, 12);
  Scene tilted;
  tilted.add_cylinder({0.3, -0.2, 0.1}, 0.8, 3.0, {1, 1, 2});
  check_against_tracing(tilted, 13);
}

TEST(SceneCapsule, BodyAndCaps) {
  Scene s;
  s.add_capsule({0, 0, 0}, {0, 0, 4}, 1.0);
  RayHit h = s.raycast({0, 0, 10}, {0, 0, -1}, 100);
  EXPECT_NEAR(h.distance, 5.0, 1e-12);  // top cap apex z = 5
  expect_vec(h.normal, {0, 0, 1});
  EXPECT_NEAR(s.raycast({0, 0, -10}, {0, 0, 1}, 100).distance, 9.0, 1e-12);  // bottom apex z = -1
  EXPECT_NEAR(s.raycast({-5, 0, 2}, {1, 0, 0}, 100).distance, 4.0, 1e-12);
  // Cap region: 0.5 above p1, x = -sqrt(1 - 0.25).
  h = s.raycast({-5, 0, 4.5}, {1, 0, 0}, 100);
  EXPECT_NEAR(h.distance, 5 - std::sqrt(0.75), 1e-12);
  expect_vec(h.normal, Vector3d(-std::sqrt(0.75), 0, 0.5), 1e-12);
  EXPECT_NEAR(s.raycast({-5, 0, -0.5}, {1, 0, 0}, 100).distance, 5 - std::sqrt(0.75), 1e-12);
  EXPECT_FALSE(s.raycast({-5, 0, 5.01}, {1, 0, 0}, 100).hit());
  // From inside the body, out through the top cap.
  EXPECT_NEAR(s.raycast({0, 0, 2}, {0, 0, 1}, 100).distance, 3.0, 1e-12);
  // A degenerate capsule is a sphere.
  Scene d;
  d.add_capsule({1, 1, 1}, {1, 1, 1}, 0.5);
  EXPECT_NEAR(d.raycast({1, 1, 5}, {0, 0, -1}, 100).distance, 3.5, 1e-12);
  Scene tilted;
  tilted.add_capsule({-1, -0.5, -1}, {1.5, 1, 0.5}, 0.7);
  check_against_tracing(tilted, 14);
}

TEST(SceneSeafloor, PlaneFromAboveAndBelow) {
  Scene s;
  s.add_seafloor(-10);
  RayHit h = s.raycast({0, 0, 0}, {0, 0, -1}, 100);
  EXPECT_NEAR(h.distance, 10.0, 1e-12);
  expect_vec(h.normal, {0, 0, 1});
  EXPECT_EQ(h.primitive, Scene::kSeafloor);
  EXPECT_EQ(s.object_names()[static_cast<std::size_t>(h.object)], "seafloor");
  // 30 degrees below the horizon: range 10 / sin 30 = 20.
  EXPECT_NEAR(s.raycast({0, 0, 0}, {std::cos(kPi / 6), 0, -0.5}, 100).distance, 20.0, 1e-9);
  EXPECT_FALSE(s.raycast({0, 0, 0}, {0, 0, 1}, 100).hit());
  EXPECT_FALSE(s.raycast({0, 0, 0}, {1, 0, 0}, 100).hit());
  h = s.raycast({0, 0, -20}, {0, 0, 1}, 100);
  EXPECT_NEAR(h.distance, 10.0, 1e-12);
  expect_vec(h.normal, {0, 0, -1});
  s.add_seafloor(-5);  // moves the plane, one object
  EXPECT_NEAR(s.raycast({0, 0, 0}, {0, 0, -1}, 100).distance, 5.0, 1e-12);
  EXPECT_EQ(s.object_names().size(), 1u);
  EXPECT_NEAR(s.distance(Vector3d(3, 4, 0)), 5.0, 1e-12);
}

TEST(SceneObjects, CompositeStructuresAndNearestHit) {
  Scene s;
  // The quad tank: four cylinders, one object.
  for (double x : {-2.0, 2.0})
    for (double y : {-2.0, 2.0}) s.add_cylinder({x, y, 0}, 1.0, 6.0, {0, 0, 1}, "quad_tank");
  s.add_sphere({20, 2, 0}, 1.0);
  s.add_seafloor(-3);
  ASSERT_EQ(s.object_names().size(), 3u);
  EXPECT_EQ(s.object_names()[0], "quad_tank");
  EXPECT_EQ(s.object_names()[1], "sphere_4");
  EXPECT_EQ(s.find_object("quad_tank"), 0);
  EXPECT_EQ(s.find_object("nope"), -1);
  // Through the passage between the tanks (y = 0) nothing until the seafloor-free far side.
  EXPECT_FALSE(s.raycast({-10, 0, 0}, {1, 0, 0}, 100).hit());
  RayHit h = s.raycast({-10, 2, 0}, {1, 0, 0}, 100);
  EXPECT_NEAR(h.distance, 7.0, 1e-12);
  EXPECT_EQ(h.object, 0);
  EXPECT_EQ(h.primitive, 1);  // (x=-2, y=2) is the second cylinder added
  // The nearer of two objects along one ray wins: tank at x=1..3, sphere at 19.
  h = s.raycast({30, 2, 0}, {-1, 0, 0}, 100);
  EXPECT_NEAR(h.distance, 9.0, 1e-12);
  EXPECT_EQ(h.object, 1);
  const Aabb b = s.bounds();
  expect_vec(b.min, {-3, -3, -3});
  expect_vec(b.max, {21, 3, 3});
}

TEST(SceneBvh, ManySpheresMatchBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  std::vector<Vector3d> centres;
  std::vector<double> radii;
  for (int i = 0; i < 3000; ++i) {
    centres.emplace_back(u(rng) * 200 - 100, u(rng) * 200 - 100, u(rng) * 40 - 20);
    radii.push_back(0.2 + u(rng) * 1.5);
    s.add_sphere(centres.back(), radii.back());
  }
  int hits = 0;
  Points o(2000, 3), d(2000, 3);
  for (int i = 0; i < 2000; ++i) {
    o.row(i) << u(rng) * 200 - 100, u(rng) * 200 - 100, u(rng) * 40 - 20;
    d.row(i) = Vector3d(u(rng) - 0.5, u(rng) - 0.5, 0.2 * (u(rng) - 0.5)).normalized().transpose();
  }
  const RaycastResult batch = s.raycast_batch(o, d, 80.0, 2);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d oi = o.row(i).transpose(), di = d.row(i).transpose();
    double best = kInf;
    int arg = -1;
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const Vector3d oc = oi - centres[k];
      const double b = oc.dot(di), c = oc.squaredNorm() - radii[k] * radii[k], disc = b * b - c;
      if (disc < 0) continue;
      double t = -b - std::sqrt(disc);
      if (t < 0) t = -b + std::sqrt(disc);
      if (t >= 0 && t <= 80.0 && t < best) {
        best = t;
        arg = static_cast<int>(k);
      }
    }
    EXPECT_EQ(batch.primitive[static_cast<std::size_t>(i)], arg) << "ray " << i;
    if (arg >= 0) {
      ++hits;
      EXPECT_NEAR(batch.distance[static_cast<std::size_t>(i)], best, 1e-9);
      const RayHit single = s.raycast(oi, di, 80.0);
      EXPECT_EQ(single.distance, batch.distance[static_cast<std::size_t>(i)]);
    }
  }
  EXPECT_GT(hits, 200);
  // Distances against brute force too.
  const std::vector<double> dist = s.distance_batch(o, 2);
  for (int i = 0; i < 200; ++i) {
    double best = kInf;
    for (std::size_t k = 0; k < centres.size(); ++k)
      best = std::min(best, std::abs((o.row(i).transpose() - centres[k]).norm() - radii[k]));
    EXPECT_NEAR(dist[static_cast<std::size_t>(i)], best, 1e-9);
  }
}

TEST(SceneDistance, ClosedForms) {
  Scene box;
  box.add_box({0, 0, 0}, {1, 2, 3});
  EXPECT_NEAR(box.distance(Vector3d(4, 0, 0)), 3.0, 1e-12);
  EXPECT_NEAR(box.distance(Vector3d(4, 6, 0)), 5.0, 1e-12);   // to the edge (1, 2): (3, 4)
  EXPECT_NEAR(box.distance(Vector3d(0.5, 0, 0)), 0.5, 1e-12); // inside: to the x face
  EXPECT_NEAR(box.distance(Vector3d(0, 0, 2.5)), 0.5, 1e-12);
  Scene cyl;
  cyl.add_cylinder({0, 0, 0}, 1.0, 4.0);
  EXPECT_NEAR(cyl.distance(Vector3d(3, 0, 0)), 2.0, 1e-12);
  EXPECT_NEAR(cyl.distance(Vector3d(0.5, 0, 5)), 3.0, 1e-12);
  EXPECT_NEAR(cyl.distance(Vector3d(4, 0, 6)), 5.0, 1e-12);   // to the rim (1, 2): (3, 4)
  EXPECT_NEAR(cyl.distance(Vector3d(0, 0, 0)), 1.0, 1e-12);   // inside: side nearer than caps
  EXPECT_NEAR(cyl.distance(Vector3d(0, 0, 1.8)), 0.2, 1e-12); // inside: cap nearer
  Scene cap;
  cap.add_capsule({0, 0, 0}, {0, 0, 4}, 1.0);
  EXPECT_NEAR(cap.distance(Vector3d(3, 0, 2)), 2.0, 1e-12);
  EXPECT_NEAR(cap.distance(Vector3d(0, 0, 7)), 2.0, 1e-12);
  EXPECT_NEAR(cap.distance(Vector3d(0, 0, 2)), 1.0, 1e-12);
  Scene empty;
  EXPECT_TRUE(std::isinf(empty.distance(Vector3d(0, 0, 0))));
  EXPECT_FALSE(empty.raycast({0, 0, 0}, {1, 0, 0}, 10).hit());
  EXPECT_TRUE(empty.bounds().empty());
}

TEST(SceneErrors, BadArgumentsAreInvalidArgument) {
  Scene s;
  EXPECT_THROW(s.add_sphere({0, 0, 0}, -1), std::invalid_argument);
  EXPECT_THROW(s.add_box({0, 0, 0}, {1, 0, 1}), std::invalid_argument);
  EXPECT_THROW(s.add_cylinder({0, 0, 0}, 1, 2, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(s.add_capsule({0, 0, NAN}, {0, 0, 1}, 1), std::invalid_argument);
  EXPECT_THROW(s.raycast({0, 0, 0}, {0, 0, 0}, 10), std::invalid_argument);
  Points o = Points::Zero(2, 3), d = Points::Zero(3, 3);
  EXPECT_THROW(s.raycast_batch(o, d, 10), std::invalid_argument);
  try {
    s.add_box({0, 0, 0}, {1, -1, 1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("half_extents"), std::string::npos) << e.what();
  }
}

TEST(SceneCopy, CopiesAreIndependent) {
  Scene a;
  a.add_sphere({0, 0, 0}, 1.0);
  EXPECT_TRUE(a.raycast({-5, 0, 0}, {1, 0, 0}, 100).hit());  // builds a's BVH
  Scene b = a;
  b.add_sphere({-3, 0, 0}, 0.5);
  EXPECT_NEAR(a.raycast({-5, 0, 0}, {1, 0, 0}, 100).distance, 4.0, 1e-12);
  EXPECT_NEAR(b.raycast({-5, 0, 0}, {1, 0, 0}, 100).distance, 1.5, 1e-12);
}

}  // namespace
}  // namespace riskplan::mapping
