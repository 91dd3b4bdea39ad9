#pragma once
/// The branch enumeration behind solve_ik, shared with the discrete-search planner so that both use
/// one IK. A visitor sees each joint angle as soon as it is known, in the order q1, q5, q3, q2, q4,
/// and can cut the branch there; this is what lets the planner reject a sample at its first failing
/// joint without a second copy of the kinematics.

#include "catchsim/robot/ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace catchsim::detail {

/// Geometry the enumeration needs, derived once from a RobotModel.
struct UrIkGeometry {
  double d1, a2, a3, d4, d5;
  double d6_tool;        ///< d6 plus the tool offset: the catch point's distance from the wrist centre
  double reach_sq;       ///< bound on |p05 - o1|^2 (a necessary condition, cheap to test first)
};

UrIkGeometry make_ik_geometry(const RobotModel& model);

inline constexpr double kSingularSin = 1e-8;

/// What the geometry allowed, before the visitor's own decisions.
struct IkEnumeration {
  bool wrist_reachable = false;  ///< q1 has real roots
  bool regular = false;          ///< some q1 root has sin q5 away from 0
};

/// True for a visitor that declares `static constexpr bool kAnglesAtSolution = true`: it is asked
/// joint() only once a branch's five sines and cosines have all passed precheck, then for each joint
/// in the usual order, so that a branch cut by a later precheck costs no atan2. Its precheck must
/// then not rely on joint() having seen the joints before it.
template <class V, class = void>
struct AnglesAtSolution : std::false_type {};
template <class V>
struct AnglesAtSolution<V, std::void_t<decltype(V::kAnglesAtSolution)>> : std::bool_constant<V::kAnglesAtSolution> {};

/// q1's and q5's sines and cosines for a visitor that takes its angles at the solution, and those
/// angles once worked out (NaN until then), shared by the branches below them.
struct DeferredAngles {
  double s1 = 0.0, c1 = 0.0, q1 = std::numeric_limits<double>::quiet_NaN();
  double s5_abs = 0.0, c5 = 0.0, q5_abs = std::numeric_limits<double>::quiet_NaN();
  bool q5_negative = false;
};
/// What an eager visitor carries instead: nothing.
struct NoDeferredAngles {};

/// The elbow branches of one (q1, q5): q3, then q2 and q4 by angle subtraction, for the wrist's
/// frame-4 origin (u, v) in the (x1, y1) plane, |(u, v)|^2 = rho_sq, cos q3 = c3 and q234's cosine
/// and sine. q holds q1, q5 and q6 (or `late` their sines and cosines); each solution found goes to
/// the visitor.
template <class Visitor, class Late>
void enumerate_elbows(const UrIkGeometry& g, double u, double v, double rho_sq, double c3, double c234, double s234,
                      ArmVector& q, Visitor& visitor, [[maybe_unused]] Late& late) {
  constexpr bool kLate = AnglesAtSolution<Visitor>::value;
  const double s3_abs = std::sqrt(1.0 - c3 * c3);
  const double k1 = g.a2 + g.a3 * c3;
  double q3_abs = -1.0;  // shared by both elbows, computed on first use
  for (int i3 = 0; i3 < 2; ++i3) {
    const double s3 = i3 == 0 ? s3_abs : -s3_abs;
    if (!visitor.precheck(2, s3, c3)) continue;
    double q3 = 0.0;
    if constexpr (!kLate) {
      if (q3_abs < 0.0) q3_abs = std::atan2(s3_abs, c3);
      q3 = i3 == 0 ? q3_abs : -q3_abs;
      if (!visitor.joint(2, q3)) continue;
    }
    // q2 = atan2(v, u) - atan2(a3 s3, a2 + a3 c3), by angle subtraction: |(k1, k2)| = rho.
    const double k2 = g.a3 * s3;
    const double c2 = (u * k1 + v * k2) / rho_sq;
    const double s2 = (v * k1 - u * k2) / rho_sq;
    if (!visitor.precheck(1, s2, c2)) continue;
    double q2 = 0.0;
    if constexpr (!kLate) {
      q2 = std::atan2(s2, c2);
      if (!visitor.joint(1, q2)) continue;
    }
    // q4 = q234 - (q2 + q3), again by angle subtraction.
    const double c23 = c2 * c3 - s2 * s3;
    const double s23 = s2 * c3 + c2 * s3;
    const double c4 = c234 * c23 + s234 * s23;
    const double s4 = s234 * c23 - c234 * s23;
    if (!visitor.precheck(3, s4, c4)) continue;
    if constexpr (kLate) {
      // Every angle now, each as the eager order would have it, and joint() in that order.
      if (std::isnan(late.q1)) late.q1 = std::atan2(late.s1, late.c1);
      if (std::isnan(late.q5_abs)) late.q5_abs = std::atan2(late.s5_abs, late.c5);
      if (q3_abs < 0.0) q3_abs = std::atan2(s3_abs, c3);
      q3 = i3 == 0 ? q3_abs : -q3_abs;
      q2 = std::atan2(s2, c2);
      const double q5 = late.q5_negative ? -late.q5_abs : late.q5_abs;
      if (!visitor.joint(0, late.q1) || !visitor.joint(4, q5) || !visitor.joint(2, q3) || !visitor.joint(1, q2)) continue;
      q[0] = late.q1;
      q[4] = q5;
    }
    const double q4 = std::atan2(s4, c4);
    if (!visitor.joint(3, q4)) continue;
    q[2] = q3;
    q[1] = q2;
    q[3] = q4;
    visitor.solution(q);
    // sin q3 = 0 gives one elbow solution, not two.
    if (s3_abs == 0.0) break;
  }
}

/// Enumerates the arm solutions for a catch point p and unit normal n, both in DH frame 0.
/// Angles come wrapped into [-pi, pi]; joint limits are the visitor's business.
/// Visitor, called in the order q1, q5, q3, q2, q4: bool precheck(int index, double sin_q, double
/// cos_q) may cut a joint before its atan2 (it must only cut what joint() would cut; it comes just
/// before that joint's joint() on the same branch, so its sine and cosine are the branch's, or for
/// AnglesAtSolution before the branch's first joint()); bool joint(int index, double q) -> false
/// cuts the branch; void solution(const ArmVector&).
template <class Visitor>
IkEnumeration enumerate_ik(const UrIkGeometry& g, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                           double q6, Visitor& visitor) {
  IkEnumeration out;
  const Eigen::Vector3d p05 = p - g.d6_tool * n;
  const double dz = p05.z() - g.d1;
  const double r_sq = p05.x() * p05.x() + p05.y() * p05.y();
  if (r_sq + dz * dz > g.reach_sq) return out;
  const double d4_sq = g.d4 * g.d4;
  if (r_sq <= d4_sq) return out;

  // q1: the wrist centre lies at distance d4 along z1 = (s1, -c1, 0).
  const double k = std::sqrt(r_sq - d4_sq);
  constexpr bool kLate = AnglesAtSolution<Visitor>::value;
  ArmVector q;
  q[5] = q6;
  [[maybe_unused]] std::conditional_t<kLate, DeferredAngles, NoDeferredAngles> late;
  for (int i1 = 0; i1 < 2; ++i1) {
    const double sk = i1 == 0 ? k : -k;
    const double s1 = (g.d4 * p05.x() + sk * p05.y()) / r_sq;
    const double c1 = (-g.d4 * p05.y() + sk * p05.x()) / r_sq;
    // q5: z1 . n = cos q5, because the tool axis is z5 = -s5 x4 + c5 y4 and y4 = z1.
    // |n x z1| rather than sqrt(1 - c5^2), which loses half the digits near the singularity.
    const double c5 = s1 * n.x() - c1 * n.y();
    const double nx1 = c1 * n.x() + s1 * n.y();
    const double s5_abs = std::sqrt(n.z() * n.z() + nx1 * nx1);
    const bool singular = s5_abs < kSingularSin;
    out.wrist_reachable = true;
    if (singular) continue;
    out.regular = true;
    if (!visitor.precheck(0, s1, c1)) continue;
    if constexpr (kLate) {
      late = DeferredAngles{s1, c1, std::numeric_limits<double>::quiet_NaN(), s5_abs, c5,
                            std::numeric_limits<double>::quiet_NaN(), false};
    } else {
      const double q1 = std::atan2(s1, c1);
      if (!visitor.joint(0, q1)) continue;
      q[0] = q1;
    }
    double q5_abs = -1.0;  // computed on first use
    for (int i5 = 0; i5 < 2; ++i5) {
      const double s5 = i5 == 0 ? s5_abs : -s5_abs;
      if (!visitor.precheck(4, s5, c5)) continue;
      if constexpr (kLate) {
        late.q5_negative = i5 == 1;
      } else {
        if (q5_abs < 0.0) q5_abs = std::atan2(s5_abs, c5);
        const double q5 = i5 == 0 ? q5_abs : -q5_abs;
        if (!visitor.joint(4, q5)) continue;
        q[4] = q5;
      }
      // x4 from n = -s5 x4 + c5 z1; q234 is its angle in the (x1, y1) plane, y1 = world z of D0.
      const double x4x = (c5 * s1 - n.x()) / s5;
      const double x4y = (-c5 * c1 - n.y()) / s5;
      const double x4z = -n.z() / s5;
      const double c234 = c1 * x4x + s1 * x4y;
      const double s234 = x4z;
      // Frame 4 origin: p05 - d5 z4 with z4 = s234 x1 - c234 y1; planar 2R problem in (x1, y1).
      const double u = c1 * p05.x() + s1 * p05.y() - g.d5 * s234;
      const double v = dz + g.d5 * c234;
      const double rho_sq = u * u + v * v;
      const double c3_raw = (rho_sq - g.a2 * g.a2 - g.a3 * g.a3) / (2.0 * g.a2 * g.a3);
      // Loose enough for the ill-conditioned q1 near the shoulder singularity (r ~ d4).
      if (std::abs(c3_raw) > 1.0 + 1e-9 || !(rho_sq > 0.0)) continue;
      const double c3 = std::clamp(c3_raw, -1.0, 1.0);
      enumerate_elbows(g, u, v, rho_sq, c3, c234, s234, q, visitor, late);
    }
  }
  return out;
}

}  // namespace catchsim::detail
