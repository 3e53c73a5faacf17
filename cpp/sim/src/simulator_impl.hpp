#pragma once
// Internals shared by the riskplan::sim sources: the Simulator's prebuilt data (Bullet shapes and
// FCL geometries of the true scene, shared read-only by the runs; the vehicle's derived constants).
#include <memory>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <fcl/geometry/collision_geometry.h>
#include <fcl/math/geometry.h>

#include "riskplan/mapping/scene.hpp"
#include "riskplan/sim/simulator.hpp"
#include "riskplan/sim/thrusters.hpp"

namespace riskplan::sim {

inline btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Matrix3d eig(const btMatrix3x3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}
inline btMatrix3x3 bt_matrix(const Eigen::Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}

/// One static primitive: its Bullet shape and FCL geometry (shared), its pose before the run's
/// offset, and its object.
struct StaticPart {
  int object = 0;
  btCollisionShape* shape = nullptr;                  // owned by Simulator::Impl::shapes
  std::shared_ptr<fcl::CollisionGeometryd> geometry;  // shared by every run
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

/// A mesh's Bullet data (the arrays must outlive the shape).
struct BulletMesh {
  std::vector<btScalar> vertices;
  std::vector<int> indices;
  std::unique_ptr<btTriangleIndexVertexArray> array;
};

struct Simulator::Impl {
  SimConfig config;
  std::vector<std::string> object_names;
  ThrusterModel thrusters;
  std::vector<StaticPart> parts;
  std::vector<std::vector<int>> object_parts;  // part indices per object
  bool has_seafloor = false;
  int seafloor_object = -1;
  double seafloor_z = 0.0;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<BulletMesh>> meshes;
  btCollisionShape* seafloor_shape = nullptr;  // in `shapes`, when there is a seafloor
  std::unique_ptr<btBoxShape> hull_shape;
  std::shared_ptr<fcl::CollisionGeometryd> hull_geometry;
  Eigen::Vector3d hull_half = Eigen::Vector3d::Zero();
  double hull_radius = 0.0;  // half diagonal of the hull box
  // Vehicle constants: Bullet's mass m_b, the translational force scales m_b / (m + m_A,i), the
  // linear added masses, weight and buoyancy (N).
  double bullet_mass = 0.0;
  Eigen::Vector3d force_scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d added_linear = Eigen::Vector3d::Zero();
  Eigen::Vector3d bullet_inertia = Eigen::Vector3d::Ones();
  double weight_n = 0.0, buoyancy_n = 0.0;
  std::vector<int> perturbed_objects;  // scene object per SimConfig::perturbations entry

  Impl(const mapping::Scene& scene, SimConfig cfg);
  /// FCL (signed where supported) distance of the hull at (position, rotation) to part `p` moved by `offset`.
  double part_distance(const StaticPart& p, const Eigen::Vector3d& offset, const fcl::Transform3d& hull) const;
  /// Seafloor clearance of the hull: lowest corner height above the plane.
  double seafloor_distance(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) const;
};

}  // namespace riskplan::sim
