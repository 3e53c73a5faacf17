// The Simulator: prebuilt shapes of the true scene, one run (physics, controller, navigation,
// current, monitor), and the names of outcomes and incidents.
#include "riskplan/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <BulletCollision/CollisionShapes/btBvhTriangleMeshShape.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <Eigen/Geometry>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "controller.hpp"
#include "monitor.hpp"
#include "riskplan/sim/processes.hpp"
#include "riskplan/sim/vehicle.hpp"
#include "simulator_impl.hpp"

namespace riskplan::sim {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::Completed: return "completed";
    case Outcome::Timeout: return "timeout";
    case Outcome::Collision: return "collision";
    case Outcome::Diverged: return "diverged";
  }
  return "?";
}

const char* to_string(IncidentKind k) { return k == IncidentKind::Contact ? "contact" : "near_miss"; }

std::vector<Incident> MonteCarloResult::incidents() const {
  std::vector<Incident> all;
  for (const RunResult& r : runs) all.insert(all.end(), r.incidents.begin(), r.incidents.end());
  return all;
}

namespace {

/// Rotation taking +z to `axis` (unit).
Eigen::Matrix3d z_to(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
}

}  // namespace

Simulator::Impl::Impl(const mapping::Scene& scene, SimConfig cfg)
    : config((cfg.validate(), std::move(cfg))), object_names(scene.object_names()), thrusters(config.vehicle.thrusters) {
  const VehicleParams& v = config.vehicle;
  const double g = config.environment.gravity_mps2;
  added_linear = v.added_mass.head<3>();
  bullet_mass = v.mass_kg + added_linear.mean();
  force_scale = (Eigen::Vector3d::Constant(v.mass_kg) + added_linear).cwiseInverse() * bullet_mass;
  bullet_inertia = v.inertia_kgm2 + v.added_mass.tail<3>();
  weight_n = v.mass_kg * g;
  buoyancy_n = config.environment.water_density_kgpm3 * g * v.displaced_volume_m3;
  hull_half = 0.5 * v.hull_size_m;
  hull_radius = hull_half.norm();
  hull_shape = std::make_unique<btBoxShape>(bt(hull_half));
  hull_geometry = std::make_shared<fcl::Boxd>(v.hull_size_m);

  object_parts.resize(object_names.size());
  const auto& prims = scene.primitives();
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const mapping::Primitive& p = prims[i];
    StaticPart part;
    part.object = p.object;
    switch (p.kind) {
      case mapping::PrimitiveKind::Cylinder:
        shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(p.radius, p.radius, p.half_height)));
        part.geometry = std::make_shared<fcl::Cylinderd>(p.radius, 2.0 * p.half_height);
        part.rotation = z_to(p.axis);
        part.translation = p.center;
        break;
      case mapping::PrimitiveKind::Box:
        shapes.push_back(std::make_unique<btBoxShape>(bt(p.half_extents)));
        part.geometry = std::make_shared<fcl::Boxd>(2.0 * p.half_extents);
        part.rotation = p.rotation;
        part.translation = p.center;
        break;
      case mapping::PrimitiveKind::Sphere:
        shapes.push_back(std::make_unique<btSphereShape>(p.radius));
        part.geometry = std::make_shared<fcl::Sphered>(p.radius);
        part.translation = p.center;
        break;
      case mapping::PrimitiveKind::Capsule: {
        const Eigen::Vector3d axis = p.p1 - p.p0;
        const double len = axis.norm();
        part.translation = 0.5 * (p.p0 + p.p1);
        if (len < 1e-12) {
          shapes.push_back(std::make_unique<btSphereShape>(p.radius));
          part.geometry = std::make_shared<fcl::Sphered>(p.radius);
        } else {
          shapes.push_back(std::make_unique<btCapsuleShapeZ>(p.radius, len));
          part.geometry = std::make_shared<fcl::Capsuled>(p.radius, len);
          part.rotation = z_to(axis / len);
        }
        break;
      }
      case mapping::PrimitiveKind::Mesh: {
        const mapping::TriangleMesh& m = scene.meshes()[static_cast<std::size_t>(p.mesh)];
        auto bm = std::make_unique<BulletMesh>();
        std::vector<fcl::Vector3d> verts;
        std::vector<fcl::Triangle> tris;
        for (const auto& x : m.vertices) {
          bm->vertices.insert(bm->vertices.end(), {x.x(), x.y(), x.z()});
          verts.emplace_back(x);
        }
        for (const auto& t : m.triangles) {
          bm->indices.insert(bm->indices.end(), {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
          tris.emplace_back(t[0], t[1], t[2]);
        }
        bm->array = std::make_unique<btTriangleIndexVertexArray>(
            static_cast<int>(m.triangles.size()), bm->indices.data(), 3 * static_cast<int>(sizeof(int)),
            static_cast<int>(m.vertices.size()), bm->vertices.data(), 3 * static_cast<int>(sizeof(btScalar)));
        shapes.push_back(std::make_unique<btBvhTriangleMeshShape>(bm->array.get(), true));
        meshes.push_back(std::move(bm));
        auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        model->beginModel(static_cast<int>(tris.size()), static_cast<int>(verts.size()));
        model->addSubModel(verts, tris);
        model->endModel();
        part.geometry = model;
        break;
      }
    }
    part.shape = shapes.back().get();
    object_parts[static_cast<std::size_t>(p.object)].push_back(static_cast<int>(parts.size()));
    parts.push_back(std::move(part));
  }
  if (scene.has_seafloor()) {
    has_seafloor = true;
    seafloor_z = scene.seafloor_z();
    seafloor_object = scene.find_object("seafloor");
    shapes.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), seafloor_z));
    seafloor_shape = shapes.back().get();
  }
  for (std::size_t i = 0; i < config.perturbations.size(); ++i) {
    const std::string& name = config.perturbations[i].object;
    const int k = scene.find_object(name);
    const std::string field = "SimConfig.perturbations[" + std::to_string(i) + "].object: ";
    if (k < 0) {
      std::string known;
      for (const auto& n : object_names) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument(field + "no object '" + name + "' in the scene (objects: " + known + ")");
    }
    if (k == seafloor_object) throw std::invalid_argument(field + "the seafloor cannot be perturbed");
    perturbed_objects.push_back(k);
  }
}

double Simulator::Impl::part_distance(const StaticPart& p, const Eigen::Vector3d& offset, const fcl::Transform3d& hull) const {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = p.rotation;
  tf.translation() = p.translation + offset;
  // Unsigned distance (libccd's GJK): FCL 0.7's signed distance runs libccd's EPA on penetrating
  // pairs, which aborts on an assertion for some box-cylinder contacts (fcl issues #322, #578). A
  // pair in contact reports -1 here; its depth comes from FCL's own GJK/EPA contact instead (meshes,
  // and a contact whose depth FCL cannot give, count as touching: 0).
  fcl::DistanceRequestd request;
  request.enable_signed_distance = false;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd result;
  const double d = fcl::distance(hull_geometry.get(), hull, p.geometry.get(), tf, request, result);
  if (d >= 0 || dynamic_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(p.geometry.get())) return std::max(d, 0.0);
  fcl::CollisionRequestd contact(1, true);
  contact.gjk_solver_type = fcl::GST_INDEP;
  fcl::CollisionResultd found;
  double depth = 0.0;
  try {
    fcl::collide(hull_geometry.get(), hull, p.geometry.get(), tf, contact, found);
    for (std::size_t i = 0; i < found.numContacts(); ++i) depth = std::max(depth, found.getContact(i).penetration_depth);
  } catch (const std::exception&) {  // FCL's "failed at this configuration": no depth
    depth = 0.0;
  }
  return std::isfinite(depth) && depth > 0 ? -depth : 0.0;
}

double Simulator::Impl::seafloor_distance(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) const {
  // Lowest point of the box: the centre minus the sum of |R_zj| h_j.
  const double reach = rotation.row(2).cwiseAbs().dot(hull_half);
  return position.z() - reach - seafloor_z;
}

Simulator::Simulator(const mapping::Scene& true_scene, SimConfig config)
    : impl_(std::make_unique<Impl>(true_scene, std::move(config))) {}
Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;
const SimConfig& Simulator::config() const { return impl_->config; }
const std::vector<std::string>& Simulator::object_names() const { return impl_->object_names; }

std::vector<double> Simulator::distances(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                                         const std::vector<ObjectOffset>& offsets) const {
  const Impl& s = *impl_;
  fcl::Transform3d hull = fcl::Transform3d::Identity();
  hull.linear() = rotation;
  hull.translation() = position;
  std::vector<double> out(s.object_names.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < out.size(); ++k) {
    Eigen::Vector3d off = Eigen::Vector3d::Zero();
    for (const ObjectOffset& o : offsets)
      if (o.object == s.object_names[k]) off = o.offset_m;
    if (static_cast<int>(k) == s.seafloor_object) out[k] = s.seafloor_distance(position, rotation);
    for (int p : s.object_parts[k]) out[k] = std::min(out[k], s.part_distance(s.parts[static_cast<std::size_t>(p)], off, hull));
  }
  return out;
}

}  // namespace riskplan::sim
