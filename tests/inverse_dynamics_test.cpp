// The inverse dynamics the direct motor solve uses, against Bullet's own forward dynamics: on
// random chains of revolute, prismatic and fixed links, with random inertias, states and
// accelerations, the torques it finds, applied as joint torques in a Bullet world with gravity
// and nothing else, give back the accelerations to round-off. And the joint loads of a force at
// a point of a link, against Bullet's own contact Jacobian.
#include "inverse_dynamics.hpp"

#include "catchsim/throws/random.hpp"
#include "test_support.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <gtest/gtest.h>

#include <memory>

namespace catchsim {
namespace {

btVector3 random_vector(Rng& rng, double scale) {
  return btVector3(rng.uniform(-scale, scale), rng.uniform(-scale, scale), rng.uniform(-scale, scale));
}

btQuaternion random_rotation(Rng& rng) {
  btQuaternion q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  return q.normalized();
}

/// A random fixed-base chain of revolute, prismatic and fixed links (the first revolute).
void build_chain(Rng& rng, btMultiBody& body, int links) {
  for (int i = 0; i < links; ++i) {
    const double mass = rng.uniform(0.5, 20.0);
    const btVector3 inertia(rng.uniform(0.01, 1.0), rng.uniform(0.01, 1.0), rng.uniform(0.01, 1.0));
    const btVector3 axis = random_vector(rng, 1.0).normalized();
    const int kind = i == 0 ? 0 : static_cast<int>(rng.uniform(0.0, 3.0));
    const btQuaternion rot = random_rotation(rng);
    const btVector3 pivot = random_vector(rng, 0.5), to_com = random_vector(rng, 0.3);
    if (kind == 0)
      body.setupRevolute(i, mass, inertia, i - 1, rot, axis, pivot, to_com, true);
    else if (kind == 1)
      body.setupPrismatic(i, mass, inertia, i - 1, rot, axis, pivot, to_com, true);
    else
      body.setupFixed(i, mass, inertia, i - 1, rot, pivot, to_com);
  }
  body.finalizeMultiDof();
}

/// The largest difference between the accelerations asked for and those Bullet's step gives.
double round_trip_error(Rng& rng, int links) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81));
  btMultiBody body(links, 0.0, btVector3(0, 0, 0), true, false);
  build_chain(rng, body, links);
  body.setLinearDamping(0.0);
  body.setAngularDamping(0.0);
  world.addMultiBody(&body);
  for (int i = 0; i < links; ++i)
    if (body.getLink(i).m_dofCount == 1) {
      body.setJointPos(i, rng.uniform(-2.0, 2.0));
      body.setJointVel(i, rng.uniform(-3.0, 3.0));
    }
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  body.forwardKinematics(world_to_local, local_origin);
  const int n = body.getNumDofs();
  btAlignedObjectArray<double> qdd, tau, qd0;
  qdd.resize(n);
  tau.resize(n);
  qd0.resize(n);
  for (int d = 0; d < n; ++d) qdd[d] = rng.uniform(-20.0, 20.0);
  for (int i = 0; i < links; ++i)
    if (body.getLink(i).m_dofCount == 1) qd0[body.getLink(i).m_dofOffset] = body.getJointVel(i);
  // Gravity on each link, as Bullet's world applies it before its solve.
  for (int i = 0; i < links; ++i) body.addLinkForce(i, world.getGravity() * body.getLinkMass(i));
  InverseDynamicsScratch scratch;
  joint_torques(body, &qdd[0], &tau[0], scratch);
  body.clearForcesAndTorques();
  for (int i = 0; i < links; ++i)
    if (body.getLink(i).m_dofCount == 1) body.addJointTorque(i, tau[body.getLink(i).m_dofOffset]);
  const double h = 1e-3;
  world.stepSimulation(h, 0, h);
  double worst = 0.0;
  for (int i = 0; i < links; ++i) {
    if (body.getLink(i).m_dofCount != 1) continue;
    const int d = body.getLink(i).m_dofOffset;
    const double reached = (body.getJointVel(i) - qd0[d]) / h;
    worst = std::max(worst, std::abs(reached - qdd[d]) / (1.0 + std::abs(qdd[d])));
  }
  world.removeMultiBody(&body);
  return worst;
}

TEST(InverseDynamics, BulletsForwardPassGivesBackTheAccelerations) {
  Rng rng(testing::test_seed(), 0, 13);
  double worst = 0.0;
  for (int trial = 0; trial < testing::scaled(200); ++trial)
    worst = std::max(worst, round_trip_error(rng, 1 + trial % 9));
  std::printf("largest relative acceleration error: %.3g\n", worst);
  EXPECT_LT(worst, 1e-8);
}

/// The largest difference, relative to the force's size, between add_point_force's joint loads
/// and the force's size times Bullet's Jacobian along it (fillContactJacobianMultiDof).
double point_force_error(Rng& rng, int links) {
  btMultiBody body(links, 0.0, btVector3(0, 0, 0), true, false);
  build_chain(rng, body, links);
  for (int i = 0; i < links; ++i)
    if (body.getLink(i).m_dofCount == 1) body.setJointPos(i, rng.uniform(-2.0, 2.0));
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  body.forwardKinematics(world_to_local, local_origin);
  const int n = body.getNumDofs();
  const int link = static_cast<int>(rng.uniform(0.0, links - 1e-9));
  const btVector3 p = body.getLink(link).m_cachedWorldTransform.getOrigin() + random_vector(rng, 0.2);
  const btVector3 F = random_vector(rng, 5.0);
  btAlignedObjectArray<double> tau, jac;
  tau.resize(n, 0.0);
  jac.resize(6 + n, 0.0);
  add_point_force(body, link, p, F, n > 0 ? &tau[0] : nullptr);
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  body.fillContactJacobianMultiDof(link, p, F.normalized(), &jac[0], scratch_r, scratch_v, scratch_m);
  double worst = 0.0;
  for (int d = 0; d < n; ++d) worst = std::max(worst, std::abs(tau[d] - F.length() * jac[6 + d]) / F.length());
  return worst;
}

TEST(InverseDynamics, APointForcesJointLoadsAreBulletsJacobianTransposed) {
  Rng rng(testing::test_seed(), 0, 14);
  double worst = 0.0;
  for (int trial = 0; trial < testing::scaled(200); ++trial) worst = std::max(worst, point_force_error(rng, 1 + trial % 9));
  std::printf("largest joint load error per newton: %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace catchsim
