#pragma once
// Closed-form ray intersections and point distances of the scene's primitives (internal).
// Every intersection routine takes a unit direction, accepts 0 <= t < t_max and returns the
// geometric normal (any orientation; the caller turns it against the ray).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace riskplan::mapping::detail {

using Vec3 = Eigen::Vector3d;

bool ray_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double t_max, double& t, Vec3& n);
bool ray_box(const Vec3& o, const Vec3& d, const Vec3& c, const Eigen::Matrix3d& rot, const Vec3& half, double t_max,
             double& t, Vec3& n);
bool ray_cylinder(const Vec3& o, const Vec3& d, const Vec3& c, const Vec3& axis, double r, double half_height,
                  double t_max, double& t, Vec3& n);
bool ray_capsule(const Vec3& o, const Vec3& d, const Vec3& p0, const Vec3& p1, double r, double t_max, double& t, Vec3& n);
bool ray_triangle(const Vec3& o, const Vec3& d, const Vec3& v0, const Vec3& e1, const Vec3& e2, double t_max, double& t,
                  Vec3& n);

double distance_sphere(const Vec3& p, const Vec3& c, double r);
double distance_box(const Vec3& p, const Vec3& c, const Eigen::Matrix3d& rot, const Vec3& half);
double distance_cylinder(const Vec3& p, const Vec3& c, const Vec3& axis, double r, double half_height);
double distance_capsule(const Vec3& p, const Vec3& p0, const Vec3& p1, double r);
double distance_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace riskplan::mapping::detail
