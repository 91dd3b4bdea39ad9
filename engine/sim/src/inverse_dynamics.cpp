#include "inverse_dynamics.hpp"

namespace catchsim {

// Bullet's conventions, as its articulated-body pass uses them: each link's frame sits at its
// centre of mass; a motion vector is (angular, linear), a force vector (linear force, torque);
// link i's parent is link p, its vectors at index i + 1, the base's at 0.
void joint_torques(const btMultiBody& body, const double* qdd, double* tau, InverseDynamicsScratch& s) {
  const int n = body.getNumLinks();
  s.velocity.resize(n + 1);
  s.acceleration.resize(n + 1);
  s.force.resize(n + 1);
  s.rot_from_world.resize(n + 1);
  s.rot_from_parent.resize(n);
  s.velocity[0].setZero();
  s.acceleration[0].setZero();
  s.force[0].setZero();
  s.rot_from_world[0] = btMatrix3x3(body.getWorldToBaseRot());
  btSpatialTransformationMatrix from_parent;
  // Outward: each link's velocity and acceleration, and the force that gives it that
  // acceleration with its velocity-product terms, less the forces applied to it.
  for (int i = 0; i < n; ++i) {
    const btMultibodyLink& L = body.getLink(i);
    const int p = L.m_parent + 1;
    s.rot_from_parent[i] = btMatrix3x3(L.m_cachedRotParentToThis);
    from_parent.m_rotMat = s.rot_from_parent[i];
    from_parent.m_trnVec = L.m_cachedRVector;
    s.rot_from_world[i + 1] = from_parent.m_rotMat * s.rot_from_world[p];
    btSpatialMotionVector& v = s.velocity[i + 1];
    btSpatialMotionVector& a = s.acceleration[i + 1];
    from_parent.transform(s.velocity[p], v);
    from_parent.transform(s.acceleration[p], a);
    btSpatialMotionVector joint_velocity;
    joint_velocity.setZero();
    for (int d = 0; d < L.m_dofCount; ++d) {
      joint_velocity += L.m_axes[d] * body.getJointVelMultiDof(i)[d];
      a += L.m_axes[d] * qdd[L.m_dofOffset + d];
    }
    v += joint_velocity;
    a += v.cross(joint_velocity);
    const btVector3& w = v.getAngular();
    const btVector3 Iw = L.m_inertiaLocal * w;
    btSpatialForceVector& f = s.force[i + 1];
    f.setVector(L.m_inertiaLocal * a.getAngular(), L.m_mass * a.getLinear());
    f.addLinear(L.m_mass * w.cross(v.getLinear()));
    if (body.getUseGyroTerm()) f.addAngular(w.cross(Iw));
    f.addVector(-(s.rot_from_world[i + 1] * body.getLinkTorque(i)),
                -(s.rot_from_world[i + 1] * body.getLinkForce(i)));
  }
  // Inward: each joint bears its link's force and its children's.
  for (int i = n - 1; i >= 0; --i) {
    const btMultibodyLink& L = body.getLink(i);
    for (int d = 0; d < L.m_dofCount; ++d) tau[L.m_dofOffset + d] = L.m_axes[d].dot(s.force[i + 1]);
    from_parent.m_rotMat = s.rot_from_parent[i];
    from_parent.m_trnVec = L.m_cachedRVector;
    btSpatialForceVector to_parent;
    from_parent.transformInverse(s.force[i + 1], to_parent);
    s.force[L.m_parent + 1] += to_parent;
  }
}

// A joint's spatial axis, in its link's frame at the centre of mass c, is (a, a x d) for a revolute
// joint (d from the joint's pivot to c) and (0, a) for a prismatic one; against the wrench
// ((p - c) x F, F) at c it gives a . ((p - pivot) x F) and a . F.
void add_point_force(const btMultiBody& body, int link, const btVector3& p, const btVector3& F, double* tau) {
  for (int i = link; i >= 0; i = body.getLink(i).m_parent) {
    const btMultibodyLink& L = body.getLink(i);
    const btQuaternion R = L.m_cachedWorldTransform.getRotation();
    const btVector3 moment = (p - L.m_cachedWorldTransform.getOrigin()).cross(F);
    for (int d = 0; d < L.m_dofCount; ++d)
      tau[L.m_dofOffset + d] += quatRotate(R, L.m_axes[d].m_topVec).dot(moment) + quatRotate(R, L.m_axes[d].m_bottomVec).dot(F);
  }
}

}  // namespace catchsim
