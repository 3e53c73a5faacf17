#pragma once
/// @file
/// The true scene: analytic primitives (cylinders, boxes, spheres, capsules), triangle meshes and
/// a seafloor plane, grouped into named objects, with batch ray casting and point-to-surface
/// distance queries accelerated by a bounding volume hierarchy (BVH) over primitives and mesh
/// triangles. Frames: world, metres, z up; yaw is a rotation about +z, counter-clockwise.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "riskplan/mapping/mesh.hpp"
#include "riskplan/mapping/types.hpp"

namespace riskplan::mapping {

enum class PrimitiveKind : std::uint8_t { Cylinder, Box, Sphere, Capsule, Mesh };

/// One primitive of the scene. Only the fields of its kind are meaningful:
/// - Cylinder: `center` (middle of the axis), `axis` (unit), `radius`, `half_height`; closed by
///   two flat caps.
/// - Box: `center`, `rotation` (box frame to world), `half_extents` (box frame).
/// - Sphere: `center`, `radius`.
/// - Capsule: segment `p0`–`p1`, `radius`.
/// - Mesh: `mesh` (index into Scene::meshes(), vertices already in world coordinates).
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::Sphere;
  int object = 0;  ///< index into Scene::object_names()
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double half_height = 0.0;
  int mesh = -1;
};

/// Placement of a mesh: the file's coordinates are scaled, rotated by `yaw_rad` about +z and then
/// translated by (x, y, z).
struct MeshPose {
  double x = 0.0, y = 0.0, z = 0.0, yaw_rad = 0.0;
};

/// The nearest intersection of one ray.
struct RayHit {
  double distance = std::numeric_limits<double>::infinity();  ///< along the ray (m); inf on a miss
  Eigen::Vector3d point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Unit surface normal at the hit, oriented against the ray (normal · direction <= 0); NaN on
  /// a miss. For a ray leaving a solid from inside this is the inward normal.
  Eigen::Vector3d normal = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int object = -1;     ///< index into Scene::object_names(), -1 on a miss
  int primitive = -1;  ///< index into Scene::primitives(); Scene::kSeafloor for the seafloor
  bool hit() const { return object >= 0; }
};

/// Results of a batch ray cast, one row per ray.
struct RaycastResult {
  std::vector<double> distance;  ///< inf for a miss
  Points point;                  ///< NaN rows for a miss
  Points normal;                 ///< NaN rows for a miss
  std::vector<int> object;       ///< -1 for a miss
  std::vector<int> primitive;    ///< -1 for a miss, Scene::kSeafloor for the seafloor
};

class Scene;
namespace detail {
/// Scene::raycast without argument checks or normalisation, for the sonar's inner loop: the
/// direction must be unit length, the inputs finite, and Scene::build() must have run.
RayHit raycast_unchecked(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_direction,
                         double max_range);
}  // namespace detail

/// A set of named objects made of primitives, meshes and an optional seafloor plane.
///
/// Building is incremental (`add_*`); the BVH is rebuilt lazily by the first query after a
/// change (thread-safe: concurrent const queries are allowed, but not concurrent with `add_*`).
/// Surfaces are two-sided: a ray starting inside a solid hits its boundary on the way out.
class Scene {
 public:
  /// Primitive index reported for hits on the seafloor.
  static constexpr int kSeafloor = -2;

  Scene();
  ~Scene();
  Scene(const Scene& other);
  Scene& operator=(const Scene& other);
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;

  /// A box with the given centre, half extents (> 0, box frame) and yaw about +z. Returns the
  /// primitive index. An empty `object` makes a new object named "<kind>_<primitive index>".
  int add_box(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extents, double yaw_rad = 0.0,
              const std::string& object = "");
  /// A closed cylinder: `center` is the middle of its axis, `height` its full length along `axis`
  /// (normalised here; default +z).
  int add_cylinder(const Eigen::Vector3d& center, double radius, double height,
                   const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ(), const std::string& object = "");
  int add_sphere(const Eigen::Vector3d& center, double radius, const std::string& object = "");
  /// All points within `radius` of the segment p0–p1 (p0 == p1 gives a sphere).
  int add_capsule(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius, const std::string& object = "");
  /// A triangle mesh read from an OBJ or STL file (see mesh.hpp), placed by `pose` and `scale`.
  int add_mesh(const std::string& path, const MeshPose& pose = {}, double scale = 1.0, const std::string& object = "");
  /// A triangle mesh given in memory (same placement rules as the file version).
  int add_mesh(TriangleMesh mesh, const MeshPose& pose = {}, double scale = 1.0, const std::string& object = "");
  /// The seafloor, the infinite horizontal plane z = z0 (object "seafloor"). Calling it again
  /// moves the plane.
  void add_seafloor(double z0);

  bool has_seafloor() const;
  double seafloor_z() const;  ///< NaN without a seafloor
  const std::vector<std::string>& object_names() const;
  /// Index of the named object, or -1.
  int find_object(const std::string& name) const;
  const std::vector<Primitive>& primitives() const;
  const std::vector<TriangleMesh>& meshes() const;  ///< world coordinates
  std::size_t num_triangles() const;
  /// Bounds of all finite primitives; with a seafloor, z extends down to z0 (x/y unchanged).
  Aabb bounds() const;

  /// The nearest hit of the ray origin + t·direction, 0 <= t <= max_range (direction is
  /// normalised here and must be non-zero). O(log n) expected with the BVH.
  RayHit raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const;
  /// Batch version over rows on `threads` threads (0: all cores); results do not depend on it.
  /// (Python: Scene.raycast.)
  RaycastResult raycast_batch(const PointsRef& origins, const PointsRef& directions, double max_range,
                        std::size_t threads = 0) const;
  /// Unsigned distance (m) from `point` to the nearest surface (primitive boundary, triangle or
  /// seafloor); inf for an empty scene.
  double distance(const Eigen::Vector3d& point) const;
  /// Batch version (Python: Scene.distance).
  std::vector<double> distance_batch(const PointsRef& points, std::size_t threads = 0) const;

  /// Builds the BVH now (queries do it on demand).
  void build() const;

 private:
  int object_index(const std::string& name, const char* kind);
  friend RayHit detail::raycast_unchecked(const Scene&, const Eigen::Vector3d&, const Eigen::Vector3d&, double);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace riskplan::mapping
