#include "twin/bullet_world.h"
#include "twin/hand_contact.h"

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "twin/bullet_convert.h"

namespace egotwin::twin {

namespace {

// Bullet needs positive mass and inertia on every moving body; links the
// URDF leaves without inertia (Inspire's tips) get these.
constexpr double kMinMass = 1e-4;      // kg
constexpr double kMinInertia = 1e-9;   // kg m^2

// The robot's links collide with the scene but not with each other here:
// the collision audit checks self-contact on its own geometry.
constexpr int kRobotGroup = 2;
constexpr int kRobotMask = ~kRobotGroup;

// Bullet's contact breaking threshold (a global of Bullet's, the same for
// every World): pairs closer than this get (speculative) contact points and
// broadphase bounds grow by it. Bullet's 2 cm made nearly every pair of one
// hand's links overlap; 5 mm still covers 5 m/s of closing speed per step
// at 1 kHz, over ten times a finger's.
constexpr double kContactThreshold = 0.005;  // m

// The mimic gears' error reduction: the share of a follower's offset from
// multiplier * leader + offset taken out per step.
constexpr double kGearErp = 0.2;

using bullet::bt;
using bullet::eig;

// Which pairs of the robot's own links may collide: a table over link
// indices; everything else (the scene) by Bullet's group and mask.
struct RobotPairFilter : btOverlapFilterCallback {
  const btMultiBody* body = nullptr;
  int links = 0;
  std::vector<char> allowed;  // links x links

  bool needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const override {
    const auto* ca = btMultiBodyLinkCollider::upcast(static_cast<btCollisionObject*>(a->m_clientObject));
    const auto* cb = btMultiBodyLinkCollider::upcast(static_cast<btCollisionObject*>(b->m_clientObject));
    if (ca && cb && ca->m_multiBody == body && cb->m_multiBody == body)
      return allowed[(ca->m_link + 1) * links + (cb->m_link + 1)] != 0;
    return (a->m_collisionFilterGroup & b->m_collisionFilterMask) != 0 &&
           (b->m_collisionFilterGroup & a->m_collisionFilterMask) != 0;
  }
};

btQuaternion btRotation(const Eigen::Matrix3d& R) {
  btQuaternion q;
  bt(R).getRotation(q);
  return q;
}

// The body frame Bullet uses for a link: at its centre of mass, along the
// principal axes of inertia, in the link frame (X_LB), with the principal moments.
struct Body {
  Eigen::Isometry3d X_LB = Eigen::Isometry3d::Identity();
  double mass = kMinMass;
  Eigen::Vector3d inertia = Eigen::Vector3d::Constant(kMinInertia);
  // The same inertia about the centre of mass in link axes, for the inverse dynamics.
  Eigen::Matrix3d inertiaInLink() const {
    return X_LB.linear() * inertia.asDiagonal() * X_LB.linear().transpose();
  }
};

Body bodyOf(const Inertial& in) {
  Body b;
  if (!in.present || in.mass <= kMinMass) return b;
  b.mass = in.mass;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(in.inertia);
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  b.X_LB = in.X_LCom;
  b.X_LB.linear() = in.X_LCom.linear() * axes;
  b.inertia = eigen.eigenvalues().cwiseMax(kMinInertia);
  return b;
}

// The dynamics world, with collision detection switched off where nothing
// in it can collide (hand contact on the drive, or none): the robot meets
// no scene here, so the links' bounds and the broadphase would be work for
// no contact. The colliders stay (Bullet's islands and constraints hang on
// them).
class RobotDynamicsWorld : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  bool detect_collisions = true;
  void performDiscreteCollisionDetection() override {
    if (detect_collisions) btMultiBodyDynamicsWorld::performDiscreteCollisionDetection();
  }
};

}  // namespace

struct World::Impl {
  RobotPairFilter filter;  // hand self-contact pairs; outlives the world that points to it
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  RobotDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btMultiBody* body = nullptr;
  std::vector<Body> bodies;                // per link
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;     // per coordinate, null for followers or without motor rows
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;  // limits and gears
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::map<const TriangleMesh*, btConvexHullShape*> hulls;
  std::vector<int> q_link;                 // coordinate -> Bullet link index
  KinematicsData kinematics;               // scratch for gravity compensation and inverse dynamics
  std::unique_ptr<HandContact> hand_contact;  // hand self-contact on the drive; null with Bullet's rows or none
  Eigen::VectorXd q, qd, qdd, tau, tau_gravity, zero;
  Eigen::VectorXd q_target, qd_target;     // the PD's targets, rad or m and per s, (nq)
  Eigen::VectorXd effort, speed;           // per coordinate: N m or N, rad/s or m/s
  // Inverse dynamics scratch, per link, in the root frame: angular velocity
  // and acceleration, the centre of mass's acceleration, and the force and
  // moment about the root origin that the link's joint carries.
  std::vector<Eigen::Vector3d> w, dw, a, force, moment;
  std::vector<Eigen::Matrix3d> inertia_L;  // per link, about the centre of mass, link axes
  std::vector<std::vector<int>> followers;  // per coordinate: its mimic followers
  // Torque caps in driveJoints(): the capped actuators, their caps, M d_s.
  Eigen::VectorXd tau0, direction;
  std::vector<int> capped, column_of;  // column_of: per coordinate, its M d_s in inertia_columns, or -1
  std::vector<double> cap;              // N m or N, signed
  std::vector<Eigen::VectorXd> inertia_columns;

  explicit Impl(const RobotModel& m)
      : kinematics(m), q(m.nq), qd(m.nq), qdd(m.nq), tau(m.nq), tau_gravity(m.nq), zero(Eigen::VectorXd::Zero(m.nq)),
        q_target(Eigen::VectorXd::Zero(m.nq)), qd_target(Eigen::VectorXd::Zero(m.nq)), effort(m.nq), speed(m.nq),
        followers(m.nq), tau0(m.nq), direction(m.nq), column_of(m.nq, -1) {
    for (int c = 0; c < m.nq; ++c)
      if (m.isMimic(c)) followers[m.q_mimic_leader[c]].push_back(c);
    const std::size_t n = m.link_name.size();
    for (auto* v : {&w, &dw, &a, &force, &moment}) v->assign(n, Eigen::Vector3d::Zero());
  }

  ~Impl() {
    for (auto& c : constraints) world.removeMultiBodyConstraint(c.get());
    for (auto& m : motors)
      if (m) world.removeMultiBodyConstraint(m.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    if (body) {
      world.removeMultiBody(body);
      delete body;
    }
  }

  btConvexHullShape* hull(const TriangleMesh& mesh) {
    auto it = hulls.find(&mesh);
    if (it != hulls.end()) return it->second;
    auto shape = bullet::convexHull(mesh);
    auto* raw = shape.get();
    shapes.push_back(std::move(shape));
    hulls[&mesh] = raw;
    return raw;
  }

  // Collision shape of a link in its body frame, or null when it has none.
  btCollisionShape* linkShape(const std::vector<Geometry>& geometry, const Body& b) {
    if (geometry.empty()) return nullptr;
    auto compound = std::make_unique<btCompoundShape>();
    const Eigen::Isometry3d X_BL = b.X_LB.inverse();
    for (const auto& g : geometry) {
      btCollisionShape* child = nullptr;
      switch (g.kind) {
        case GeometryKind::kMesh:
          if (g.mesh) child = hull(*g.mesh);
          break;
        case GeometryKind::kBox:
          shapes.push_back(std::make_unique<btBoxShape>(bt(Eigen::Vector3d(g.size / 2))));
          child = shapes.back().get();
          break;
        case GeometryKind::kCylinder:
          shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(g.size.x(), g.size.x(), g.size.z() / 2)));
          child = shapes.back().get();
          break;
        case GeometryKind::kSphere:
          shapes.push_back(std::make_unique<btSphereShape>(g.size.x()));
          child = shapes.back().get();
          break;
      }
      if (child) compound->addChildShape(bt(X_BL * g.X_LG), child);
    }
    if (compound->getNumChildShapes() == 0) return nullptr;
    shapes.push_back(std::move(compound));
    return shapes.back().get();
  }

  // Bullet's limit rows are velocity-level and solved by projected
  // Gauss-Seidel with a fixed iteration count: when a heavy arm jerks a hand
  // whose links weigh grams (Inspire), 30 iterations leave the finger rows
  // unconverged and a finger passes its stop by a tenth of a radian. So after
  // each step a coordinate past a limit is put back on it and its outward
  // velocity removed: an inelastic stop, as the real joint's hard stop is.
  void enforceLimits(const RobotModel& m) {
    for (int c = 0; c < m.nq; ++c) {
      if (m.joint_type[m.q_joint[c]] == JointType::kContinuous) continue;
      const int b = q_link[c];
      const double q = body->getJointPos(b), qd = body->getJointVel(b);
      if (q < m.q_lower[c]) {
        body->setJointPos(b, m.q_lower[c]);
        if (qd < 0) body->setJointVel(b, 0);
      } else if (q > m.q_upper[c]) {
        body->setJointPos(b, m.q_upper[c]);
        if (qd > 0) body->setJointVel(b, 0);
      }
    }
  }

  // Recursive Newton-Euler on our own kinematics and Bullet's bodies: the
  // joint torques (out) that give accelerations qdd at (q, qd) on the fixed
  // base, with the base accelerating at -g (so gravity is included).
  void inverseDynamics(const RobotModel& m, const Eigen::VectorXd& qdd_in, const Eigen::Vector3d& g,
                       bool with_velocity, Eigen::VectorXd& out) {
    const int n = static_cast<int>(m.link_name.size());
    const auto& X = kinematics.X_WL;
    w[0].setZero();
    dw[0].setZero();
    a[0] = -g;
    for (int l = 1; l < n; ++l) {
      const int p = m.link_parent[l], j = m.link_joint[l], c = m.joint_q[j];
      const Eigen::Vector3d c_p = X[p] * bodies[p].X_LB.translation();
      const Eigen::Vector3d c_l = X[l] * bodies[l].X_LB.translation();
      const double v = c >= 0 && with_velocity ? qd[c] : 0, acc = c >= 0 ? qdd_in[c] : 0;
      const Eigen::Vector3d z = X[l].linear() * m.joint_axis[j];
      if (c >= 0 && m.joint_type[j] == JointType::kPrismatic) {
        const Eigen::Vector3d r = c_l - c_p;
        w[l] = w[p];
        dw[l] = dw[p];
        a[l] = a[p] + dw[p].cross(r) + w[p].cross(w[p].cross(r)) + 2 * w[p].cross(z * v) + z * acc;
        continue;
      }
      // The joint origin is fixed on the parent; the child turns about it.
      const Eigen::Vector3d o = X[l].translation(), r_po = o - c_p, r_ol = c_l - o;
      const Eigen::Vector3d a_o = a[p] + dw[p].cross(r_po) + w[p].cross(w[p].cross(r_po));
      w[l] = w[p] + z * v;
      dw[l] = dw[p] + z * acc + w[p].cross(z * v);
      a[l] = a_o + dw[l].cross(r_ol) + w[l].cross(w[l].cross(r_ol));
    }
    for (int l = 0; l < n; ++l) {
      force[l].setZero();
      moment[l].setZero();
    }
    for (int l = n - 1; l > 0; --l) {
      const Eigen::Matrix3d R = X[l].linear();
      const Eigen::Vector3d c_l = X[l] * bodies[l].X_LB.translation();
      const Eigen::Matrix3d I = R * inertia_L[l] * R.transpose();
      const Eigen::Vector3d f = bodies[l].mass * a[l];
      force[l] += f;
      moment[l] += c_l.cross(f) + I * dw[l] + w[l].cross(I * w[l]);
      const int p = m.link_parent[l], j = m.link_joint[l], c = m.joint_q[j];
      if (c >= 0) {
        const Eigen::Vector3d z = X[l].linear() * m.joint_axis[j];
        out[c] = m.joint_type[j] == JointType::kPrismatic
                     ? z.dot(force[l])
                     : z.dot(moment[l] - X[l].translation().cross(force[l]));
      }
      force[p] += force[l];
      moment[p] += moment[l];
    }
  }

  // The default drive's step: Bullet's articulated-body algorithm and
  // integrator on the multibody alone (what btMultiBodyDynamicsWorld does
  // for it when it has no constraint rows and nothing to collide), without
  // the world's islands, solver setup and collider updates.
  bool direct = false;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  void stepBody(double h, double gravity_z) {
    if (gravity_z != 0)
      for (int j = 0; j < body->getNumLinks(); ++j)
        body->addLinkForce(j, btVector3(0, 0, gravity_z * body->getLinkMass(j)));
    body->computeAccelerationsArticulatedBodyAlgorithmMultiDof(h, scratch_r, scratch_v, scratch_m, false, false, false);
    body->processDeltaVeeMultiDof2();
    body->stepPositionsMultiDof(h);
    body->clearForcesAndTorques();
  }

  void updateTransforms() {
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    body->forwardKinematics(scratch_q, scratch_m);
    body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }
};

std::vector<std::pair<int, int>> handSelfContactPairs(const RobotModel& m) {
  const int nlinks = static_cast<int>(m.link_name.size());
  const std::vector<int> bodies = m.rigidBodies();
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < nlinks; ++a)
    for (int b = a + 1; b < nlinks; ++b)
      if (!m.link_mount[a].empty() && m.link_mount[a] == m.link_mount[b] && !m.adjacentBodies(bodies, a, b))
        pairs.emplace_back(a, b);
  return pairs;
}

World::World(std::shared_ptr<const RobotModel> model, WorldOptions options)
    : model_(std::move(model)), options_(options), impl_(std::make_unique<Impl>(*model_)) {
  gContactBreakingThreshold = kContactThreshold;
  const RobotModel& m = *model_;
  if (options_.physics_hz <= 0 || options_.control_hz <= 0 || options_.control_hz > options_.physics_hz)
    throw std::invalid_argument("World: need 0 < control_hz <= physics_hz");
  Impl& w = *impl_;
  const int nlinks = static_cast<int>(m.link_name.size());
  for (const auto& in : m.link_inertial) w.bodies.push_back(bodyOf(in));

  const Body& root = w.bodies[0];
  w.body = new btMultiBody(nlinks - 1, root.mass, bt(root.inertia), /*fixedBase=*/true,
                           /*canSleep=*/false);
  w.body->setBaseWorldTransform(bt(root.X_LB));

  for (int l = 1; l < nlinks; ++l) {
    const int j = m.link_joint[l];
    const Body& parent = w.bodies[m.link_parent[l]];
    const Body& child = w.bodies[l];
    // Child body in the parent body at q = 0, and the pieces Bullet wants.
    const Eigen::Isometry3d X_PbCb = parent.X_LB.inverse() * m.joint_X_PJ[j] * child.X_LB;
    const btQuaternion rot_parent_to_this = btRotation(X_PbCb.linear().transpose());
    const Eigen::Vector3d pivot_in_parent = parent.X_LB.inverse() * m.joint_X_PJ[j].translation();
    const Eigen::Matrix3d R_BL = child.X_LB.linear().transpose();
    const Eigen::Vector3d pivot_to_com = R_BL * child.X_LB.translation();
    const Eigen::Vector3d axis = R_BL * m.joint_axis[j];
    const int b = l - 1, pb = m.link_parent[l] - 1;
    switch (m.joint_type[j]) {
      case JointType::kFixed:
        w.body->setupFixed(b, child.mass, bt(child.inertia), pb, rot_parent_to_this,
                           bt(pivot_in_parent), bt(pivot_to_com));
        break;
      case JointType::kRevolute:
      case JointType::kContinuous:
        w.body->setupRevolute(b, child.mass, bt(child.inertia), pb, rot_parent_to_this, bt(axis),
                              bt(pivot_in_parent), bt(pivot_to_com), true);
        break;
      case JointType::kPrismatic:
        w.body->setupPrismatic(b, child.mass, bt(child.inertia), pb, rot_parent_to_this, bt(axis),
                               bt(pivot_in_parent), bt(pivot_to_com), true);
        break;
    }
  }
  w.body->finalizeMultiDof();
  w.body->setLinearDamping(0);
  w.body->setAngularDamping(0);
  w.body->setHasSelfCollision(bulletHandContact());
  w.world.detect_collisions = bulletHandContact();
  w.direct = !options_.motor_rows && !bulletHandContact();
  if (options_.hand_self_contact && !bulletHandContact())
    w.hand_contact = std::make_unique<HandContact>(model_);
  if (bulletHandContact()) {
    w.filter.body = w.body;
    w.filter.links = nlinks;
    w.filter.allowed.assign(static_cast<std::size_t>(nlinks) * nlinks, 0);
    for (const auto& [a, b] : handSelfContactPairs(m)) w.filter.allowed[a * nlinks + b] = w.filter.allowed[b * nlinks + a] = 1;
    w.world.getPairCache()->setOverlapFilterCallback(&w.filter);
  }
  w.world.addMultiBody(w.body);
  w.world.setGravity(btVector3(0, 0, options_.gravity ? -9.81 : 0));
  w.world.getSolverInfo().m_numIterations = options_.solver_iterations;
  w.world.getSolverInfo().m_leastSquaresResidualThreshold = options_.solver_residual;

  for (int l = 0; l < nlinks; ++l) {
    btCollisionShape* shape = w.linkShape(m.link_collisions[l], w.bodies[l]);
    if (!shape) continue;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(w.body, l - 1);
    collider->setCollisionShape(shape);
    w.world.addCollisionObject(collider.get(), kRobotGroup, kRobotMask);
    if (l == 0) w.body->setBaseCollider(collider.get());
    else w.body->getLink(l - 1).m_collider = collider.get();
    w.colliders.push_back(std::move(collider));
  }

  const double h = 1.0 / options_.physics_hz;
  for (const Body& b : w.bodies) w.inertia_L.push_back(b.inertiaInLink());
  w.q_link.resize(m.nq);
  w.motors.resize(m.nq);
  for (int c = 0; c < m.nq; ++c) {
    const int j = m.q_joint[c];
    const int b = m.joint_child[j] - 1;
    w.q_link[c] = b;
    w.effort[c] = m.joint_effort[j] > 0 ? m.joint_effort[j] : options_.default_effort;
    w.speed[c] = m.joint_velocity[j] > 0 ? m.joint_velocity[j] : options_.default_velocity;
    if (w.direct) continue;  // limits and gears are the drive's (driveJoints)
    if (options_.limit_rows && m.joint_type[j] != JointType::kContinuous) {
      w.constraints.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
          w.body, b, m.q_lower[c], m.q_upper[c]));
      w.world.addMultiBodyConstraint(w.constraints.back().get());
    }
    if (m.isMimic(c)) {
      // Bullet's gear row holds q_this + ratio * q_other at the relative
      // target: q = multiplier * q_leader + offset.
      const int leader_b = m.joint_child[m.q_joint[m.q_mimic_leader[c]]] - 1;
      auto gear = std::make_unique<btMultiBodyGearConstraint>(
          w.body, b, w.body, leader_b, btVector3(0, 0, 0), btVector3(0, 0, 0),
          btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
      gear->setGearRatio(-m.q_mimic_multiplier[c]);
      gear->setRelativePositionTarget(m.q_mimic_offset[c]);
      gear->setErp(kGearErp);
      gear->setMaxAppliedImpulse(1e3);
      w.world.addMultiBodyConstraint(gear.get());
      w.constraints.push_back(std::move(gear));
      continue;
    }
    if (!options_.motor_rows) continue;
    w.motors[c] = std::make_unique<btMultiBodyJointMotor>(w.body, b, 0, 0.0, w.effort[c] * h);
    // The motor never asks for more than the joint's rated speed: a far
    // target is approached at that speed, not in one step.
    w.motors[c]->setRhsClamp(w.speed[c]);
    w.world.addMultiBodyConstraint(w.motors[c].get());
  }
  reset(m.neutralConfiguration());
}

World::~World() = default;

void World::reset(const Eigen::VectorXd& q) {
  const RobotModel& m = *model_;
  if (q.size() != m.nq) throw std::invalid_argument("World::reset: q has the wrong size");
  for (int c = 0; c < m.nq; ++c) {
    impl_->body->setJointPos(impl_->q_link[c], q[c]);
    impl_->body->setJointVel(impl_->q_link[c], 0);
  }
  impl_->body->clearForcesAndTorques();
  impl_->body->clearVelocities();
  impl_->updateTransforms();
  setTargets(q);
  time_ = 0;
}

void World::setTargets(const Eigen::VectorXd& q_target) {
  setTargets(q_target, Eigen::VectorXd::Zero(model_->nq));
}

void World::setTargets(const Eigen::VectorXd& q_target, const Eigen::VectorXd& qd_target) {
  const RobotModel& m = *model_;
  if (q_target.size() != m.nq || qd_target.size() != m.nq)
    throw std::invalid_argument("World::setTargets: targets have the wrong size");
  if (!q_target.allFinite() || !qd_target.allFinite())
    throw std::invalid_argument("World::setTargets: non-finite target");
  for (int c = 0; c < m.nq; ++c) {
    impl_->q_target[c] = std::clamp(q_target[c], m.q_lower[c], m.q_upper[c]);
    impl_->qd_target[c] = qd_target[c];
    auto* motor = impl_->motors[c].get();
    if (!motor) continue;
    motor->setPositionTarget(impl_->q_target[c], options_.position_gain);
    motor->setVelocityTarget(qd_target[c], options_.velocity_gain);
  }
}

bool World::bulletHandContact() const {
  return options_.hand_self_contact && (options_.bullet_hand_contact || options_.motor_rows);
}

void World::step() {
  const double h = 1.0 / options_.physics_hz;
  if (!options_.motor_rows) driveJoints();
  else if (options_.gravity && options_.gravity_compensation) compensateGravity();
  if (impl_->direct) impl_->stepBody(h, options_.gravity && !options_.gravity_compensation ? -9.81 : 0);
  else impl_->world.stepSimulation(h, 0, h);
  impl_->enforceLimits(*model_);
  time_ += h;
}

// The motor rows' PD without the rows: each independent joint asks for the
// velocity a motor row would (position_gain * (q* - q) / h + ..., capped at
// its rated speed), and the torques that reach it in this step come from
// the inverse dynamics at the current (q, qd), gravity included. A mimic
// follower asks for its gear's velocity and its torque is its leader's to
// deliver (through the linkage). Each actuator's torque is capped at its
// effort, the others still reaching their velocities; gravity's share is
// outside the cap when gravity_compensation is on, as with the motor rows.
// What the rows solved together with the contacts (a finger pressed on
// another pushes back on its motor within the step), this drive answers
// one step later: the torques see the contact's effect on qd next step.
void World::driveJoints() {
  const RobotModel& m = *model_;
  Impl& w = *impl_;
  const double h = 1.0 / options_.physics_hz;
  for (int c = 0; c < m.nq; ++c) {
    w.q[c] = w.body->getJointPos(w.q_link[c]);
    w.qd[c] = w.body->getJointVel(w.q_link[c]);
  }
  Eigen::VectorXd& v = w.tau;  // the target velocities, until the torques overwrite them
  for (int c = 0; c < m.nq; ++c) {
    if (m.isMimic(c)) continue;
    v[c] = std::clamp(options_.position_gain * (w.q_target[c] - w.q[c]) / h +
                          options_.velocity_gain * (w.qd_target[c] - w.qd[c]) + w.qd[c],
                      -w.speed[c], w.speed[c]);
  }
  forwardKinematics(m, w.q, w.kinematics);
  if (w.hand_contact && w.hand_contact->project(w.kinematics, h, v) > 0)
    for (int c = 0; c < m.nq; ++c)
      if (!m.isMimic(c)) v[c] = std::clamp(v[c], -w.speed[c], w.speed[c]);
  // Without Bullet's limit rows (the direct step), a joint's stop is a bound
  // on the velocity it is driven to: none passes its stop within the step.
  if (w.direct && options_.limit_rows)
    for (int c = 0; c < m.nq; ++c)
      if (!m.isMimic(c) && m.joint_type[m.q_joint[c]] != JointType::kContinuous)
        v[c] = std::clamp(v[c], (m.q_lower[c] - w.q[c]) / h, (m.q_upper[c] - w.q[c]) / h);
  for (int c = 0; c < m.nq; ++c) {
    if (!m.isMimic(c)) continue;
    const int l = m.q_mimic_leader[c];
    const double gear = m.q_mimic_multiplier[c] * w.q[l] + m.q_mimic_offset[c];
    v[c] = m.q_mimic_multiplier[c] * v[l] + kGearErp * (gear - w.q[c]) / h;
  }
  for (int c = 0; c < m.nq; ++c) w.qdd[c] = (v[c] - w.qd[c]) / h;
  // Gravity with its compensation is, on a fixed base, the same motion as
  // no gravity: the direct step leaves both out (one pass fewer), and the
  // torques it applies are then the loads the caps see.
  const bool cancelled = w.direct && options_.gravity && options_.gravity_compensation;
  const Eigen::Vector3d g(0, 0, options_.gravity && !cancelled ? -9.81 : 0);
  w.inverseDynamics(m, w.qdd, g, true, w.tau);
  if (options_.gravity && options_.gravity_compensation && !cancelled) {
    w.inverseDynamics(m, w.zero, g, false, w.tau_gravity);
  } else {
    w.tau_gravity.setZero();
  }
  // Each actuator's load: its joint's torque plus, for a mimic leader, its
  // followers' through the linkage (virtual work: multiplier * torque),
  // gravity's share left out when it is compensated.
  const auto load = [&](const Eigen::VectorXd& tau, int c) {
    double sum = tau[c] - w.tau_gravity[c];
    for (int f : w.followers[c]) sum += m.q_mimic_multiplier[f] * (tau[f] - w.tau_gravity[f]);
    return sum;
  };
  // An actuator past its effort is held at it and the rest still get their
  // accelerations: the bounded problem the motor rows solve. With S the
  // capped actuators and d_s the coordinate motion of actuator s (its joint
  // and its followers), tau = tau0 + M D_S x, where (D_S' M D_S) x takes each
  // capped load to its cap; M d_s is one more inverse-dynamics pass. An
  // active set: the worst actuator over its effort joins S; one whose cap
  // would now speed it past its own target (x_s the cap's way) leaves.
  w.tau0 = w.tau;
  w.capped.clear();
  w.cap.clear();
  std::fill(w.column_of.begin(), w.column_of.end(), -1);
  w.inertia_columns.clear();
  std::vector<int>& S = w.capped;
  Eigen::VectorXd x;
  for (int round = 0; round < 4 * m.nq; ++round) {
    int worst = -1, leave = -1;
    double worst_ratio = 1 + 1e-9;
    for (int c = 0; c < m.nq; ++c) {
      if (m.isMimic(c) || std::find(S.begin(), S.end(), c) != S.end()) continue;
      const double ratio = std::abs(load(w.tau, c)) / w.effort[c];
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst = c;
      }
    }
    if (worst < 0)
      for (std::size_t r = 0; r < S.size() && leave < 0; ++r)
        if (x[r] * w.cap[r] > 0) leave = static_cast<int>(r);
    if (worst < 0 && leave < 0) break;
    if (worst >= 0) {
      S.push_back(worst);
      w.cap.push_back(std::copysign(w.effort[worst], load(w.tau, worst)));
      if (w.column_of[worst] < 0) {
        w.direction.setZero();
        w.direction[worst] = 1;
        for (int f : w.followers[worst]) w.direction[f] = m.q_mimic_multiplier[f];
        w.column_of[worst] = static_cast<int>(w.inertia_columns.size());
        w.inertia_columns.emplace_back(m.nq);
        w.inverseDynamics(m, w.direction, Eigen::Vector3d::Zero(), false, w.inertia_columns.back());
      }
    } else {
      S.erase(S.begin() + leave);
      w.cap.erase(w.cap.begin() + leave);
    }
    const int k = static_cast<int>(S.size());
    Eigen::MatrixXd A(k, k);
    Eigen::VectorXd b(k);
    for (int r = 0; r < k; ++r) {
      b[r] = w.cap[r] - load(w.tau0, S[r]);
      // load() is affine in tau: its linear part applied to M d_s.
      for (int col = 0; col < k; ++col) {
        const Eigen::VectorXd& Md = w.inertia_columns[w.column_of[S[col]]];
        double sum = Md[S[r]];
        for (int f : w.followers[S[r]]) sum += m.q_mimic_multiplier[f] * Md[f];
        A(r, col) = sum;
      }
    }
    x = A.ldlt().solve(b);
    w.tau = w.tau0;
    for (int col = 0; col < k; ++col) w.tau += x[col] * w.inertia_columns[w.column_of[S[col]]];
  }
  for (int c = 0; c < m.nq; ++c) w.body->addJointTorque(w.q_link[c], w.tau[c]);
}

void World::compensateGravity() {
  const RobotModel& m = *model_;
  Impl& w = *impl_;
  for (int c = 0; c < m.nq; ++c) w.q[c] = w.body->getJointPos(w.q_link[c]);
  forwardKinematics(m, w.q, w.kinematics);
  const Eigen::Vector3d g(0, 0, -9.81);
  w.tau.setZero();
  for (std::size_t l = 1; l < m.link_name.size(); ++l) {
    const Eigen::Vector3d weight = w.bodies[l].mass * g;
    const Eigen::Vector3d p_com = w.kinematics.X_WL[l] * w.bodies[l].X_LB.translation();
    for (int a = static_cast<int>(l); a > 0; a = m.link_parent[a]) {
      const int j = m.link_joint[a];
      const int c = m.joint_q[j];
      if (c < 0) continue;
      const Eigen::Vector3d axis = w.kinematics.X_WL[a].linear() * m.joint_axis[j];
      w.tau[c] -= m.joint_type[j] == JointType::kPrismatic
                      ? axis.dot(weight)
                      : axis.cross(p_com - w.kinematics.X_WL[a].translation()).dot(weight);
    }
  }
  for (int c = 0; c < m.nq; ++c) w.body->addJointTorque(w.q_link[c], w.tau[c]);
}

void World::control(const Eigen::VectorXd& q_target) {
  setTargets(q_target);
  const int steps = std::max(1, static_cast<int>(std::lround(options_.physics_hz / options_.control_hz)));
  for (int i = 0; i < steps; ++i) step();
}

RobotState World::state() const {
  const RobotModel& m = *model_;
  RobotState s{Eigen::VectorXd(m.nq), Eigen::VectorXd(m.nq)};
  for (int c = 0; c < m.nq; ++c) {
    s.q[c] = impl_->body->getJointPos(impl_->q_link[c]);
    s.qd[c] = impl_->body->getJointVel(impl_->q_link[c]);
  }
  return s;
}

std::vector<Eigen::Isometry3d> World::linkPoses() const {
  impl_->updateTransforms();
  const int nlinks = static_cast<int>(model_->link_name.size());
  std::vector<Eigen::Isometry3d> X_WL(nlinks);
  X_WL[0] = eig(impl_->body->getBaseWorldTransform()) * impl_->bodies[0].X_LB.inverse();
  for (int l = 1; l < nlinks; ++l)
    X_WL[l] = eig(impl_->body->getLink(l - 1).m_cachedWorldTransform) * impl_->bodies[l].X_LB.inverse();
  return X_WL;
}

}  // namespace egotwin::twin
