// Scene storage, the BVH (median split over item centroids, at most 4 items per leaf) and the
// ray / distance queries that traverse it.
#include "riskplan/mapping/scene.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <Eigen/Geometry>

#include "geometry.hpp"
#include "parallel.hpp"

namespace riskplan::mapping {

using detail::Vec3;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kLeafSize = 4;

struct Tri {
  Vec3 v0, e1, e2;
  int prim;
};

/// A BVH entry: an analytic primitive (tri < 0) or one mesh triangle.
struct Item {
  int prim;
  int tri;
};

struct Node {
  Vec3 lo, hi;
  int first;  // leaf: first item; inner: first of the two consecutive children
  int count;  // leaf: number of items; inner: 0
};

Aabb primitive_bounds(const Primitive& p) {
  Aabb b;
  switch (p.kind) {
    case PrimitiveKind::Sphere:
      b.min = p.center.array() - p.radius;
      b.max = p.center.array() + p.radius;
      break;
    case PrimitiveKind::Capsule:
      b.min = p.p0.cwiseMin(p.p1).array() - p.radius;
      b.max = p.p0.cwiseMax(p.p1).array() + p.radius;
      break;
    case PrimitiveKind::Box: {
      const Vec3 e = p.rotation.cwiseAbs() * p.half_extents;
      b.min = p.center - e;
      b.max = p.center + e;
      break;
    }
    case PrimitiveKind::Cylinder: {
      Vec3 e;
      for (int i = 0; i < 3; ++i)
        e[i] = p.half_height * std::abs(p.axis[i]) + p.radius * std::sqrt(std::max(0.0, 1.0 - p.axis[i] * p.axis[i]));
      b.min = p.center - e;
      b.max = p.center + e;
      break;
    }
    case PrimitiveKind::Mesh:
      break;  // meshes enter the BVH triangle by triangle
  }
  return b;
}

void require_finite(const Vec3& v, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(what) + " must be finite");
}
void require_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string(what) + " must be finite and > 0, got " + std::to_string(v));
}

Eigen::Matrix3d yaw_rotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
}

/// Ray-box slab test; NaN from 0 * inf (origin on a slab plane, parallel ray) leaves the bound
/// unchanged, i.e. counts as inside.
inline bool slab(const Vec3& lo, const Vec3& hi, const Vec3& o, const Vec3& inv, double t_max, double& t_enter) {
  double t0 = 0.0, t1 = t_max;
  for (int i = 0; i < 3; ++i) {
    double a = (lo[i] - o[i]) * inv[i], b = (hi[i] - o[i]) * inv[i];
    if (a > b) std::swap(a, b);
    if (a > t0) t0 = a;
    if (b < t1) t1 = b;
  }
  t_enter = t0;
  return t0 <= t1;
}

inline double box_distance2(const Vec3& lo, const Vec3& hi, const Vec3& p) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

}  // namespace

struct Scene::Impl {
  std::vector<std::string> names;
  std::vector<Primitive> prims;
  std::vector<TriangleMesh> meshes;
  bool seafloor = false;
  double z0 = kNaN;
  int seafloor_object = -1;
  std::size_t triangles = 0;

  mutable std::mutex build_mutex;
  mutable std::atomic<bool> built{false};
  mutable std::vector<Tri> tris;
  mutable std::vector<Item> items;
  mutable std::vector<Node> nodes;

  Impl() = default;
  Impl(const Impl& o) : names(o.names), prims(o.prims), meshes(o.meshes), seafloor(o.seafloor), z0(o.z0), seafloor_object(o.seafloor_object), triangles(o.triangles) {}

  void ensure_built() const {
    if (built.load(std::memory_order_acquire)) return;
    std::lock_guard<std::mutex> lock(build_mutex);
    if (built.load(std::memory_order_relaxed)) return;
    build_bvh();
    built.store(true, std::memory_order_release);
  }

  Aabb item_bounds(const Item& it) const {
    if (it.tri < 0) return primitive_bounds(prims[static_cast<std::size_t>(it.prim)]);
    const Tri& t = tris[static_cast<std::size_t>(it.tri)];
    Aabb b;
    b.extend(t.v0);
    b.extend(t.v0 + t.e1);
    b.extend(t.v0 + t.e2);
    return b;
  }

  void build_bvh() const {
    tris.clear();
    items.clear();
    nodes.clear();
    for (std::size_t i = 0; i < prims.size(); ++i) {
      const Primitive& p = prims[i];
      if (p.kind != PrimitiveKind::Mesh) {
        items.push_back({static_cast<int>(i), -1});
        continue;
      }
      const TriangleMesh& m = meshes[static_cast<std::size_t>(p.mesh)];
      for (const auto& t : m.triangles) {
        const Vec3& a = m.vertices[t[0]];
        const Vec3 e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
        // Zero-area triangles have no surface to hit or be near; their edges belong to neighbours.
        if (e1.cross(e2).squaredNorm() <= 1e-24 * std::max(1e-300, e1.squaredNorm() * e2.squaredNorm())) continue;
        items.push_back({static_cast<int>(i), static_cast<int>(tris.size())});
        tris.push_back({a, e1, e2, static_cast<int>(i)});
      }
    }
    if (items.empty()) return;
    std::vector<Aabb> boxes(items.size());
    std::vector<Vec3> centroids(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      boxes[i] = item_bounds(items[i]);
      centroids[i] = 0.5 * (boxes[i].min + boxes[i].max);
    }
    std::vector<int> order(items.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    nodes.reserve(2 * items.size() / kLeafSize + 2);
    nodes.push_back({});
    build_node(0, 0, static_cast<int>(order.size()), order, boxes, centroids);
    std::vector<Item> sorted(items.size());
    for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = items[static_cast<std::size_t>(order[i])];
    items.swap(sorted);
  }

  void build_node(std::size_t node, int begin, int end, std::vector<int>& order, const std::vector<Aabb>& boxes,
                  const std::vector<Vec3>& centroids) const {
    Aabb b, cb;
    for (int i = begin; i < end; ++i) {
      b.extend(boxes[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
      cb.extend(centroids[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
    }
    nodes[node].lo = b.min;
    nodes[node].hi = b.max;
    int axis;
    const double extent = (cb.max - cb.min).maxCoeff(&axis);
    if (end - begin <= kLeafSize || !(extent > 0.0)) {
      nodes[node].first = begin;
      nodes[node].count = end - begin;
      return;
    }
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end, [&](int x, int y) {
      return centroids[static_cast<std::size_t>(x)][axis] < centroids[static_cast<std::size_t>(y)][axis];
    });
    const std::size_t left = nodes.size();
    nodes.push_back({});
    nodes.push_back({});
    nodes[node].first = static_cast<int>(left);
    nodes[node].count = 0;
    build_node(left, begin, mid, order, boxes, centroids);
    build_node(left + 1, mid, end, order, boxes, centroids);
  }

  bool intersect_item(const Item& it, const Vec3& o, const Vec3& d, double t_max, double& t, Vec3& n) const {
    if (it.tri >= 0) {
      const Tri& tr = tris[static_cast<std::size_t>(it.tri)];
      return detail::ray_triangle(o, d, tr.v0, tr.e1, tr.e2, t_max, t, n);
    }
    const Primitive& p = prims[static_cast<std::size_t>(it.prim)];
    switch (p.kind) {
      case PrimitiveKind::Sphere: return detail::ray_sphere(o, d, p.center, p.radius, t_max, t, n);
      case PrimitiveKind::Box: return detail::ray_box(o, d, p.center, p.rotation, p.half_extents, t_max, t, n);
      case PrimitiveKind::Cylinder:
        return detail::ray_cylinder(o, d, p.center, p.axis, p.radius, p.half_height, t_max, t, n);
      case PrimitiveKind::Capsule: return detail::ray_capsule(o, d, p.p0, p.p1, p.radius, t_max, t, n);
      case PrimitiveKind::Mesh: return false;
    }
    return false;
  }

  double distance_item(const Item& it, const Vec3& q) const {
    if (it.tri >= 0) {
      const Tri& tr = tris[static_cast<std::size_t>(it.tri)];
      return detail::distance_triangle(q, tr.v0, tr.v0 + tr.e1, tr.v0 + tr.e2);
    }
    const Primitive& p = prims[static_cast<std::size_t>(it.prim)];
    switch (p.kind) {
      case PrimitiveKind::Sphere: return detail::distance_sphere(q, p.center, p.radius);
      case PrimitiveKind::Box: return detail::distance_box(q, p.center, p.rotation, p.half_extents);
      case PrimitiveKind::Cylinder: return detail::distance_cylinder(q, p.center, p.axis, p.radius, p.half_height);
      case PrimitiveKind::Capsule: return detail::distance_capsule(q, p.p0, p.p1, p.radius);
      case PrimitiveKind::Mesh: return kInf;
    }
    return kInf;
  }

  /// d must be unit length.
  RayHit raycast(const Vec3& o, const Vec3& d, double max_range) const {
    RayHit hit;
    double best = std::nextafter(max_range, kInf);  // hits at exactly max_range count
    Vec3 best_n;
    int best_prim = -1;
    if (seafloor && std::abs(d.z()) > 1e-14) {
      const double t = (z0 - o.z()) / d.z();
      if (t >= 0.0 && t < best) {
        best = t;
        best_n = Vec3::UnitZ();
        best_prim = kSeafloor;
      }
    }
    if (!nodes.empty()) {
      const Vec3 inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
      // Nodes with their entry distance: a node entered beyond the best hit so far is skipped.
      struct Entry {
        int node;
        double t;
      };
      Entry stack[64];
      int top = 0;
      double t_root;
      if (slab(nodes[0].lo, nodes[0].hi, o, inv, best, t_root)) stack[top++] = {0, t_root};
      while (top > 0) {
        const Entry e = stack[--top];
        if (e.t > best) continue;
        const Node& nd = nodes[static_cast<std::size_t>(e.node)];
        if (nd.count > 0) {
          for (int i = nd.first; i < nd.first + nd.count; ++i) {
            double t;
            Vec3 n;
            const Item& it = items[static_cast<std::size_t>(i)];
            if (intersect_item(it, o, d, best, t, n)) {
              best = t;
              best_n = n;
              best_prim = it.prim;
            }
          }
          continue;
        }
        const int l = nd.first, r = nd.first + 1;
        double tl, tr;
        const bool hl = slab(nodes[static_cast<std::size_t>(l)].lo, nodes[static_cast<std::size_t>(l)].hi, o, inv, best, tl);
        const bool hr = slab(nodes[static_cast<std::size_t>(r)].lo, nodes[static_cast<std::size_t>(r)].hi, o, inv, best, tr);
        // Push the farther child first so the nearer one is visited first.
        if (hl && hr) {
          if (tl < tr) {
            stack[top++] = {r, tr};
            stack[top++] = {l, tl};
          } else {
            stack[top++] = {l, tl};
            stack[top++] = {r, tr};
          }
        } else if (hl) {
          stack[top++] = {l, tl};
        } else if (hr) {
          stack[top++] = {r, tr};
        }
      }
    }
    if (best_prim == -1) return hit;
    hit.distance = best;
    hit.point = o + best * d;
    hit.normal = best_n.dot(d) > 0.0 ? Vec3(-best_n) : best_n;
    hit.primitive = best_prim;
    hit.object = best_prim == kSeafloor ? seafloor_object : prims[static_cast<std::size_t>(best_prim)].object;
    return hit;
  }


  double distance(const Vec3& q) const {
    double best = seafloor ? std::abs(q.z() - z0) : kInf;
    if (nodes.empty()) return best;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& nd = nodes[static_cast<std::size_t>(stack[--top])];
      if (box_distance2(nd.lo, nd.hi, q) >= best * best) continue;
      if (nd.count > 0) {
        for (int i = nd.first; i < nd.first + nd.count; ++i)
          best = std::min(best, distance_item(items[static_cast<std::size_t>(i)], q));
        continue;
      }
      const int l = nd.first, r = nd.first + 1;
      const double dl = box_distance2(nodes[static_cast<std::size_t>(l)].lo, nodes[static_cast<std::size_t>(l)].hi, q);
      const double dr = box_distance2(nodes[static_cast<std::size_t>(r)].lo, nodes[static_cast<std::size_t>(r)].hi, q);
      if (dl < dr) {
        stack[top++] = r;
        stack[top++] = l;
      } else {
        stack[top++] = l;
        stack[top++] = r;
      }
    }
    return best;
  }
};

Scene::Scene() : impl_(std::make_unique<Impl>()) {}
Scene::~Scene() = default;
Scene::Scene(const Scene& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Scene& Scene::operator=(const Scene& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

int Scene::object_index(const std::string& name, const char* kind) {
  std::string n = name.empty() ? std::string(kind) + "_" + std::to_string(impl_->prims.size()) : name;
  const int found = find_object(n);
  if (found >= 0) return found;
  impl_->names.push_back(n);
  return static_cast<int>(impl_->names.size()) - 1;
}

namespace {
int push(std::vector<Primitive>& prims, Primitive p) {
  prims.push_back(std::move(p));
  return static_cast<int>(prims.size()) - 1;
}
}  // namespace

int Scene::add_box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents, double yaw_rad, const std::string& object) {
  require_finite(center, "add_box: center");
  for (int i = 0; i < 3; ++i) require_positive(half_extents[i], "add_box: half_extents");
  if (!std::isfinite(yaw_rad)) throw std::invalid_argument("add_box: yaw must be finite");
  Primitive p;
  p.kind = PrimitiveKind::Box;
  p.center = center;
  p.half_extents = half_extents;
  p.rotation = yaw_rotation(yaw_rad);
  p.object = object_index(object, "box");
  impl_->built = false;
  return push(impl_->prims, std::move(p));
}

int Scene::add_cylinder(const Eigen::Vector3d& center, double radius, double height, const Eigen::Vector3d& axis,
                        const std::string& object) {
  require_finite(center, "add_cylinder: center");
  require_positive(radius, "add_cylinder: radius");
  require_positive(height, "add_cylinder: height");
  require_finite(axis, "add_cylinder: axis");
  if (!(axis.norm() > 1e-12)) throw std::invalid_argument("add_cylinder: axis must be non-zero");
  Primitive p;
  p.kind = PrimitiveKind::Cylinder;
  p.center = center;
  p.radius = radius;
  p.half_height = 0.5 * height;
  p.axis = axis.normalized();
  p.object = object_index(object, "cylinder");
  impl_->built = false;
  return push(impl_->prims, std::move(p));
}

int Scene::add_sphere(const Eigen::Vector3d& center, double radius, const std::string& object) {
  require_finite(center, "add_sphere: center");
  require_positive(radius, "add_sphere: radius");
  Primitive p;
  p.kind = PrimitiveKind::Sphere;
  p.center = center;
  p.radius = radius;
  p.object = object_index(object, "sphere");
  impl_->built = false;
  return push(impl_->prims, std::move(p));
}

int Scene::add_capsule(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius, const std::string& object) {
  require_finite(p0, "add_capsule: p0");
  require_finite(p1, "add_capsule: p1");
  require_positive(radius, "add_capsule: radius");
  Primitive p;
  p.kind = PrimitiveKind::Capsule;
  p.p0 = p0;
  p.p1 = p1;
  p.center = 0.5 * (p0 + p1);
  p.radius = radius;
  p.object = object_index(object, "capsule");
  impl_->built = false;
  return push(impl_->prims, std::move(p));
}

int Scene::add_mesh(const std::string& path, const MeshPose& pose, double scale, const std::string& object) {
  return add_mesh(load_mesh(path), pose, scale, object);
}

int Scene::add_mesh(TriangleMesh mesh, const MeshPose& pose, double scale, const std::string& object) {
  require_positive(scale, "add_mesh: scale");
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.z) || !std::isfinite(pose.yaw_rad))
    throw std::invalid_argument("add_mesh: pose must be finite");
  if (mesh.triangles.empty()) throw std::invalid_argument("add_mesh: the mesh has no triangles");
  for (const auto& t : mesh.triangles)
    for (auto i : t)
      if (i >= mesh.vertices.size()) throw std::invalid_argument("add_mesh: triangle index out of range");
  const Eigen::Matrix3d r = yaw_rotation(pose.yaw_rad);
  const Vec3 tr(pose.x, pose.y, pose.z);
  Primitive p;
  p.kind = PrimitiveKind::Mesh;
  for (auto& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument("add_mesh: vertices must be finite");
    v = r * (scale * v) + tr;
  }
  Aabb b;
  for (const auto& v : mesh.vertices) b.extend(v);
  p.center = 0.5 * (b.min + b.max);
  p.mesh = static_cast<int>(impl_->meshes.size());
  impl_->triangles += mesh.triangles.size();
  impl_->meshes.push_back(std::move(mesh));
  p.object = object_index(object, "mesh");
  impl_->built = false;
  return push(impl_->prims, std::move(p));
}

void Scene::add_seafloor(double z0) {
  if (!std::isfinite(z0)) throw std::invalid_argument("add_seafloor: z must be finite");
  impl_->seafloor_object = object_index("seafloor", "seafloor");
  impl_->seafloor = true;
  impl_->z0 = z0;
}

bool Scene::has_seafloor() const { return impl_->seafloor; }
double Scene::seafloor_z() const { return impl_->seafloor ? impl_->z0 : kNaN; }
const std::vector<std::string>& Scene::object_names() const { return impl_->names; }
int Scene::find_object(const std::string& name) const {
  const auto it = std::find(impl_->names.begin(), impl_->names.end(), name);
  return it == impl_->names.end() ? -1 : static_cast<int>(it - impl_->names.begin());
}
const std::vector<Primitive>& Scene::primitives() const { return impl_->prims; }
const std::vector<TriangleMesh>& Scene::meshes() const { return impl_->meshes; }
std::size_t Scene::num_triangles() const { return impl_->triangles; }

Aabb Scene::bounds() const {
  Aabb b;
  for (const auto& p : impl_->prims) {
    if (p.kind == PrimitiveKind::Mesh) {
      for (const auto& v : impl_->meshes[static_cast<std::size_t>(p.mesh)].vertices) b.extend(v);
    } else {
      b.extend(primitive_bounds(p));
    }
  }
  if (impl_->seafloor) {
    if (b.empty()) {
      b.min = Vec3(kInf, kInf, impl_->z0);
      b.max = Vec3(-kInf, -kInf, impl_->z0);
    } else {
      b.min.z() = std::min(b.min.z(), impl_->z0);
      b.max.z() = std::max(b.max.z(), impl_->z0);
    }
  }
  return b;
}

void Scene::build() const { impl_->ensure_built(); }

namespace detail {
RayHit raycast_unchecked(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_direction,
                         double max_range) {
  return scene.impl_->raycast(origin, unit_direction, max_range);
}
}  // namespace detail

RayHit Scene::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const {
  const double len = direction.norm();
  if (!(len > 0.0) || !std::isfinite(len)) throw std::invalid_argument("raycast: direction must be finite and non-zero");
  if (!origin.allFinite()) throw std::invalid_argument("raycast: origin must be finite");
  if (!(max_range >= 0.0)) throw std::invalid_argument("raycast: max_range must be >= 0");
  impl_->ensure_built();
  return impl_->raycast(origin, direction / len, max_range);
}

RaycastResult Scene::raycast_batch(const PointsRef& origins, const PointsRef& directions, double max_range, std::size_t threads) const {
  if (origins.rows() != directions.rows())
    throw std::invalid_argument("raycast: origins and directions must have the same number of rows (" +
                                std::to_string(origins.rows()) + " vs " + std::to_string(directions.rows()) + ")");
  if (!(max_range >= 0.0)) throw std::invalid_argument("raycast: max_range must be >= 0");
  const auto n = static_cast<std::size_t>(origins.rows());
  for (std::size_t i = 0; i < n; ++i) {
    const double len = directions.row(static_cast<Eigen::Index>(i)).norm();
    if (!(len > 0.0) || !std::isfinite(len))
      throw std::invalid_argument("raycast: direction " + std::to_string(i) + " must be finite and non-zero");
    if (!origins.row(static_cast<Eigen::Index>(i)).allFinite())
      throw std::invalid_argument("raycast: origin " + std::to_string(i) + " must be finite");
  }
  impl_->ensure_built();
  RaycastResult r;
  r.distance.resize(n);
  r.point.resize(static_cast<Eigen::Index>(n), 3);
  r.normal.resize(static_cast<Eigen::Index>(n), 3);
  r.object.resize(n);
  r.primitive.resize(n);
  detail::parallel_for(n, threads, 4096, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const Vec3 d = directions.row(row).transpose().normalized();
      const RayHit h = impl_->raycast(origins.row(row).transpose(), d, max_range);
      r.distance[i] = h.distance;
      r.point.row(row) = h.point.transpose();
      r.normal.row(row) = h.normal.transpose();
      r.object[i] = h.object;
      r.primitive[i] = h.primitive;
    }
  });
  return r;
}

double Scene::distance(const Eigen::Vector3d& point) const {
  if (!point.allFinite()) throw std::invalid_argument("distance: point must be finite");
  impl_->ensure_built();
  return impl_->distance(point);
}

std::vector<double> Scene::distance_batch(const PointsRef& points, std::size_t threads) const {
  if (!points.allFinite()) throw std::invalid_argument("distance: points must be finite");
  impl_->ensure_built();
  const auto n = static_cast<std::size_t>(points.rows());
  std::vector<double> out(n);
  detail::parallel_for(n, threads, 2048, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) out[i] = impl_->distance(points.row(static_cast<Eigen::Index>(i)).transpose());
  });
  return out;
}

}  // namespace riskplan::mapping
