#include "dynamics/plant.h"

#include <BulletCollision/CollisionDispatch/btConvexPlaneCollisionAlgorithm.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyInplaceSolverIslandCallback.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>
#include <utility>

#include "common/errors.h"
#include "dynamics/internal/ellipsoid_shape.h"

namespace ferry::dynamics {
namespace {

using geometry::Mat3;
using geometry::Pose;
using geometry::Vec3;

btVector3 to_bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btMatrix3x3 to_bt(const Mat3& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}
Mat3 from_bt(const btMatrix3x3& R) {
  Mat3 M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[r][c];
  return M;
}
btTransform to_bt(const Pose& X) { return btTransform(to_bt(Mat3(X.linear())), to_bt(Vec3(X.translation()))); }
Pose from_bt(const btTransform& X) {
  Pose P = Pose::Identity();
  P.linear() = from_bt(X.getBasis());
  P.translation() = from_bt(X.getOrigin());
  return P;
}
btQuaternion quaternion_of(const Mat3& R) {
  btQuaternion q;
  to_bt(R).getRotation(q);
  return q;
}

// Bullet simulates every body in a frame B at its centre of mass whose axes are the principal axes of
// inertia (it takes only diagonal inertias). X_LB places that frame in the URDF link frame L.
struct PrincipalFrame {
  Pose X_LB = Pose::Identity();
  Vec3 moments = Vec3::Zero();  ///< principal moments of inertia (kg·m²)
};

PrincipalFrame principal_frame(const geometry::Inertial& inertial) {
  PrincipalFrame frame;
  frame.X_LB.translation() = inertial.p_LCm;
  if (inertial.I_Cm_L.isZero(0)) return frame;
  Eigen::SelfAdjointEigenSolver<Mat3> eigen(inertial.I_Cm_L);
  Mat3 R = eigen.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);  // a proper rotation
  // A URDF inertia that is already diagonal keeps its axes, so that Bullet's frames stay readable.
  const Mat3& I = inertial.I_Cm_L;
  const bool diagonal = I(0, 1) == 0 && I(0, 2) == 0 && I(1, 2) == 0;
  if (diagonal) {
    frame.moments = I.diagonal();
  } else {
    frame.X_LB.linear() = R;
    frame.moments = eigen.eigenvalues();
  }
  frame.moments = frame.moments.cwiseMax(0.0);  // eigen-solver round-off below zero
  return frame;
}

// Every collision object carries the BodyRef it belongs to in its three user indices.
void tag(btCollisionObject& object, const BodyRef& body) {
  object.setUserIndex(static_cast<int>(body.kind));
  object.setUserIndex2(body.index);
  object.setUserIndex3(body.link);
}
BodyRef body_of(const btCollisionObject* object) {
  return BodyRef{static_cast<BodyRef::Kind>(object->getUserIndex()), object->getUserIndex2(),
                 object->getUserIndex3()};
}
// The body of a contact point on `object`: for an agent's collider (one per rigid group, see add_agent)
// the chain link whose ellipsoid is compound child `child` (Bullet's btManifoldPoint::m_index0/1).
BodyRef body_of(const btCollisionObject* object, int child) {
  BodyRef body = body_of(object);
  const auto* link_of_child = static_cast<const std::vector<int>*>(object->getUserPointer());
  if (body.kind == BodyRef::Kind::kAgent && link_of_child && child >= 0 &&
      child < static_cast<int>(link_of_child->size())) {
    body.link = (*link_of_child)[child];
  }
  return body;
}
bool body_less(const BodyRef& a, const BodyRef& b) {
  return std::make_tuple(static_cast<int>(a.kind), a.index, a.link) <
         std::make_tuple(static_cast<int>(b.kind), b.index, b.link);
}

// Which pairs of bodies collide physically: agents move on prismatic joints above the ground (their
// bases never touch it in the model), an agent's links never collide with each other, and a holder
// never collides with the object it holds (Def. 4: they are one rigid body) nor with an object the
// caller asked to ignore.
class PairFilter : public btOverlapFilterCallback {
 public:
  PairFilter(const std::vector<int>& holder_of_object, const std::set<std::pair<int, int>>& ignored)
      : holder_of_object_(holder_of_object), ignored_(ignored) {}

  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    if (!(p0->m_collisionFilterGroup & p1->m_collisionFilterMask)) return false;
    if (!(p1->m_collisionFilterGroup & p0->m_collisionFilterMask)) return false;
    return may_collide(body_of(static_cast<const btCollisionObject*>(p0->m_clientObject)),
                       body_of(static_cast<const btCollisionObject*>(p1->m_clientObject)));
  }

  bool may_collide(BodyRef a, BodyRef b) const {
    using Kind = BodyRef::Kind;
    if (static_cast<int>(a.kind) > static_cast<int>(b.kind)) std::swap(a, b);
    if (a.kind == Kind::kGround && b.kind == Kind::kAgent) return false;
    if (a.kind == Kind::kAgent && b.kind == Kind::kAgent && a.index == b.index) return false;
    if (a.kind == Kind::kAgent && b.kind == Kind::kObject) {
      if (holder_of_object_[b.index] == a.index || ignored_.count({a.index, b.index})) return false;
    }
    return true;
  }

 private:
  const std::vector<int>& holder_of_object_;
  const std::set<std::pair<int, int>>& ignored_;  // (agent, object)
};

struct AgentBody {
  std::unique_ptr<btMultiBody> multibody;
  std::vector<int> bullet_link_of_q;     // Bullet link moved by coordinate q[k]
  std::vector<int> bullet_link_of_link;  // chain link → Bullet link (−1: Bullet's base)
  std::vector<Pose> X_LB;                // chain link frame → Bullet's CoM frame
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  Eigen::VectorXd tau;           // as commanded by set_torques
  Eigen::VectorXd effort_limit;  // per coordinate (N, N·m); +∞ where not saturated
  long saturated_steps = 0;
  // The held object is a link of the agent's multibody (see attach): `load_link`, the last Bullet
  // link, fixed to the end-effector's, there (≥ 0) only while the agent holds (a link costs time in every
  // step): attach and detach rebuild the multibody (World::rebuild_multibody).
  int load_link = -1;
  int held_object = -1;
  Pose X_EO = Pose::Identity();
  std::unique_ptr<btMultiBodyLinkCollider> load_collider;  // the held object's box, on load_link
  std::vector<std::vector<int>> link_of_child_shape;  // per group head: chain link of each collider child
};

struct ObjectBody {
  std::unique_ptr<btRigidBody> body;  // in the world only while free
  Pose X_OB = Pose::Identity();       // object frame → Bullet's CoM frame
  Vec3 moments = Vec3::Zero();        // principal moments of inertia (kg·m²) in that frame
  geometry::Inertial inertial;
  bool resting = false;  // part of the static scene until touched or moved (Plant::World::rest)
};

// Bullet's default pools hold 4096 contact manifolds and collision algorithms, and building their free
// lists touches ~4 MB per plant (4 % of a simulated Fig. 2 round). A plant of a few agents needs far
// fewer; beyond the pool Bullet allocates from the heap, so this changes memory use only.
// Simulated time (s) in which the objects settle onto the ground before a run starts (Plant::Plant).
constexpr double kObjectSettleTime = 0.1;

btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 256;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  return info;
}

// Bullet's multibody world, with the same arithmetic in fewer passes:
// - It predicts every link collider's pose at the end of the step before solving
//   (predictMultiBodyTransforms), for continuous collision detection and deformable bodies. Neither is
//   used here (discrete collision detection of rigid shapes): the rigid bodies' prediction is kept.
// - It poses every multibody's links twice per step from the same joint positions: after integrating
//   (the colliders, for the next step's collision detection) and again before the articulated-body
//   algorithm (btMultiBody::forwardKinematics: the links' cached world transforms, which the contact
//   and constraint rows read). Here integrateTransforms poses them once, by forwardKinematics, and gives
//   the colliders those transforms (Bullet's two passes compute them by the same formulas), so
//   solveExternalForces skips its own pass. Every change of a joint state between steps ends with
//   forwardKinematics as well (Plant::World::update_kinematics).
static_assert(BT_BULLET_VERSION == 324,
              "DiscreteMultiBodyWorld redoes Bullet 3.24's btMultiBodyDynamicsWorld::solveExternalForces and "
              "integrateTransforms without their repeated pass: compare them with this Bullet's before building");
class DiscreteMultiBodyWorld : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;

 protected:
  void predictUnconstraintMotion(btScalar timeStep) override {
    btDiscreteDynamicsWorld::predictUnconstraintMotion(timeStep);
  }

  // Bullet 3.24's solveExternalForces after its forward kinematics (gravity and the clearing of forces
  // are elsewhere in this build: BT_USE_VIRTUAL_CLEARFORCES_AND_GRAVITY): the constraints sorted by
  // island for the solver, then the articulated-body algorithm of every awake multibody.
  void solveExternalForces(btContactSolverInfo& info) override {
    clearMultiBodyConstraintForces();
    m_sortedConstraints.resize(m_constraints.size());
    for (int c = 0; c < m_constraints.size(); ++c) m_sortedConstraints[c] = m_constraints[c];
    m_sortedConstraints.quickSort(btSortConstraintOnIslandPredicate2());
    m_sortedMultiBodyConstraints.resize(m_multiBodyConstraints.size());
    for (int c = 0; c < m_multiBodyConstraints.size(); ++c) m_sortedMultiBodyConstraints[c] = m_multiBodyConstraints[c];
    m_sortedMultiBodyConstraints.quickSort(btSortMultiBodyConstraintOnIslandPredicate());
    m_solverMultiBodyIslandCallback->setup(
        &info, m_sortedConstraints.size() ? &m_sortedConstraints[0] : nullptr, m_sortedConstraints.size(),
        m_sortedMultiBodyConstraints.size() ? &m_sortedMultiBodyConstraints[0] : nullptr,
        m_sortedMultiBodyConstraints.size(), getDebugDrawer());
    m_constraintSolver->prepareSolve(getNumCollisionObjects(), getDispatcher()->getNumManifolds());
    for (int b = 0; b < m_multiBodies.size(); ++b) {
      btMultiBody& body = *m_multiBodies[b];
      if (asleep(body)) continue;
      FERRY_CHECK(!body.isUsingRK4Integration());
      // As Bullet does: the algorithm grows these again, zero-filling what it adds.
      m_scratch_r.resize(body.getNumLinks() + 1);
      m_scratch_v.resize(body.getNumLinks() + 1);
      m_scratch_m.resize(body.getNumLinks() + 1);
      body.computeAccelerationsArticulatedBodyAlgorithmMultiDof(info.m_timeStep, m_scratch_r, m_scratch_v, m_scratch_m,
                                                                /*isConstraintPass=*/false,
                                                                getSolverInfo().m_jointFeedbackInWorldSpace,
                                                                getSolverInfo().m_jointFeedbackInJointFrame);
    }
  }

  // Bullet's integration, with one forward-kinematics pass per multibody for its colliders and its
  // links' cached transforms.
  void integrateTransforms(btScalar timeStep) override {
    btDiscreteDynamicsWorld::integrateTransforms(timeStep);  // the rigid bodies
    for (int b = 0; b < m_multiBodies.size(); ++b) {
      btMultiBody& body = *m_multiBodies[b];
      if (asleep(body)) {
        body.clearVelocities();
        continue;
      }
      FERRY_CHECK(!body.isPosUpdated());  // set only by Bullet's RK4 integration
      body.addSplitV();
      body.stepPositionsMultiDof(timeStep);
      body.forwardKinematics(m_scratch_world_to_local, m_scratch_local_origin);
      if (btMultiBodyLinkCollider* collider = body.getBaseCollider()) {
        btTransform X_WB;
        X_WB.setIdentity();
        X_WB.setOrigin(body.getBasePos());
        X_WB.setRotation(body.getWorldToBaseRot().inverse());
        collider->setWorldTransform(X_WB);
        collider->setInterpolationWorldTransform(X_WB);
      }
      for (int link = 0; link < body.getNumLinks(); ++link) {
        if (btMultiBodyLinkCollider* collider = body.getLink(link).m_collider) {
          collider->setWorldTransform(body.getLink(link).m_cachedWorldTransform);
          collider->setInterpolationWorldTransform(body.getLink(link).m_cachedWorldTransform);
        }
      }
      body.substractSplitV();
    }
  }

 private:
  // Bullet's test: a multibody sleeps when its base's or any link's collider does.
  static bool asleep(const btMultiBody& body) {
    if (body.getBaseCollider() && body.getBaseCollider()->getActivationState() == ISLAND_SLEEPING) return true;
    for (int link = 0; link < body.getNumLinks(); ++link) {
      const btMultiBodyLinkCollider* collider = body.getLink(link).m_collider;
      if (collider && collider->getActivationState() == ISLAND_SLEEPING) return true;
    }
    return false;
  }
};

// Box–ground contacts get their whole manifold (up to four points) in the first step instead of one
// point per step, so a box placed at rest on the ground stays at rest instead of tipping and settling.
// Only boxes: for the agents' spheres and ellipsoids the perturbed points add solver rows to every step
// (Bullet's step 2.6x slower in the Fig. 2 scene) and nothing physical.
struct BoxOnGroundCollision {
  btConvexPlaneCollisionAlgorithm::CreateFunc box_first;
  btConvexPlaneCollisionAlgorithm::CreateFunc plane_first;

  explicit BoxOnGroundCollision(btCollisionDispatcher& dispatcher) {
    for (btConvexPlaneCollisionAlgorithm::CreateFunc* create : {&box_first, &plane_first}) {
      create->m_numPerturbationIterations = 3;
      create->m_minimumPointsPerturbationThreshold = 3;
    }
    plane_first.m_swapped = true;
    dispatcher.registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, STATIC_PLANE_PROXYTYPE, &box_first);
    dispatcher.registerCollisionCreateFunc(STATIC_PLANE_PROXYTYPE, BOX_SHAPE_PROXYTYPE, &plane_first);
  }
};

// Skips the narrow phase of a box far above the ground plane, exactly where Bullet's would find
// nothing. The plane's bounding box is infinite, so every object–ground pair stays in the broadphase,
// and Bullet's box–plane algorithm (BoxOnGroundCollision) makes four support-point queries per box in
// every step of a held or falling box: the first, and three perturbed ones because its manifold has
// fewer than three points. Each query picks a corner of the box and adds a contact point only if that
// corner's height above the plane is below the manifold's contact-breaking threshold. So when the pair's
// manifolds are all empty and the lowest corner of every box is above that threshold by more than the
// round-off of Bullet's computation of the height, Bullet's narrow phase would add no point and change
// no state: skipping it leaves the simulation the same bit for bit (docs/dynamics.md, "Bullet's share
// of a step").
class ObjectGroundDispatcher : public btCollisionDispatcher {
 public:
  explicit ObjectGroundDispatcher(btCollisionConfiguration* configuration) : btCollisionDispatcher(configuration) {
    setNearCallback(&near_callback);
  }

 private:
  static void near_callback(btBroadphasePair& pair, btCollisionDispatcher& dispatcher, const btDispatcherInfo& info) {
    if (static_cast<ObjectGroundDispatcher&>(dispatcher).box_clear_of_ground(pair)) return;
    defaultNearCallback(pair, dispatcher, info);
  }

  bool box_clear_of_ground(const btBroadphasePair& pair) {
    // Without an algorithm the pair is new: Bullet's first query creates it and its manifolds.
    if (!pair.m_algorithm) return false;
    const auto* ground = static_cast<const btCollisionObject*>(pair.m_pProxy0->m_clientObject);
    const auto* object = static_cast<const btCollisionObject*>(pair.m_pProxy1->m_clientObject);
    if (body_of(ground).kind != BodyRef::Kind::kGround) std::swap(ground, object);
    if (body_of(ground).kind != BodyRef::Kind::kGround || body_of(object).kind != BodyRef::Kind::kObject) return false;
    if (ground->getCollisionShape()->getShapeType() != STATIC_PLANE_PROXYTYPE ||
        object->getCollisionShape()->getShapeType() != COMPOUND_SHAPE_PROXYTYPE) {
      return false;
    }
    const auto& plane = static_cast<const btStaticPlaneShape&>(*ground->getCollisionShape());
    const auto& compound = static_cast<const btCompoundShape&>(*object->getCollisionShape());
    manifolds_.resize(0);
    pair.m_algorithm->getAllContactManifolds(manifolds_);
    if (manifolds_.size() != compound.getNumChildShapes()) return false;  // a box's algorithm is still to come
    btScalar threshold = 0;
    for (int m = 0; m < manifolds_.size(); ++m) {
      if (manifolds_[m]->getNumContacts() > 0) return false;  // Bullet would refresh (or drop) its points
      threshold = std::max(threshold, manifolds_[m]->getContactBreakingThreshold());
    }
    const btTransform X_PO = ground->getWorldTransform().inverseTimes(object->getWorldTransform());
    const btVector3& n = plane.getPlaneNormal();
    const btScalar d = plane.getPlaneConstant();
    for (int c = 0; c < compound.getNumChildShapes(); ++c) {
      const btCollisionShape* child = compound.getChildShape(c);
      if (child->getShapeType() != BOX_SHAPE_PROXYTYPE) return false;
      const btVector3 h = static_cast<const btBoxShape*>(child)->getHalfExtentsWithMargin();  // as Bullet's corners
      const btTransform X_PB = X_PO * compound.getChildTransform(c);
      // The lowest corner's height above the plane: n·p − d − Σ_k |n·R e_k| h_k (p, R: the box in the plane's frame).
      const btVector3 n_B = X_PB.getBasis().transpose() * n;
      const btScalar lowest = n.dot(X_PB.getOrigin()) - d - n_B.absolute().dot(h);
      // Bullet's height of a corner differs from this one by a few ulps of these magnitudes.
      const btScalar round_off = 1e-9 * (1 + X_PB.getOrigin().norm() + h.norm() + std::abs(d));
      if (!(lowest > threshold + round_off)) return false;
    }
    return true;
  }

  btManifoldArray manifolds_;  // scratch, reused every step
};

}  // namespace

struct Plant::World {
  btDefaultCollisionConfiguration configuration{small_pools()};
  ObjectGroundDispatcher dispatcher{&configuration};
  BoxOnGroundCollision box_on_ground{dispatcher};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  DiscreteMultiBodyWorld world{&dispatcher, &broadphase, &solver, &configuration};
  PlantOptions options;
  std::vector<int> holder_of_object;
  std::set<std::pair<int, int>> ignored_pairs;
  PairFilter filter{holder_of_object, ignored_pairs};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btRigidBody> ground;
  std::vector<AgentBody> agents;
  std::vector<ObjectBody> objects;
  btAlignedObjectArray<btQuaternion> scratch_rotations;
  btAlignedObjectArray<btVector3> scratch_positions;
  Eigen::VectorXd scratch_q, scratch_qd;  // kinetic_energy's joint state, read at every sample
  // Cooperative groups (close_grasp): per agent, the constraint that fixes its end-effector to an
  // object another agent holds, and that object (−1: none).
  std::vector<std::unique_ptr<btMultiBodyFixedConstraint>> closing;
  std::vector<int> closed_object;
  double closing_force_limit = 0;                                        // Plant::closing_force_limit
  double closing_pivot_reach = 0;                                        // Plant::closing_pivot_reach

  ~World() {
    // Bullet's world destructor walks its bodies: take them out while they still exist.
    for (auto& constraint : closing)
      if (constraint) world.removeMultiBodyConstraint(constraint.get());
    for (AgentBody& agent : agents) {
      if (agent.load_collider) world.removeCollisionObject(agent.load_collider.get());
      for (auto& collider : agent.colliders) world.removeCollisionObject(collider.get());
      world.removeMultiBody(agent.multibody.get());
    }
    for (size_t j = 0; j < objects.size(); ++j) {
      if (holder_of_object[j] < 0) world.removeRigidBody(objects[j].body.get());
    }
    if (ground) world.removeRigidBody(ground.get());
  }

  template <typename Shape, typename... Args>
  Shape* make_shape(Args&&... args) {
    shapes.push_back(std::make_unique<Shape>(std::forward<Args>(args)...));
    return static_cast<Shape*>(shapes.back().get());
  }

  // Free objects at rest (Plant::World::rest).
  void rest(ObjectBody& object);
  void end_rest(ObjectBody& object);
  void end_touched_rests();

  // Re-inserting a body makes the broadphase rebuild its pairs under the current filter (a pair
  // cached before ignore_collisions would otherwise survive it). A held object is its holder's collider.
  void refresh_pairs(int agent, int object) {
    // Re-adding a collider drops its contact manifolds. A free object's are kept (re-adding it would
    // drop its resting contact with the ground and replay the settling transient): the agent's
    // colliders are re-added instead (agents never touch the ground).
    auto re_add = [&](btMultiBodyLinkCollider* collider) {
      world.removeCollisionObject(collider);
      world.addCollisionObject(collider, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    };
    if (holder_of_object[object] >= 0) {
      re_add(agents[holder_of_object[object]].load_collider.get());
    } else {
      for (auto& collider : agents[agent].colliders) re_add(collider.get());
    }
  }

  // Gives the load link of `agent` the object's mass and inertia at X_BeBo in the end-effector's
  // Bullet frame, or (object = nullptr) makes it massless again. A fixed link is Bullet's exact
  // rigid connection: no constraint rows, no sag.
  void set_load(AgentBody& agent, int ee_bullet, const ObjectBody* object, const Pose& X_BeBo) {
    const double mass = object ? object->inertial.mass : 0.0;
    const Vec3 moments = object ? object->moments : Vec3::Zero();
    agent.multibody->setupFixed(agent.load_link, mass, to_bt(moments), ee_bullet,
                                quaternion_of(Mat3(X_BeBo.linear().transpose())), to_bt(Vec3(X_BeBo.translation())),
                                btVector3(0, 0, 0));
  }

  void add_agent(int index, const geometry::KinematicChain& chain);
  void build_multibody(AgentBody& agent, const geometry::KinematicChain& chain, bool with_load_link);
  void rebuild_multibody(AgentBody& agent, const geometry::KinematicChain& chain, bool with_load_link);
  void add_ellipsoids(btCompoundShape& compound, const geometry::Link& link, const Pose& X_LB);
  void add_object(int index, const geometry::KinematicChain& chain, const Pose& X_WO);

  void update_kinematics(AgentBody& agent) {
    agent.multibody->forwardKinematics(scratch_rotations, scratch_positions);
    agent.multibody->updateCollisionObjectWorldTransforms(scratch_rotations, scratch_positions);
  }

  // X_WB of Bullet link `bullet_link` (−1: base), from the current joint positions (Bullet's cached
  // link transforms are refreshed only by forwardKinematics, not by every step).
  Pose bullet_frame(const AgentBody& agent, int bullet_link) const {
    const btMultiBody& mb = *agent.multibody;
    return from_bt(btTransform(mb.localFrameToWorld(bullet_link, btMatrix3x3::getIdentity()),
                               mb.localPosToWorld(bullet_link, btVector3(0, 0, 0))));
  }
};

namespace {

std::string source_name(const geometry::KinematicChain& chain) { return chain.source().string(); }

// Bullet's articulated-body algorithm divides by the inertia a joint moves; a joint that moves no
// mass has no dynamics (eq. 1 needs B_i positive definite).
void require_moving_mass(const geometry::KinematicChain& chain) {
  const std::vector<double> mass_below = chain.subtree_masses();
  for (const geometry::Joint& joint : chain.joints()) {
    require_input(joint.type == geometry::JointType::kFixed || mass_below[joint.child_link] > 0,
                  source_name(chain) + ": joint '" + joint.name + "' moves no mass (links below it have mass 0)");
  }
}

}  // namespace

// Adds the link's ellipsoids to a compound in Bullet's CoM frame B (X_LB: B in the link frame).
void Plant::World::add_ellipsoids(btCompoundShape& compound, const geometry::Link& link, const Pose& X_LB) {
  const Pose X_BL = X_LB.inverse();
  for (const geometry::Ellipsoid& e : link.ellipsoids_L) {
    Pose X_LE = Pose::Identity();
    X_LE.linear() = e.rotation();
    X_LE.translation() = e.center();
    if (e.is_sphere()) {
      shapes.push_back(std::make_unique<btSphereShape>(e.max_semi_axis()));
    } else {
      shapes.push_back(std::make_unique<internal::EllipsoidShape>(to_bt(e.semi_axes())));
    }
    compound.addChildShape(to_bt(X_BL * X_LE), shapes.back().get());
  }
}

namespace {

// The rigid groups of a chain: links joined by fixed joints are one rigid body, which Bullet simulates
// as one link (fewer links make every step cheaper: its articulated-body algorithm, integration and
// collider updates are O(links)). Each group is headed by the root or by the child of a moving joint.
struct RigidGroups {
  std::vector<int> head;  // chain link → head link of its group
  std::vector<Pose> X_HL; // chain link frame in its head's frame
  std::vector<geometry::Inertial> inertial;  // per head: the group's mass properties in the head frame
};

RigidGroups rigid_groups(const geometry::KinematicChain& chain) {
  const auto& links = chain.links();
  RigidGroups groups;
  groups.head.resize(links.size());
  groups.X_HL.assign(links.size(), Pose::Identity());
  for (size_t l = 0; l < links.size(); ++l) groups.head[l] = static_cast<int>(l);
  for (const geometry::Joint& joint : chain.joints()) {  // parents first
    if (joint.type != geometry::JointType::kFixed) continue;
    groups.head[joint.child_link] = groups.head[joint.parent_link];
    groups.X_HL[joint.child_link] = groups.X_HL[joint.parent_link] * joint.X_PJ;
  }
  // Mass, centre of mass and rotational inertia about it (parallel-axis theorem), in the head frame.
  std::vector<double> mass(links.size(), 0.0);
  std::vector<Vec3> moment(links.size(), Vec3::Zero());
  for (size_t l = 0; l < links.size(); ++l) {
    const geometry::Inertial& in = links[l].inertial;
    mass[groups.head[l]] += in.mass;
    moment[groups.head[l]] += in.mass * (groups.X_HL[l] * in.p_LCm);
  }
  groups.inertial.resize(links.size());
  for (size_t h = 0; h < links.size(); ++h) {
    if (groups.head[h] != static_cast<int>(h)) continue;
    groups.inertial[h].mass = mass[h];
    groups.inertial[h].p_LCm = mass[h] > 0 ? Vec3(moment[h] / mass[h]) : Vec3::Zero();
  }
  for (size_t l = 0; l < links.size(); ++l) {
    const geometry::Inertial& in = links[l].inertial;
    geometry::Inertial& group = groups.inertial[groups.head[l]];
    const Mat3 R_HL = groups.X_HL[l].linear();
    const Vec3 d = groups.X_HL[l] * in.p_LCm - group.p_LCm;
    group.I_Cm_L += R_HL * in.I_Cm_L * R_HL.transpose() + in.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return groups;
}

// The torque bound of each coordinate: its joint's URDF effort limit, +∞ where the URDF gives none
// (effort 0) or saturation is off.
Eigen::VectorXd effort_limits_of(const geometry::KinematicChain& chain, bool saturate) {
  Eigen::VectorXd limits(chain.num_positions());
  for (int k = 0; k < chain.num_positions(); ++k) {
    const double effort = chain.joint_of_position(k).effort;
    limits[k] = saturate && effort > 0 ? effort : std::numeric_limits<double>::infinity();
  }
  return limits;
}

// A rigid body Bullet simulates from now on: awake, and never put to sleep unless sleeping is allowed
// (PlantOptions::allow_sleeping).
void wake(btRigidBody& body, bool allow_sleeping) {
  body.forceActivationState(allow_sleeping ? ACTIVE_TAG : DISABLE_DEACTIVATION);
  body.activate(true);
}

// Plant::closing_force_limit: the heaviest cooperative object's weight. The holders' torques carry
// their shares of the weight themselves and leave out the part that only squeezes the object
// (docs/control.md "Cooperative groups"), so a closing constraint transmits only what the controller
// leaves unbalanced: at most 12 N on a row over coop_transport.yaml's run (0.3 of the 4 kg bar's
// weight), 25 N in the coop_ring campaign's instances that pass, 1.6–6 N in
// tests/dynamics/cooperative_group_test. A row that needs more lets the grasp slip, which the
// verifier's grasp-rigidity clause reports. The clamp is what bounds the constraint's wrench on the
// holders (docs/verification.md §3.1): a larger one loosens the acceleration bound, and at 2 ms
// sampling 2× the weight left the first holder without a bound where the group swings the bar at
// ~2.9 rad/s (16 of the 50 coop_ring instances), 4× already in coop_transport.yaml.
double closing_force_limit_of(const scenario::Scenario& scenario, const Vec3& gravity) {
  double weight = 0;
  for (const scenario::Object& object : scenario.objects)
    if (object.carriers > 1) weight = std::max(weight, object.chain->total_mass() * gravity.norm());
  return weight;
}

}  // namespace

// A settled free object rests as a part of the static scene, like the ground: mass 0 for Bullet
// (CF_STATIC_OBJECT), so it is neither integrated nor merged into a simulation island. Asleep as a
// dynamic body it would not stay at rest: Bullet unites the islands of every pair of bodies whose
// bounding boxes overlap, touching or not, so a base passing by woke coop_ring's bars, and awake the
// velocity-level contacts let them creep again (Plant::Plant). The narrow phase still runs between a
// resting object and every moving body; end_touched_rests ends the rest at the first real contact.
void Plant::World::rest(ObjectBody& object) {
  btRigidBody& body = *object.body;
  body.setLinearVelocity(btVector3(0, 0, 0));
  body.setAngularVelocity(btVector3(0, 0, 0));
  body.setMassProps(0, btVector3(0, 0, 0));
  body.updateInertiaTensor();
  body.forceActivationState(ISLAND_SLEEPING);
  object.resting = true;
}

// The object is again the free rigid body add_object made (callers wake it or take it out of the world).
void Plant::World::end_rest(ObjectBody& object) {
  if (!object.resting) return;
  object.body->setMassProps(object.inertial.mass, to_bt(object.moments));
  object.body->updateInertiaTensor();
  object.resting = false;
}

// After a step: a resting object that a moving body (an agent's link, a held or a free awake object)
// touched — the contact solver pushed on one of their contact points, or a point penetrates — is a free
// body again from the next step on. In the step of the first contact it stood fixed like the ground:
// the toucher was stopped and the object took none of its momentum (docs/dynamics.md, Known limits).
void Plant::World::end_touched_rests() {
  if (std::none_of(objects.begin(), objects.end(), [](const ObjectBody& o) { return o.resting; })) return;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    bool touching = false;
    for (int p = 0; p < manifold->getNumContacts() && !touching; ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      touching = point.getDistance() < 0 || point.m_appliedImpulse > 0;
    }
    if (!touching) continue;
    auto end_rest_touched_by = [&](const btCollisionObject* body, const btCollisionObject* toucher) {
      const BodyRef ref = body_of(body);
      if (ref.kind != BodyRef::Kind::kObject || holder_of_object[ref.index] >= 0) return;
      ObjectBody& object = objects[ref.index];
      if (!object.resting || toucher->isStaticOrKinematicObject()) return;  // the ground, a resting object
      end_rest(object);
      wake(*object.body, options.allow_sleeping);
    };
    end_rest_touched_by(manifold->getBody0(), manifold->getBody1());
    end_rest_touched_by(manifold->getBody1(), manifold->getBody0());
  }
}

// One fixed-base multibody per agent: Bullet's base is the root's rigid group, Bullet link k the group
// moved by the k-th moving joint, and, with_load_link, one more link, last, for a held object.
void Plant::World::build_multibody(AgentBody& agent, const geometry::KinematicChain& chain, bool with_load_link) {
  const auto& links = chain.links();
  const auto& joints = chain.joints();
  const RigidGroups groups = rigid_groups(chain);
  agent.X_LB.resize(links.size());
  std::vector<Vec3> moments(links.size());
  for (size_t l = 0; l < links.size(); ++l) {
    const int head = groups.head[l];
    const PrincipalFrame frame = principal_frame(groups.inertial[head]);  // the group's CoM frame, in the head frame
    agent.X_LB[l] = groups.X_HL[l].inverse() * frame.X_LB;
    moments[head] = frame.moments;
  }
  const int root = static_cast<int>(std::find_if(links.begin(), links.end(),
                                                 [](const geometry::Link& l) { return l.parent_joint < 0; }) -
                                    links.begin());
  FERRY_CHECK(root < static_cast<int>(links.size()));
  int num_moving = 0;
  for (const geometry::Joint& joint : joints) num_moving += joint.type != geometry::JointType::kFixed;
  agent.multibody = std::make_unique<btMultiBody>(num_moving + (with_load_link ? 1 : 0), groups.inertial[root].mass,
                                                  to_bt(moments[root]), /*fixedBase=*/true, options.allow_sleeping);
  btMultiBody& mb = *agent.multibody;
  mb.setBaseWorldTransform(to_bt(agent.X_LB[root]));  // the root link is the world frame (identity)
  agent.bullet_link_of_link.assign(links.size(), -1);
  agent.bullet_link_of_q.assign(chain.num_positions(), -1);
  int link = 0;
  for (const geometry::Joint& joint : joints) {  // topologically ordered: parents come first
    if (joint.type == geometry::JointType::kFixed) continue;
    const Pose& X_PB = agent.X_LB[joint.parent_link];  // parent's CoM frame in the parent link frame
    const Pose& X_CB = agent.X_LB[joint.child_link];   // child's CoM frame in the child link frame
    const Mat3 R_BpBc = X_PB.linear().transpose() * joint.X_PJ.linear() * X_CB.linear();
    const btQuaternion rotation_parent_to_this = quaternion_of(R_BpBc.transpose());
    const Vec3 parent_com_to_pivot = X_PB.linear().transpose() * (joint.X_PJ.translation() - X_PB.translation());
    const Vec3 pivot_to_com = X_CB.linear().transpose() * X_CB.translation();
    const Vec3 axis = X_CB.linear().transpose() * joint.axis_J.normalized();
    const double mass = groups.inertial[joint.child_link].mass;
    const btVector3 inertia = to_bt(moments[joint.child_link]);
    const int parent = agent.bullet_link_of_link[groups.head[joint.parent_link]];
    if (joint.type == geometry::JointType::kPrismatic) {
      mb.setupPrismatic(link, mass, inertia, parent, rotation_parent_to_this, to_bt(axis), to_bt(parent_com_to_pivot),
                        to_bt(pivot_to_com), true);
    } else {
      mb.setupRevolute(link, mass, inertia, parent, rotation_parent_to_this, to_bt(axis), to_bt(parent_com_to_pivot),
                       to_bt(pivot_to_com), true);
    }
    agent.bullet_link_of_link[joint.child_link] = link;
    agent.bullet_link_of_q[joint.q_index] = link;
    ++link;
  }
  for (size_t l = 0; l < links.size(); ++l) agent.bullet_link_of_link[l] = agent.bullet_link_of_link[groups.head[l]];
  agent.load_link = with_load_link ? num_moving : -1;
  if (with_load_link) set_load(agent, agent.bullet_link_of_link[chain.end_effector_link()], nullptr, Pose::Identity());
  mb.finalizeMultiDof();
  mb.setLinearDamping(options.link_damping);
  mb.setAngularDamping(options.link_damping);
  mb.setHasSelfCollision(false);
}

// An agent's multibody has its load link only while it holds an object (a massless link would cost
// every step's articulated-body algorithm, integration and kinematics a link): attach rebuilds it with
// the link, detach without, in the same joint state. The new link is massless until set_load, and a
// massless fixed link adds exact zeros to Bullet's sums, so neither rebuild changes the dynamics
// (PlantTest.GraspRebuildsKeepTheStateAndChangeNothing).
void Plant::World::rebuild_multibody(AgentBody& agent, const geometry::KinematicChain& chain, bool with_load_link) {
  std::vector<double> q, qd;
  for (int link : agent.bullet_link_of_q) {
    q.push_back(agent.multibody->getJointPos(link));
    qd.push_back(agent.multibody->getJointVel(link));
  }
  world.removeMultiBody(agent.multibody.get());
  const std::unique_ptr<btMultiBody> old = std::move(agent.multibody);  // the colliders' until re-pointed
  build_multibody(agent, chain, with_load_link);
  btMultiBody& mb = *agent.multibody;
  for (size_t k = 0; k < q.size(); ++k) {
    mb.setJointPos(agent.bullet_link_of_q[k], q[k]);
    mb.setJointVel(agent.bullet_link_of_q[k], qd[k]);
  }
  for (auto& collider : agent.colliders) {
    collider->m_multiBody = &mb;
    if (collider->m_link < 0) {
      mb.setBaseCollider(collider.get());
    } else {
      mb.getLink(collider->m_link).m_collider = collider.get();
    }
  }
  world.addMultiBody(&mb);
  update_kinematics(agent);
}

void Plant::World::add_agent(int index, const geometry::KinematicChain& chain) {
  require_moving_mass(chain);
  const auto& links = chain.links();
  AgentBody agent;
  build_multibody(agent, chain, /*with_load_link=*/false);
  btMultiBody& mb = *agent.multibody;
  const RigidGroups groups = rigid_groups(chain);
  world.addMultiBody(&mb);

  // One collider per Bullet link: the ellipsoids of every chain link of the group. Its user pointer is
  // the chain link of each child shape, so that contacts name the link (Contact::a.link).
  agent.link_of_child_shape.resize(links.size());
  for (size_t head = 0; head < links.size(); ++head) {
    if (groups.head[head] != static_cast<int>(head)) continue;
    auto shape = std::make_unique<btCompoundShape>();
    std::vector<int>& link_of_child = agent.link_of_child_shape[head];
    for (size_t l = 0; l < links.size(); ++l) {
      if (groups.head[l] != static_cast<int>(head)) continue;
      add_ellipsoids(*shape, links[l], agent.X_LB[l]);
      link_of_child.resize(shape->getNumChildShapes(), static_cast<int>(l));
    }
    if (shape->getNumChildShapes() == 0) continue;
    const int bullet_link = agent.bullet_link_of_link[head];
    auto collider = std::make_unique<btMultiBodyLinkCollider>(&mb, bullet_link);
    collider->setCollisionShape(shape.get());
    shapes.push_back(std::move(shape));
    collider->setFriction(options.friction);
    tag(*collider, BodyRef{BodyRef::Kind::kAgent, index, static_cast<int>(head)});
    collider->setUserPointer(&link_of_child);
    world.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (bullet_link < 0) {
      mb.setBaseCollider(collider.get());
    } else {
      mb.getLink(bullet_link).m_collider = collider.get();
    }
    agent.colliders.push_back(std::move(collider));
  }
  agent.tau = Eigen::VectorXd::Zero(chain.num_positions());
  agent.effort_limit = effort_limits_of(chain, options.saturate_torques);
  agents.push_back(std::move(agent));
}

// One free rigid body per object, at X_WO and at rest.
void Plant::World::add_object(int index, const geometry::KinematicChain& chain, const Pose& X_WO) {
  require_input(chain.links().size() == 1, source_name(chain) + ": an object must have exactly one link (got " +
                                               std::to_string(chain.links().size()) + ")");
  const geometry::Link& link = chain.links()[0];
  require_input(link.inertial.mass > 0, source_name(chain) + ": link '" + link.name +
                                            "' inertial mass must be > 0 (got " +
                                            full_precision(link.inertial.mass) + ")");
  ObjectBody object;
  object.inertial = link.inertial;
  const PrincipalFrame frame = principal_frame(link.inertial);
  object.X_OB = frame.X_LB;
  object.moments = frame.moments;
  // Ground contact uses the visual box: the collision sphere of the paper's model would roll.
  auto compound = std::make_unique<btCompoundShape>();
  for (const geometry::Visual& visual : link.visuals) {
    if (visual.shape != geometry::Visual::Shape::kBox) continue;
    btBoxShape* box = make_shape<btBoxShape>(to_bt(Vec3(visual.size / 2)));
    box->setMargin(std::min(0.001, visual.size.minCoeff() / 4));  // Bullet's 4 cm default rounds a 10 cm cube
    compound->addChildShape(to_bt(object.X_OB.inverse() * visual.X_LV), box);
  }
  require_input(compound->getNumChildShapes() > 0,
                source_name(chain) + ": link '" + link.name + "' needs a <visual> <box> for ground contact");
  btRigidBody::btRigidBodyConstructionInfo info(link.inertial.mass, nullptr, compound.get(), to_bt(frame.moments));
  info.m_friction = options.friction;
  info.m_linearDamping = options.link_damping;
  info.m_angularDamping = options.link_damping;
  shapes.push_back(std::move(compound));
  object.body = std::make_unique<btRigidBody>(info);
  wake(*object.body, options.allow_sleeping);
  object.body->setCenterOfMassTransform(to_bt(Pose(X_WO * object.X_OB)));
  tag(*object.body, BodyRef{BodyRef::Kind::kObject, index, -1});
  world.addRigidBody(object.body.get());
  objects.push_back(std::move(object));
}

Plant::Plant(const scenario::Scenario& scenario, const PlantOptions& options)
    : scenario_(scenario), world_(std::make_unique<World>()) {
  dt_ = options.dt > 0 ? options.dt : scenario_.simulation.dt;
  require_input(std::isfinite(dt_) && dt_ > 0,
                scenario_.source.string() + ": simulation.dt must be > 0 (got " + full_precision(dt_) + ")");
  require_input(options.solver_iterations > 0, "PlantOptions.solver_iterations must be > 0 (got " +
                                                   std::to_string(options.solver_iterations) + ")");
  World& w = *world_;
  w.options = options;
  w.world.setGravity(to_bt(options.gravity));
  w.world.getSolverInfo().m_numIterations = options.solver_iterations;
  w.world.getPairCache()->setOverlapFilterCallback(&w.filter);
  w.holder_of_object.assign(scenario_.objects.size(), -1);

  // Ground plane z = 0.
  btCollisionShape* ground_shape = w.make_shape<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
  w.ground = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0, nullptr, ground_shape));
  w.ground->setFriction(options.friction);
  tag(*w.ground, BodyRef{BodyRef::Kind::kGround, -1, -1});
  w.world.addRigidBody(w.ground.get());

  for (size_t j = 0; j < scenario_.objects.size(); ++j) {
    const int object = static_cast<int>(j);
    w.add_object(object, *scenario_.objects[j].chain, scenario_.initial_object_pose(object));
  }
  // Objects start at rest: the contact solver's first steps sink a box placed exactly on the ground by a
  // few nm and lift it back over ~0.05 s. That transient happens here, before the agents exist, so a
  // run starts with every free object settled and still (its motion before a grasp is none at all).
  for (long step = 0; step < std::lround(kObjectSettleTime / dt_); ++step) w.world.stepSimulation(dt_, 0, dt_);
  // Settled objects then rest exactly, as static bodies (World::rest), until a moving body touches
  // them, a grasp takes them out of the world or set_object_pose moves them. Under the velocity-level
  // contacts below they would not stay still as free bodies: coop_transport.yaml's
  // 1 m bar tipped about its bottom edge at 1.3e-5 rad/s (its centre 1e-6 m/s) through its whole grasp
  // round, a solver residual of its contact manifold that zeroing its twist after settling does not
  // remove — while a box resting flat on flat ground under gravity alone is in equilibrium.
  for (ObjectBody& object : w.objects) w.rest(object);
  // From here on contacts are velocity-level only (PlantOptions::contact_erp): no push-out energy.
  w.world.getSolverInfo().m_erp = options.contact_erp;
  w.world.getSolverInfo().m_erp2 = options.contact_erp;
  for (size_t i = 0; i < scenario_.agents.size(); ++i) {
    w.add_agent(static_cast<int>(i), *scenario_.agents[i].chain);
  }

  w.closing.resize(w.agents.size());
  w.closed_object.assign(w.agents.size(), -1);
  w.closing_force_limit = closing_force_limit_of(scenario_, options.gravity);
  for (size_t i = 0; i < w.agents.size(); ++i) {
    const Eigen::VectorXd q0 = scenario_.initial_configuration(static_cast<int>(i));
    set_agent_state(static_cast<int>(i), q0, Eigen::VectorXd::Zero(q0.size()));
  }
  for (size_t i = 0; i < scenario_.initial_grasp.size(); ++i) {
    if (scenario_.initial_grasp[i] >= 0) attach(static_cast<int>(i), scenario_.initial_grasp[i]);
  }
}

Plant::~Plant() = default;

int Plant::num_agents() const { return static_cast<int>(world_->agents.size()); }
int Plant::num_objects() const { return static_cast<int>(world_->objects.size()); }
double Plant::time() const { return static_cast<double>(step_count_) * dt_; }

Eigen::VectorXd Plant::q(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  const AgentBody& a = world_->agents[agent];
  Eigen::VectorXd q(a.bullet_link_of_q.size());
  for (int k = 0; k < q.size(); ++k) q[k] = a.multibody->getJointPos(a.bullet_link_of_q[k]);
  return q;
}

Eigen::VectorXd Plant::qd(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  const AgentBody& a = world_->agents[agent];
  Eigen::VectorXd qd(a.bullet_link_of_q.size());
  for (int k = 0; k < qd.size(); ++k) qd[k] = a.multibody->getJointVel(a.bullet_link_of_q[k]);
  return qd;
}

void Plant::joint_state(int agent, Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  const AgentBody& a = world_->agents[agent];
  const int n = static_cast<int>(a.bullet_link_of_q.size());
  q.resize(n);
  qd.resize(n);
  for (int k = 0; k < n; ++k) {
    q[k] = a.multibody->getJointPos(a.bullet_link_of_q[k]);
    qd[k] = a.multibody->getJointVel(a.bullet_link_of_q[k]);
  }
}

geometry::Pose Plant::object_pose(int object) const {
  FERRY_CHECK(object >= 0 && object < num_objects());
  const World& w = *world_;
  const ObjectBody& o = w.objects[object];
  const int holder = w.holder_of_object[object];
  // A held object's collider carries its load link's pose, kept current by every step and set_agent_state.
  const Pose X_WB = holder >= 0 ? from_bt(w.agents[holder].load_collider->getWorldTransform())
                                : from_bt(o.body->getCenterOfMassTransform());
  return X_WB * o.X_OB.inverse();
}

Vector6d Plant::object_twist(int object) const {
  FERRY_CHECK(object >= 0 && object < num_objects());
  const int holder = world_->holder_of_object[object];
  if (holder >= 0) {
    // A held object moves with the end-effector: J(q) q̇ at the object frame's origin.
    const geometry::KinematicChain& chain = *scenario_.agents[holder].chain;
    const Eigen::VectorXd q_h = q(holder);
    const std::vector<Pose> X_WL = chain.link_poses(q_h);
    const Vec3 p_WOo = object_pose(object).translation();
    return chain.jacobian(q_h, X_WL, chain.end_effector_link(), p_WOo) * qd(holder);
  }
  const ObjectBody& o = world_->objects[object];
  const Vec3 w_WO = from_bt(o.body->getAngularVelocity());
  const Vec3 p_WCm = from_bt(o.body->getCenterOfMassPosition());
  const Vec3 p_WOo = object_pose(object).translation();
  Vector6d twist;
  twist << from_bt(o.body->getLinearVelocity()) + w_WO.cross(p_WOo - p_WCm), w_WO;
  return twist;
}

int Plant::grasped_object(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  return world_->agents[agent].held_object;
}

const geometry::Pose& Plant::grasp_transform(int agent) const {
  FERRY_CHECK(grasped_object(agent) >= 0);
  return world_->agents[agent].X_EO;
}

std::optional<HeldLoad> Plant::held_load(int agent) const {
  const int object = grasped_object(agent);
  if (object < 0) return std::nullopt;
  return HeldLoad{world_->objects[object].inertial, world_->agents[agent].X_EO};
}

void Plant::set_agent_state(int agent, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  AgentBody& a = world_->agents[agent];
  FERRY_CHECK(q.size() == static_cast<int>(a.bullet_link_of_q.size()) && qd.size() == q.size());
  for (int k = 0; k < q.size(); ++k) {
    a.multibody->setJointPos(a.bullet_link_of_q[k], q[k]);
    a.multibody->setJointVel(a.bullet_link_of_q[k], qd[k]);
  }
  world_->update_kinematics(a);  // a held object is a link of the agent: it moves along
}

void Plant::set_object_pose(int object, const geometry::Pose& X_WO) {
  FERRY_CHECK(object >= 0 && object < num_objects());
  FERRY_CHECK(world_->holder_of_object[object] < 0);
  ObjectBody& o = world_->objects[object];
  o.body->setCenterOfMassTransform(to_bt(Pose(X_WO * o.X_OB)));
  o.body->setLinearVelocity(btVector3(0, 0, 0));
  o.body->setAngularVelocity(btVector3(0, 0, 0));
  world_->end_rest(o);
  wake(*o.body, world_->options.allow_sleeping);
}

Eigen::VectorXd Plant::gravity_compensation(int agent) const {
  return gravity_vector(*scenario_.agents.at(agent).chain, q(agent), from_bt(world_->world.getGravity()),
                        held_load(agent));
}

Eigen::VectorXd Plant::gravity_compensation(int agent, const std::vector<geometry::Pose>& X_WL) const {
  Eigen::VectorXd g;
  gravity_compensation(agent, X_WL, g);
  return g;
}

void Plant::gravity_compensation(int agent, const std::vector<geometry::Pose>& X_WL, Eigen::VectorXd& g) const {
  gravity_vector(*scenario_.agents.at(agent).chain, X_WL, from_bt(world_->world.getGravity()), held_load(agent), g);
}

Eigen::MatrixXd Plant::mass_matrix(int agent) const {
  return dynamics::mass_matrix(*scenario_.agents.at(agent).chain, q(agent), held_load(agent));
}

double Plant::kinetic_energy(int agent, const std::vector<geometry::Pose>& X_WL) const {
  World& w = *world_;
  joint_state(agent, w.scratch_q, w.scratch_qd);
  return dynamics::kinetic_energy(*scenario_.agents.at(agent).chain, w.scratch_q, X_WL, w.scratch_qd, held_load(agent));
}

void Plant::set_torques(int agent, const Eigen::VectorXd& tau) {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  AgentBody& a = world_->agents[agent];
  FERRY_CHECK(tau.size() == a.tau.size());
  FERRY_CHECK(tau.allFinite());
  a.tau = tau;
}

const Eigen::VectorXd& Plant::torques(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  return world_->agents[agent].tau;
}

double Plant::closing_force_limit() const { return world_->closing_force_limit; }
double Plant::closing_pivot_reach() const { return world_->closing_pivot_reach; }

const Eigen::VectorXd& Plant::effort_limits(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  return world_->agents[agent].effort_limit;
}

long Plant::saturated_steps(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  return world_->agents[agent].saturated_steps;
}

void Plant::step() {
  for (AgentBody& a : world_->agents) {
    bool saturated = false;
    for (int k = 0; k < a.tau.size(); ++k) {
      // The actuators deliver at most the URDF effort: τ_k is clamped to [−effort_k, effort_k].
      const double limit = a.effort_limit[k];
      const double applied = std::clamp(a.tau[k], -limit, limit);
      saturated = saturated || applied != a.tau[k];
      a.multibody->addJointTorque(a.bullet_link_of_q[k], applied);
    }
    a.saturated_steps += saturated;
  }
  // maxSubSteps = 0: exactly one step of dt (the default would use a fixed 1/60 s sub-step).
  world_->world.stepSimulation(dt_, 0, dt_);
  world_->end_touched_rests();
  ++step_count_;
}

void Plant::attach(int agent, int object) {
  FERRY_CHECK(agent >= 0 && agent < num_agents() && object >= 0 && object < num_objects());
  World& w = *world_;
  AgentBody& a = w.agents[agent];
  FERRY_CHECK(a.held_object < 0 && w.holder_of_object[object] < 0);
  FERRY_CHECK(w.closed_object[agent] < 0);  // attach may rebuild the multibody a closing constraint uses
  ObjectBody& o = w.objects[object];
  const geometry::KinematicChain& chain = *scenario_.agents[agent].chain;
  const int ee = chain.end_effector_link();
  const int ee_bullet = a.bullet_link_of_link[ee];
  const Pose X_WBe = w.bullet_frame(a, ee_bullet);
  const Pose X_WBo = from_bt(o.body->getCenterOfMassTransform());
  a.X_EO = a.X_LB[ee] * X_WBe.inverse() * X_WBo * o.X_OB.inverse();
  // Def. 4's rigid grasp, exactly: the object becomes the agent's load link at its current pose
  // relative to the end-effector, and leaves the world as a free body. The grasp is instantaneous:
  // the object takes the end-effector's velocity (the grasp controller attaches at rest).
  w.end_rest(o);  // detach puts it back as a free body
  w.world.removeRigidBody(o.body.get());
  w.rebuild_multibody(a, chain, /*with_load_link=*/true);
  w.set_load(a, ee_bullet, &o, X_WBe.inverse() * X_WBo);
  a.load_collider = std::make_unique<btMultiBodyLinkCollider>(a.multibody.get(), a.load_link);
  a.load_collider->setCollisionShape(o.body->getCollisionShape());
  a.load_collider->setFriction(o.body->getFriction());
  tag(*a.load_collider, BodyRef{BodyRef::Kind::kObject, object, -1});
  a.multibody->getLink(a.load_link).m_collider = a.load_collider.get();
  a.held_object = object;
  w.holder_of_object[object] = agent;
  w.world.addCollisionObject(a.load_collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
  w.update_kinematics(a);
}

void Plant::detach(int agent) {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  World& w = *world_;
  AgentBody& a = w.agents[agent];
  if (a.held_object < 0) return;
  const int object = a.held_object;
  for (int closed : w.closed_object) FERRY_CHECK(closed != object);  // open the group's grasps first
  ObjectBody& o = w.objects[object];
  // The free body starts where the load link is, with its rigid velocity (J q̇ at the CoM).
  const Pose X_WB = w.bullet_frame(a, a.load_link);
  const geometry::KinematicChain& chain = *scenario_.agents[agent].chain;
  const Eigen::VectorXd q_a = q(agent);
  const Vector6d twist =
      chain.jacobian(q_a, chain.link_poses(q_a), chain.end_effector_link(), X_WB.translation()) * qd(agent);
  w.world.removeCollisionObject(a.load_collider.get());
  a.multibody->getLink(a.load_link).m_collider = nullptr;
  a.load_collider.reset();
  w.rebuild_multibody(a, chain, /*with_load_link=*/false);
  o.body->setCenterOfMassTransform(to_bt(X_WB));
  o.body->setLinearVelocity(to_bt(Vec3(twist.head<3>())));
  o.body->setAngularVelocity(to_bt(Vec3(twist.tail<3>())));
  w.holder_of_object[object] = -1;
  a.held_object = -1;
  a.X_EO = Pose::Identity();
  w.world.addRigidBody(o.body.get());
  wake(*o.body, w.options.allow_sleeping);  // it may have slept before its grasp
}

void Plant::ignore_collisions(int agent, int object, bool ignore) {
  FERRY_CHECK(agent >= 0 && agent < num_agents() && object >= 0 && object < num_objects());
  World& w = *world_;
  if (ignore) {
    w.ignored_pairs.insert({agent, object});
  } else {
    w.ignored_pairs.erase({agent, object});
  }
  w.refresh_pairs(agent, object);
}

std::vector<Contact> Plant::contacts() const {
  const World& w = *world_;
  auto name_of = [&](const BodyRef& body) -> std::string {
    switch (body.kind) {
      case BodyRef::Kind::kGround:
        return "ground";
      case BodyRef::Kind::kAgent:
        return scenario_.agents[body.index].name + "/" + scenario_.agents[body.index].chain->links()[body.link].name;
      case BodyRef::Kind::kObject:
        return scenario_.objects[body.index].name;
    }
    return "";
  };
  std::vector<Contact> found;
  btCollisionDispatcher& dispatcher = const_cast<ObjectGroundDispatcher&>(w.dispatcher);
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const BodyRef body0 = body_of(manifold->getBody0());
    const BodyRef body1 = body_of(manifold->getBody1());
    const bool object_on_ground =
        (body0.kind == BodyRef::Kind::kGround && body1.kind == BodyRef::Kind::kObject) ||
        (body1.kind == BodyRef::Kind::kGround && body0.kind == BodyRef::Kind::kObject);
    if (object_on_ground || !w.filter.may_collide(body0, body1)) continue;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      if (point.getDistance() >= 0) continue;
      BodyRef a = body_of(manifold->getBody0(), point.m_index0);
      BodyRef b = body_of(manifold->getBody1(), point.m_index1);
      const bool swap = body_less(b, a);
      if (swap) std::swap(a, b);
      Contact contact;
      contact.a = a;
      contact.b = b;
      contact.name_a = name_of(a);
      contact.name_b = name_of(b);
      contact.p_W = from_bt((point.getPositionWorldOnA() + point.getPositionWorldOnB()) / 2);
      contact.normal_W = from_bt(point.m_normalWorldOnB) * (swap ? -1.0 : 1.0);
      contact.penetration = -point.getDistance();
      found.push_back(std::move(contact));
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const Contact& x, const Contact& y) {
    if (!(x.a == y.a)) return body_less(x.a, y.a);
    return body_less(x.b, y.b);
  });
  return found;
}

// ---- Cooperative groups (dynamics/cooperative_group.h): closing the kinematic chain ----------
// The object is a load link of its first holder's multibody (attach); every other holder's
// end-effector is fixed to that load link by a btMultiBodyFixedConstraint at their relative pose
// when the grasp closes, pivot at the end-effector frame's origin (the grasp point).

namespace {

// Bullet's fixed constraint is velocity-level; the drift it leaves (the solver's residual) is pulled
// back by an error reduction term, which the world's contacts do not have (PlantOptions::contact_erp
// is 0 after settling): this constraint uses its own, 0.8 (a 2 mm error without it after 0.5 s of
// carrying half a 4 kg bar; with Bullet's default 0.2 the group's navigation-function transport of
// coop_transport.yaml drifted 4e-6 m in the grasp, with 0.8 1.8e-6 m: docs/dynamics.md "Cooperative groups").
class ClosingConstraint : public btMultiBodyFixedConstraint {
 public:
  using btMultiBodyFixedConstraint::btMultiBodyFixedConstraint;
  static constexpr double kErrorReduction = 0.8;

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    btContactSolverInfo own = info;
    own.m_erp = own.m_erp2 = kErrorReduction;
    btMultiBodyFixedConstraint::createConstraintRows(rows, data, own);
  }
};

}  // namespace

void Plant::close_grasp(int agent, int object) {
  FERRY_CHECK(agent >= 0 && agent < num_agents() && object >= 0 && object < num_objects());
  World& w = *world_;
  const int holder = w.holder_of_object[object];
  FERRY_CHECK(holder >= 0 && holder != agent && w.agents[agent].held_object < 0 && w.closed_object[agent] < 0);
  AgentBody& a = w.agents[agent];
  AgentBody& h = w.agents[holder];
  const geometry::KinematicChain& chain = *scenario_.agents[agent].chain;
  const int ee = chain.end_effector_link();
  const int ee_bullet = a.bullet_link_of_link[ee];
  const Pose X_WBe = w.bullet_frame(a, ee_bullet);
  const Pose X_WBl = w.bullet_frame(h, h.load_link);
  const Vec3 p_W = X_WBe * Vec3(a.X_LB[ee].inverse().translation());  // the end-effector frame's origin
  // Both constraint frames are the world axes at closing time, so the constraint holds the
  // end-effector's orientation relative to the object as it is now.
  auto constraint = std::make_unique<ClosingConstraint>(
      a.multibody.get(), ee_bullet, h.multibody.get(), h.load_link, to_bt(Vec3(X_WBe.inverse() * p_W)),
      to_bt(Vec3(X_WBl.inverse() * p_W)), to_bt(Mat3(X_WBe.linear().transpose())), to_bt(Mat3(X_WBl.linear().transpose())));
  // Bullet clamps every row's accumulated impulse in a step to ±this (its default is 100 N·s).
  constraint->setMaxAppliedImpulse(w.closing_force_limit * dt_);
  // How far the pivot on the object is from the first holder's end-effector frame origin.
  const int holder_ee = scenario_.agents[holder].chain->end_effector_link();
  const Vec3 p_WH = w.bullet_frame(h, h.bullet_link_of_link[holder_ee]) * Vec3(h.X_LB[holder_ee].inverse().translation());
  w.closing_pivot_reach = std::max(w.closing_pivot_reach, (p_W - p_WH).norm());
  w.world.addMultiBodyConstraint(constraint.get());
  w.closing[agent] = std::move(constraint);
  w.closed_object[agent] = object;
  ignore_collisions(agent, object, true);
}

void Plant::open_grasp(int agent) {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  World& w = *world_;
  if (w.closed_object[agent] < 0) return;
  w.world.removeMultiBodyConstraint(w.closing[agent].get());
  w.closing[agent].reset();
  ignore_collisions(agent, w.closed_object[agent], false);
  w.closed_object[agent] = -1;
}

int Plant::closed_grasp_object(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  return world_->closed_object[agent];
}

ClosingLoad Plant::closing_load(int agent) const {
  FERRY_CHECK(agent >= 0 && agent < num_agents());
  const World& w = *world_;
  ClosingLoad load;
  if (w.closed_object[agent] < 0) return load;
  btMultiBodyFixedConstraint& constraint = *w.closing[agent];
  Vec3 impulse, angular_impulse;  // Bullet's rows: three translational, then three rotational
  for (int row = 0; row < 3; ++row) {
    impulse[row] = constraint.getAppliedImpulse(row);
    angular_impulse[row] = constraint.getAppliedImpulse(row + 3);
  }
  load.force = impulse.norm() / dt_;
  load.torque = angular_impulse.norm() / dt_;
  return load;
}

}  // namespace ferry::dynamics
