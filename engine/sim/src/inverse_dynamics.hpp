#pragma once

#include <BulletDynamics/Featherstone/btMultiBody.h>

namespace catchsim {

/// Scratch of joint_torques, kept so that a physics step allocates nothing.
struct InverseDynamicsScratch {
  btAlignedObjectArray<btSpatialMotionVector> velocity, acceleration;
  btAlignedObjectArray<btSpatialForceVector> force;
  btAlignedObjectArray<btMatrix3x3> rot_from_world;
  btAlignedObjectArray<btMatrix3x3> rot_from_parent;  ///< per link: built on the way out, reused in
};

/// The joint forces and torques that give a fixed-base multibody the joint accelerations qdd
/// (one per degree of freedom, in Bullet's dof order) under the forces applied to its links
/// (gravity among them: Bullet applies it before the step's solve) and its velocity-product
/// terms: the recursive Newton-Euler algorithm in Bullet's own link frames, the inverse of the
/// articulated-body pass of a Bullet step (with no damping, as catchsim's robot has none). tau
/// gets one value per degree of freedom.
void joint_torques(const btMultiBody& body, const double* qdd, double* tau, InverseDynamicsScratch& scratch);

/// Adds to tau the joint forces and torques by which a force F (world frame) applied at the world
/// point p of link `link` loads each joint from that link to the base: J(p)^T F, in Bullet's dof
/// order, with the links' frames as forwardKinematics last cached them.
void add_point_force(const btMultiBody& body, int link, const btVector3& p, const btVector3& F, double* tau);

}  // namespace catchsim
