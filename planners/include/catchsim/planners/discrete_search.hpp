#pragma once
/// The paper's discrete search (Algorithm 1): a grid over base x, y and catch time, the analytic
/// IK for the arm, and the cheapest feasible sample. The search is exact over its grid; it visits
/// base offsets in order of their cost and bounds each IK branch by its partial cost, so most
/// samples are rejected at their first joint.

#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/ur_ik_core.hpp"

#include <vector>

namespace catchsim {

struct DiscreteSearchParams {
  double dx = 0.05;       ///< base x step, m
  double dy = 0.05;       ///< base y step, m
  double dt = 0.05;       ///< catch-time step, s
  double range_x = 0.35;  ///< half-width of the base x window around the current base, m
  double range_y = 0.35;
  double t_cap = 1.0;     ///< cap on T_max (Eqn 10), s
  double q6 = 1.5707963267948966;  ///< the fixed sixth joint, rad (q6_deg in a spec)
  /// Size the base window by what the base can reach (`range=auto` in a spec): offsets up to
  /// qd_max * t_cap per axis, and each time slice keeps those within its reach interval (Eqn 5)
  /// from the current base position and velocity. Replaces range_x and range_y.
  bool auto_range = false;
  /// Catch times between slices: in every slice interval where, for a base offset, the ball enters
  /// or leaves what that base can catch (its reach by then and Eqn 7's catch space), refine_t more
  /// samples at equal spacing. 0 = the paper's grid. Catches that exist only between two slices,
  /// a fast ball crossing the catch space, are what a coarse dt loses.
  int refine_t = 0;
  /// Catch times solved for between slices: in every interval between two slices where the ball
  /// is within a base offset's catch at either end and neither end catches, a golden-section
  /// search in t of solve_t evaluations for the time at which the catch is most feasible (the
  /// largest slack of any IK branch to the limits, the ramps' reach and Eqn 7); the cheapest
  /// branch at that time joins the search (before the first slice and after the last, none). Then the winner's time moves within dt either side, at its base, by
  /// solve_t golden-section steps on the cost. 0 = off. The search moves t continuously, so it
  /// finds catches that open and close between slices while the ball stays inside the catch
  /// space, which refine_t does not.
  int solve_t = 0;
  /// Velocity-matched catches and soft hands (match=, match_steps=, impact_weight=, impact_bound=,
  /// soft=): the grid gains the match share, and the search stays exact over it.
  CatchMatching matching;

  /// The spec's parameters: dx, dy, dt (also positional), range_x, range_y, t_cap, q6_deg,
  /// auto_range, refine_t, solve_t, and matching's.
  void fields(fields::Archive& a);
  /// Throws InputError naming a step <= 0, a negative range, a cap <= 0 or an oversized grid.
  void validate() const;
  /// The defaults for a robot: q6 is its q6_fixed.
  static DiscreteSearchParams defaults(const RobotModel& model);
};

/// A joint's window, its reach within its limits: the cosine and sine of its centre, the cosine of
/// its half-width (2 when empty, -2 when wider than a turn), and the half-width itself (negative
/// when empty) with its own cosine and sine.
struct AngularWindow {
  double cos_mid, sin_mid, cos_half, half, cos_half_raw, sin_half;
};

class DiscreteSearchPlanner final : public Planner {
 public:
  DiscreteSearchPlanner(const RobotModel& model, const DiscreteSearchParams& params);
  std::string name() const override;
  const DiscreteSearchParams& params() const { return params_; }
  /// The base window searched: range_x and range_y, or with auto_range what the base can reach.
  double window_x() const { return window_x_; }
  double window_y() const { return window_y_; }
  /// The grid: base offsets ix in [-cells_x(), cells_x()] (and iy), catch-time slices k in
  /// [1, slices()] (those past a problem's horizon are not searched).
  long cells_x() const;
  long cells_y() const;
  long slices() const { return static_cast<long>(slices_.size()); }
  /// One grid sample in the search's place: the base at q0 + (ix dx, iy dy), the catch k dt from
  /// now, its cheapest feasible IK branch (and share, matched) computed as the search computes
  /// its samples, so the search's own cell gives its plan bit for bit; NoSolution when none, or
  /// for a cell off the grid or past the horizon. A catch-point policy's answer in DS's terms.
  PlanResult plan_at_cell(const CatchProblem& problem, long ix, long iy, long k);

 protected:
  PlanResult solve(const CatchProblem& problem) override;

 private:
  struct BaseOffset {
    double dx, dy, dist_sq;
  };
  struct TimeSlice {
    double t;
    bool usable;           ///< false: this catch time drops out for every base offset
    Eigen::Vector3d c_D0;  ///< ball position relative to the base-independent part of X_WD0
    Eigen::Vector3d n_D0;  ///< approach normal in DH frame 0
    double speed;          ///< the ball's speed at t
    std::array<ReachInterval, kDof> reach;
    /// Angular windows of q1 to q5 (reach within limits), so that a root can be rejected from
    /// its sine and cosine without an atan2. q2's to q4's only with matching on: without it the
    /// cost budget cuts first, and building them would cost more than they save.
    std::array<AngularWindow, kArmDof - 1> window;
  };

  RobotModel model_;
  DiscreteSearchParams params_;
  double window_x_ = 0.0, window_y_ = 0.0;
  double arm_reach_ = 0.0;  ///< farthest catch point from the shoulder, m
  detail::UrIkGeometry geometry_;
  Eigen::Matrix3d R_D0W_;
  std::vector<BaseOffset> offsets_;  ///< sorted by distance, built once
  std::vector<TimeSlice> slices_;    ///< scratch, sized once for the largest horizon
  /// refine_t > 0: the samples between slice k and k + 1 at slot k * refine_t, built the first
  /// time an offset needs them in a plan.
  std::vector<TimeSlice> between_;
  std::vector<char> between_built_;
  std::array<TimeSlice, 2> probes_{};  ///< solve_t's two golden-section probes
  ArmVector cos_q0_, sin_q0_;        ///< of the plan's start configuration

  bool build_slice(TimeSlice& s, double t, const CatchProblem& problem) const;
  struct BaseSample {
    double x, y;
    Eigen::Vector3d d_D0;  ///< the base's part of the catch point in DH frame 0
  };
  /// One plan's search, pass by pass (discrete_search.cpp).
  struct Search;
  /// How feasible a catch is with the base at `base` at slice s's time: the largest over IK
  /// branches of the smallest slack (rad or m; > 0 inside every bound). Branches whose arm cost
  /// exceeds budget, or whose slack falls to floor, are cut; then the result is at most floor.
  double catch_margin(const TimeSlice& s, const CatchProblem& problem, const BaseSample& base, double floor,
                      double budget) const;
};

}  // namespace catchsim
