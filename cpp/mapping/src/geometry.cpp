#include "geometry.hpp"

#include <algorithm>
#include <cmath>

namespace riskplan::mapping::detail {
namespace {

constexpr double kParallel = 1e-14;

/// Keeps the smaller of two candidate hits.
struct Best {
  double t;
  Vec3 n;
  bool found = false;
  explicit Best(double t_max) : t(t_max) {}
  void offer(double tc, const Vec3& nc) {
    if (tc >= 0.0 && tc < t) {
      t = tc;
      n = nc;
      found = true;
    }
  }
};

}  // namespace

bool ray_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double t_max, double& t, Vec3& n) {
  const Vec3 oc = o - c;
  const double b = oc.dot(d);
  const double cc = oc.squaredNorm() - r * r;
  const double disc = b * b - cc;
  if (disc < 0.0) return false;
  const double s = std::sqrt(disc);
  const double t1 = -b - s, t2 = -b + s;
  const double th = t1 >= 0.0 ? t1 : t2;
  if (th < 0.0 || th >= t_max) return false;
  t = th;
  n = (oc + th * d) / r;
  return true;
}

bool ray_box(const Vec3& o, const Vec3& d, const Vec3& c, const Eigen::Matrix3d& rot, const Vec3& half, double t_max,
             double& t, Vec3& n) {
  const Vec3 lo = rot.transpose() * (o - c);
  const Vec3 ld = rot.transpose() * d;
  double t_enter = -std::numeric_limits<double>::infinity(), t_exit = std::numeric_limits<double>::infinity();
  int ax_enter = -1, ax_exit = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(ld[i]) < kParallel) {
      if (std::abs(lo[i]) > half[i]) return false;
      continue;
    }
    double t1 = (-half[i] - lo[i]) / ld[i], t2 = (half[i] - lo[i]) / ld[i];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_enter) {
      t_enter = t1;
      ax_enter = i;
    }
    if (t2 < t_exit) {
      t_exit = t2;
      ax_exit = i;
    }
  }
  if (t_enter > t_exit) return false;
  int axis;
  if (t_enter >= 0.0) {
    t = t_enter;
    axis = ax_enter;
  } else if (t_exit >= 0.0) {
    t = t_exit;
    axis = ax_exit;
  } else {
    return false;
  }
  if (t >= t_max || axis < 0) return false;
  Vec3 nl = Vec3::Zero();
  nl[axis] = ld[axis] > 0.0 ? -1.0 : 1.0;
  n = rot * nl;
  return true;
}

bool ray_cylinder(const Vec3& o, const Vec3& d, const Vec3& c, const Vec3& axis, double r, double half_height,
                  double t_max, double& t, Vec3& n) {
  const Vec3 w = o - c;
  const double wz = w.dot(axis), dz = d.dot(axis);
  const Vec3 wp = w - wz * axis, dp = d - dz * axis;
  Best best(t_max);
  const double a = dp.squaredNorm();
  if (a > kParallel) {
    const double b = wp.dot(dp);
    const double cc = wp.squaredNorm() - r * r;
    const double disc = b * b - a * cc;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (double tc : {(-b - s) / a, (-b + s) / a}) {
        if (std::abs(wz + tc * dz) <= half_height) best.offer(tc, (wp + tc * dp) / r);
      }
    }
  }
  if (std::abs(dz) > kParallel) {
    for (double sgn : {-1.0, 1.0}) {
      const double tc = (sgn * half_height - wz) / dz;
      if ((wp + tc * dp).squaredNorm() <= r * r) best.offer(tc, sgn * axis);
    }
  }
  if (!best.found) return false;
  t = best.t;
  n = best.n;
  return true;
}

bool ray_capsule(const Vec3& o, const Vec3& d, const Vec3& p0, const Vec3& p1, double r, double t_max, double& t, Vec3& n) {
  const Vec3 ba = p1 - p0;
  const double len = ba.norm();
  if (len < 1e-12) return ray_sphere(o, d, p0, r, t_max, t, n);
  const Vec3 axis = ba / len;
  const Vec3 w = o - p0;
  const double wz = w.dot(axis), dz = d.dot(axis);
  const Vec3 wp = w - wz * axis, dp = d - dz * axis;
  Best best(t_max);
  const double a = dp.squaredNorm();
  if (a > kParallel) {
    const double b = wp.dot(dp);
    const double cc = wp.squaredNorm() - r * r;
    const double disc = b * b - a * cc;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (double tc : {(-b - s) / a, (-b + s) / a}) {
        const double z = wz + tc * dz;
        if (z >= 0.0 && z <= len) best.offer(tc, (wp + tc * dp) / r);
      }
    }
  }
  // End caps: both roots of each sphere, kept only on the outer hemisphere.
  for (int end = 0; end < 2; ++end) {
    const Vec3& c = end == 0 ? p0 : p1;
    const Vec3 oc = o - c;
    const double b = oc.dot(d);
    const double disc = b * b - (oc.squaredNorm() - r * r);
    if (disc < 0.0) continue;
    const double s = std::sqrt(disc);
    for (double tc : {-b - s, -b + s}) {
      const Vec3 q = oc + tc * d;
      const double along = q.dot(axis);
      if (end == 0 ? along <= 0.0 : along >= 0.0) best.offer(tc, q / r);
    }
  }
  if (!best.found) return false;
  t = best.t;
  n = best.n;
  return true;
}

bool ray_triangle(const Vec3& o, const Vec3& d, const Vec3& v0, const Vec3& e1, const Vec3& e2, double t_max, double& t,
                  Vec3& n) {
  const Vec3 pvec = d.cross(e2);
  const double det = e1.dot(pvec);
  if (std::abs(det) < 1e-15 * std::max(1e-300, e1.norm() * e2.norm())) return false;
  const double inv = 1.0 / det;
  const Vec3 tvec = o - v0;
  const double u = tvec.dot(pvec) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 qvec = tvec.cross(e1);
  const double v = d.dot(qvec) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  const double th = e2.dot(qvec) * inv;
  if (th < 0.0 || th >= t_max) return false;
  t = th;
  n = e1.cross(e2).normalized();
  return true;
}

double distance_sphere(const Vec3& p, const Vec3& c, double r) { return std::abs((p - c).norm() - r); }

double distance_box(const Vec3& p, const Vec3& c, const Eigen::Matrix3d& rot, const Vec3& half) {
  const Vec3 q = (rot.transpose() * (p - c)).cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}

double distance_cylinder(const Vec3& p, const Vec3& c, const Vec3& axis, double r, double half_height) {
  const Vec3 w = p - c;
  const double z = w.dot(axis);
  const double rho = (w - z * axis).norm();
  const double dx = rho - r, dy = std::abs(z) - half_height;
  const double outside = std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
  const double inside = std::min(std::max(dx, dy), 0.0);
  return std::abs(outside + inside);
}

double distance_capsule(const Vec3& p, const Vec3& p0, const Vec3& p1, double r) {
  const Vec3 ba = p1 - p0;
  const double l2 = ba.squaredNorm();
  const double s = l2 > 0.0 ? std::clamp((p - p0).dot(ba) / l2, 0.0, 1.0) : 0.0;
  return std::abs((p - (p0 + s * ba)).norm() - r);
}

// Closest point on a triangle (Ericson, Real-Time Collision Detection, 5.1.5).
double distance_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return (p - (a + v * ab)).norm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return (p - (a + w * ac)).norm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (p - (b + w * (c - b))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (p - (a + ab * v + ac * w)).norm();
}

}  // namespace riskplan::mapping::detail
