// One run's Bullet world: static structures, the vehicle body, and the hydrodynamic, restoring and
// thruster forces applied in the pre-tick callback (formulation in simulator.hpp).
#include "riskplan/sim/vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "simulator_impl.hpp"

namespace riskplan::sim {

namespace {
/// One vehicle and a few nearby structures need small pools (the defaults allocate and clear
/// megabytes per world).
btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

/// A dispatcher whose narrow phase can be switched off while the structures are out of reach.
struct Dispatcher : btCollisionDispatcher {
  using btCollisionDispatcher::btCollisionDispatcher;
  bool far = false;
  static void near_callback(btBroadphasePair& pair, btCollisionDispatcher& d, const btDispatcherInfo& info) {
    if (!static_cast<Dispatcher&>(d).far) return btCollisionDispatcher::defaultNearCallback(pair, d, info);
    // Far: no narrow phase, and no stale contact points from an earlier touch left for the solver.
    if (pair.m_algorithm) {
      btManifoldArray manifolds;
      pair.m_algorithm->getAllContactManifolds(manifolds);
      for (int i = 0; i < manifolds.size(); ++i) manifolds[i]->clearManifold();
    }
  }
};

/// Bullet's world without the two predictions this vehicle does not use: continuous collision
/// detection (the hull moves about a centimetre per step against structures tens of centimetres
/// thick; Simulator::run's monitor bounds the motion) and velocity damping (zero: the
/// hydrodynamics damp). Each prediction integrates the body's transform once more per step.
struct World : btDiscreteDynamicsWorld {
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  void predictUnconstraintMotion(btScalar) override {}
  void createPredictiveContacts(btScalar) override { releasePredictiveContacts(); }
};

}  // namespace

struct VehicleSim::Impl {
  const Simulator::Impl& sim;
  btDefaultCollisionConfiguration collision_config{small_pools()};
  Dispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  World world{&dispatcher, &broadphase, &solver, &collision_config};
  std::unique_ptr<btCompoundShape> structures;  // this run's placement of the shared primitive shapes
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::unique_ptr<btRigidBody> body;
  double dt;
  double thrust_alpha;  // 1 - exp(-dt / tau)
  long steps = 0;  // time = steps * dt (no accumulated rounding)
  Eigen::Vector3d current = Eigen::Vector3d::Zero();
  Eigen::VectorXd demand, thrust;
  Vector6d extra = Vector6d::Zero();
  bool use_thrusters = true;
  double thrust_power = 0.0;  // W, at the thrusts of the last step

  Impl(const Simulator::Impl& s, const std::vector<ObjectOffset>& offsets);
  ~Impl() {
    world.removeRigidBody(body.get());
    for (auto& b : statics) world.removeRigidBody(b.get());
  }
  void apply_forces();
  static void pre_tick(btDynamicsWorld* w, btScalar) { static_cast<Impl*>(w->getWorldUserInfo())->apply_forces(); }
};

VehicleSim::Impl::Impl(const Simulator::Impl& s, const std::vector<ObjectOffset>& offsets)
    : sim(s),
      dt(s.config.options.step_s),
      thrust_alpha(-std::expm1(-s.config.options.step_s / s.config.vehicle.thrusters.time_constant_s)),
      demand(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.thrusters.size()))),
      thrust(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.thrusters.size()))) {
  dispatcher.setNearCallback(&Dispatcher::near_callback);
  world.setGravity(btVector3(0, 0, 0));
  world.getDispatchInfo().m_useContinuous = false;
  world.setForceUpdateAllAabbs(false);
  world.setInternalTickCallback(&Impl::pre_tick, this, true);
  std::vector<Eigen::Vector3d> offset(s.object_names.size(), Eigen::Vector3d::Zero());
  for (const ObjectOffset& o : offsets)
    for (std::size_t k = 0; k < s.object_names.size(); ++k)
      if (s.object_names[k] == o.object) offset[k] = o.offset_m;
  auto add_static = [&](btCollisionShape* shape, const btTransform& tr) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
    info.m_startWorldTransform = tr;
    info.m_friction = 0.5;
    info.m_restitution = 0.0;
    statics.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(statics.back().get());
    statics.back()->setActivationState(ISLAND_SLEEPING);
  };
  // All primitives in one static compound (its own AABB tree finds the children near the hull),
  // so Bullet's per-step loops over collision objects see three objects, not one per primitive.
  if (!s.parts.empty()) {
    structures = std::make_unique<btCompoundShape>(true, static_cast<int>(s.parts.size()));
    for (const StaticPart& p : s.parts)
      structures->addChildShape(btTransform(bt_matrix(p.rotation), bt(p.translation + offset[static_cast<std::size_t>(p.object)])),
                                p.shape);
    add_static(structures.get(), btTransform::getIdentity());
  }
  if (s.seafloor_shape) add_static(s.seafloor_shape, btTransform::getIdentity());

  btRigidBody::btRigidBodyConstructionInfo info(s.bullet_mass, nullptr, s.hull_shape.get(), bt(s.bullet_inertia));
  info.m_friction = 0.5;
  info.m_restitution = 0.0;
  body = std::make_unique<btRigidBody>(info);
  body->setActivationState(DISABLE_DEACTIVATION);
  body->setSleepingThresholds(0, 0);
  body->setDamping(0, 0);
  body->setFlags(body->getFlags() | BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY | BT_DISABLE_WORLD_GRAVITY);
  body->setGravity(btVector3(0, 0, 0));
  world.addRigidBody(body.get());
}

void VehicleSim::Impl::apply_forces() {
  const VehicleParams& v = sim.config.vehicle;
  const btTransform& tr = body->getWorldTransform();
  const Eigen::Matrix3d R = eig(tr.getBasis());
  const Eigen::Vector3d w = R.transpose() * eig(body->getAngularVelocity());
  const Eigen::Vector3d vr = R.transpose() * (eig(body->getLinearVelocity()) - current);
  Vector6d nu;
  nu << vr, w;

  Vector6d tau = extra;
  if (use_thrusters) {
    const double fmax = sim.thrusters.max_thrust_n();
    double p = 0.0;
    for (Eigen::Index j = 0; j < thrust.size(); ++j) {
      thrust[j] += (std::clamp(demand[j], -fmax, fmax) - thrust[j]) * thrust_alpha;
      const double a = std::abs(thrust[j]);
      p += a * std::sqrt(a);
    }
    thrust_power = sim.config.vehicle.thrusters.power_coefficient * p;  // ThrusterModel::power_w, fused
    tau.noalias() += sim.thrusters.matrix() * thrust;
  }
  tau -= (v.linear_damping + v.quadratic_damping.cwiseProduct(nu.cwiseAbs())).cwiseProduct(nu);
  // Restoring: weight at the CG, buoyancy at the CB (body axes of the world's "down").
  const Eigen::Vector3d down = -R.row(2).transpose();
  const Eigen::Vector3d buoyancy = -sim.buoyancy_n * down;
  Eigen::Vector3d force = tau.head<3>() + sim.weight_n * down + buoyancy;
  Eigen::Vector3d torque = tau.tail<3>() + v.center_of_buoyancy_m.cross(buoyancy);
  // Added mass: Coriolis of the linear added mass, and the Munk moment.
  const Eigen::Vector3d a = sim.added_linear.cwiseProduct(vr);
  force += sim.added_linear.cwiseProduct(w.cross(vr)) - w.cross(a);
  torque -= vr.cross(a);
  force = force.cwiseProduct(sim.force_scale);
  body->applyCentralForce(bt(R * force));
  body->applyTorque(bt(R * torque));
}

VehicleSim::VehicleSim(const Simulator& simulator, const std::vector<ObjectOffset>& offsets)
    : impl_(std::make_unique<Impl>(simulator.impl(), offsets)) {}
VehicleSim::~VehicleSim() = default;

void VehicleSim::reset(const Eigen::Vector3d& position_m, const Eigen::Quaterniond& attitude, const Vector6d& body_velocity) {
  const Eigen::Quaterniond q = attitude.normalized();
  btTransform tr(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(position_m));
  Impl& s = *impl_;
  s.body->setWorldTransform(tr);
  s.body->setInterpolationWorldTransform(tr);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  s.body->setLinearVelocity(bt(R * body_velocity.head<3>()));
  s.body->setAngularVelocity(bt(R * body_velocity.tail<3>()));
  s.body->setInterpolationLinearVelocity(s.body->getLinearVelocity());
  s.body->setInterpolationAngularVelocity(s.body->getAngularVelocity());
  s.body->clearForces();
  s.thrust.setZero();
  s.demand.setZero();
  s.thrust_power = 0.0;
  s.steps = 0;
}

void VehicleSim::set_structures_far(bool far) { impl_->dispatcher.far = far; }

void VehicleSim::set_current(const Eigen::Vector3d& current_mps) { impl_->current = current_mps; }

void VehicleSim::step(const Eigen::Ref<const Eigen::VectorXd>& thrust_demand_n, const Vector6d& extra_wrench) {
  Impl& s = *impl_;
  s.demand = thrust_demand_n;
  s.extra = extra_wrench;
  s.use_thrusters = true;
  s.world.stepSimulation(s.dt, 1, s.dt);
  ++s.steps;
}

void VehicleSim::step_wrench(const Vector6d& wrench) {
  Impl& s = *impl_;
  s.extra = wrench;
  s.use_thrusters = false;
  s.thrust_power = 0.0;
  s.world.stepSimulation(s.dt, 1, s.dt);
  ++s.steps;
}

double VehicleSim::time_s() const { return static_cast<double>(impl_->steps) * impl_->dt; }
Eigen::Vector3d VehicleSim::position() const { return eig(impl_->body->getWorldTransform().getOrigin()); }
Eigen::Quaterniond VehicleSim::attitude() const {
  const btQuaternion q = impl_->body->getWorldTransform().getRotation();
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z());
}
Eigen::Matrix3d VehicleSim::rotation() const { return eig(impl_->body->getWorldTransform().getBasis()); }
Eigen::Vector3d VehicleSim::velocity() const { return eig(impl_->body->getLinearVelocity()); }
Eigen::Vector3d VehicleSim::angular_velocity() const { return eig(impl_->body->getAngularVelocity()); }
Vector6d VehicleSim::body_velocity() const {
  const Eigen::Matrix3d R = rotation();
  Vector6d nu;
  nu << R.transpose() * velocity(), R.transpose() * angular_velocity();
  return nu;
}
const Eigen::VectorXd& VehicleSim::thrust_n() const { return impl_->thrust; }
double VehicleSim::power_w() const { return impl_->thrust_power + impl_->sim.config.vehicle.thrusters.hotel_power_w; }
int VehicleSim::contact_points() const {
  int n = 0;
  for (int i = 0; i < impl_->dispatcher.getNumManifolds(); ++i) n += impl_->dispatcher.getManifoldByIndexInternal(i)->getNumContacts();
  return n;
}

}  // namespace riskplan::sim
