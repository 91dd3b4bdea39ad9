#include "catchsim/planners/discrete_search.hpp"

#include "catchsim/robot/kinematics.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>

namespace catchsim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long kMaxGridSamples = 50'000'000;
// A bound must exceed the incumbent by this relative margin before it prunes, so that rounding in
// the partial sums can never discard the grid's true optimum.
constexpr double kPruneSlack = 1e-12;
// solve_t searches an interval only where a base's margin at one end is above -kSolveWithin (rad
// or m). On hard_planning (3000 throws, solve_t=8) 0.2 caught 81.07 %, 0.3 81.57 % and 0.6
// 81.93 %, with the median plan at 0.88, 0.96 and 1.14 times DS at dt = 0.01: 0.3 is the knee.
constexpr double kSolveWithin = 0.3;
constexpr double kGolden = 0.6180339887498949;  // (sqrt(5) - 1) / 2

/// [lo, hi] intersected with the limits; a window wider than a turn never rejects (cos_half = -2),
/// an empty one rejects every angle (cos_half = 2).
AngularWindow angular_window(const ReachInterval& reach, const JointLimits& lim) {
  const double lo = std::max(reach.lo, lim.q_min), hi = std::min(reach.hi, lim.q_max);
  const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
  const double c = std::cos(half);
  return {std::cos(mid), std::sin(mid), lo > hi ? 2.0 : half >= kPi ? -2.0 : c, half, c, std::sin(half)};
}

/// Golden-section search over (a, b) in `evaluations` steps. eval(x, slot, kept, f) evaluates at x
/// into f, using scratch slot 0 or 1 (the slot of the probe it replaces), given the value of the
/// probe that is kept (-inf for the first), and returns true to stop. keep_left(f1, f2, x2) says
/// whether the bracket keeps (a, x2) rather than (x1, b).
template <class Eval, class KeepLeft>
void golden_section(double a, double b, int evaluations, Eval&& eval, KeepLeft&& keep_left) {
  int lo = 0, hi = 1;
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a), f1 = 0.0, f2 = 0.0;
  if (eval(x1, lo, -kInf, f1) || eval(x2, hi, f1, f2)) return;
  for (int e = 2; e < evaluations; ++e) {
    std::swap(lo, hi);
    if (keep_left(f1, f2, x2)) {  // x1 becomes the upper probe
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kGolden * (b - a);
      if (eval(x1, lo, f2, f1)) return;
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kGolden * (b - a);
      if (eval(x2, hi, f1, f2)) return;
    }
  }
}

/// True unless a joint at (sin, cos) alone costs more than `budget` (in rad^2) away from its start
/// angle: (q - q0)^2 <= b implies cos(q - q0) >= 1 - b/2, with slack on the safe side of rounding.
bool within_cost(double s, double c, double cos_q0, double sin_q0, double budget) {
  return c * cos_q0 + s * sin_q0 >= 1.0 - 0.5 * budget - 1e-9;
}

/// Number of grid points k*step in (0, limit] (or [-limit, limit] per side), robust to rounding.
long steps_within(double limit, double step) {
  return static_cast<long>(std::floor(limit / step + 1e-9));
}

}  // namespace

void DiscreteSearchParams::fields(fields::Archive& a) {
  a.number("dx", dx, fields::positive());
  a.number("dy", dy, fields::positive());
  a.number("dt", dt, fields::positive());
  a.number("range_x", range_x, fields::non_negative());
  a.number("range_y", range_y, fields::non_negative());
  a.number("t_cap", t_cap, fields::positive());
  a.number("q6_deg", q6, fields::finite(), fields::Need::Required, kPi / 180.0);
  a.boolean("auto_range", auto_range);
  a.integer("refine_t", refine_t, 0, 99);
  a.integer("solve_t", solve_t, 0, 60);
  matching.fields(a);
}

DiscreteSearchParams DiscreteSearchParams::defaults(const RobotModel& model) {
  DiscreteSearchParams p;
  p.q6 = model.q6_fixed;
  return p;
}

void DiscreteSearchParams::validate() const {
  fields::validate(fields::of(*this), "ds");
  // Counted in doubles: a tiny step makes counts beyond any integer type (found by fuzz_config).
  const double nx = 2.0 * std::floor(range_x / dx + 1e-9) + 1.0;
  const double ny = 2.0 * std::floor(range_y / dy + 1e-9) + 1.0;
  const double nt = std::floor(t_cap / dt + 1e-9);
  if (solve_t == 1)
    throw InputError("ds: solve_t: a golden-section search needs at least 2 evaluations, got 1 (0 turns it off)");
  if (nt < 1.0)
    throw InputError("ds: empty sample space: no catch time k*dt in (0, t_cap] with dt=" +
                     format_value(dt) + ", t_cap=" + format_value(t_cap));
  if (nx * ny * nt > static_cast<double>(kMaxGridSamples))
    throw InputError("ds: grid of " + format_value(nx * ny * nt) + " samples exceeds the cap of " +
                     std::to_string(kMaxGridSamples) + " (steps too small for the ranges)");
}

DiscreteSearchPlanner::DiscreteSearchPlanner(const RobotModel& model,
                                             const DiscreteSearchParams& params)
    : model_(model), params_(params), geometry_(detail::make_ik_geometry(model)) {
  params_.validate();
  double q6 = params_.q6;
  if (!wrap_into_limits(q6, model_.limits(5)))
    throw InputError("ds: q6 = " + format_value(params_.q6) + " rad is outside joint 6's limits");
  params_.q6 = q6;
  R_D0W_ = dh0_in_world(model_, 0.0, 0.0).linear().transpose();
  arm_reach_ = std::sqrt(geometry_.reach_sq) + geometry_.d6_tool;
  window_x_ = params_.range_x;
  window_y_ = params_.range_y;
  if (params_.auto_range) {
    // No base moves farther than its top speed for the whole horizon, nor beyond its travel.
    const JointLimits &lx = model_.limits(kBaseX), &ly = model_.limits(kBaseY);
    window_x_ = std::min(lx.qd_max * params_.t_cap, lx.q_max - lx.q_min);
    window_y_ = std::min(ly.qd_max * params_.t_cap, ly.q_max - ly.q_min);
    DiscreteSearchParams sized = params_;
    sized.range_x = window_x_;
    sized.range_y = window_y_;
    sized.validate();
  }
  const long nx = steps_within(window_x_, params_.dx);
  const long ny = steps_within(window_y_, params_.dy);
  for (long ix = -nx; ix <= nx; ++ix)
    for (long iy = -ny; iy <= ny; ++iy) {
      const double ox = static_cast<double>(ix) * params_.dx;
      const double oy = static_cast<double>(iy) * params_.dy;
      offsets_.push_back({ox, oy, ox * ox + oy * oy});
    }
  // Stable: equal distances keep the grid order, so the visiting order is fully determined.
  std::stable_sort(offsets_.begin(), offsets_.end(),
                   [](const BaseOffset& a, const BaseOffset& b) { return a.dist_sq < b.dist_sq; });
  slices_.resize(static_cast<std::size_t>(steps_within(params_.t_cap, params_.dt)));
  between_.resize(slices_.size() * static_cast<std::size_t>(params_.refine_t));
  between_built_.resize(slices_.size());
}

std::string DiscreteSearchPlanner::name() const {
  DiscreteSearchParams shown = params_;
  shown.auto_range = false;  // shown as range=auto, the way a spec says it
  std::string name =
      planner_name("DS", {"dx", "dy", "dt"}, fields::of(shown), fields::of(DiscreteSearchParams::defaults(model_)));
  if (params_.auto_range) name.insert(name.size() - 1, " range=auto");
  return name;
}

namespace {

/// IK visitor for one sample: rejects a branch at its first joint that breaks a limit or its ramp
/// reach, or whose partial cost already exceeds the incumbent; a complete branch is re-checked with
/// the shared cost and feasibility and kept when strictly cheaper.
struct BoundedVisitor {
  BoundedVisitor(const RobotModel& m, const CatchProblem& p) : model(m), problem(p) {}
  const RobotModel& model;
  const CatchProblem& problem;
  const std::array<ReachInterval, kDof>* reach = nullptr;
  double bound = 0.0;  ///< cost of the parts fixed before the IK: base and q6
  /// With matching on: the slice's least impact cost, weight * ((1 - share) |b_v|)^2, which every
  /// share's exceeds (match_catch's least-squares velocity never gains on the ball's direction).
  const CatchMatching* matching = nullptr;
  double impact_floor = 0.0;
  MatchedCatch match_best;
  ArmSinCos arm;  ///< the branch's sines and cosines, q6's set by the search (ElbowWindowedVisitor)
  double t = 0.0;
  JointVector candidate;  ///< the branch being built, angles wrapped into the limits
  double partial[kArmDof + 1] = {};
  double best = kInf;
  JointVector q_best = JointVector::Zero();
  double t_best = 0.0;
  int ik_solutions = 0;
  bool sample_feasible = false;

  static constexpr int kDepth[kArmDof] = {0, 3, 2, 4, 1, 0};  // visiting order q1, q5, q3, q2, q4
  const std::array<AngularWindow, kArmDof - 1>* window = nullptr;
  const ArmVector *cos_q0 = nullptr, *sin_q0 = nullptr;  ///< of the start configuration

  /// Cuts from sin and cos alone what joint() would cut, with slack on the safe side of rounding:
  /// a joint outside its reach window (cos(q - mid) < cos(half)); and any joint whose cost alone
  /// overruns the remaining budget, since (q - q0)^2 <= b implies cos(q - q0) >= 1 - b/2.
  bool precheck(int i, double s, double c) const {
    if (i == 0 || i == 4) {
      const AngularWindow& w = (*window)[static_cast<std::size_t>(i)];
      if (c * w.cos_mid + s * w.sin_mid < w.cos_half - 1e-9) return false;
    }
    if (!(best < kInf) || problem.weights.arm <= 0.0) return true;
    const double budget =
        (best * (1.0 + kPruneSlack) - bound - impact_floor - partial[kDepth[i]]) / problem.weights.arm;
    return within_cost(s, c, (*cos_q0)[i], (*sin_q0)[i], budget);
  }

  bool joint(int i, double angle) {
    const JointLimits& lim = model.limits(i);
    if (!wrap_into_limits(angle, lim)) return false;
    if (!joint_end_feasible((*reach)[static_cast<std::size_t>(i)], lim, angle)) return false;
    const int depth = kDepth[i];
    const double d = angle - problem.q0[i];
    partial[depth + 1] = partial[depth] + problem.weights.arm * d * d;
    candidate[i] = angle;
    return bound + impact_floor + partial[depth + 1] <= best * (1.0 + kPruneSlack);
  }

  void solution(const ArmVector&) {
    ++ik_solutions;
    const double c = catch_cost(problem, candidate);
    if (matching != nullptr) {
      // A branch that cannot win is not matched: it passed every bound, as without matching.
      if (!(c + impact_floor < best)) {
        sample_feasible = true;
        return;
      }
      // One forward kinematics for both: the catch point's space, then its Jacobian for the match.
      EndEffectorJacobian J;
      const EndEffector ee = forward_kinematics(model, candidate[kBaseX], candidate[kBaseY], arm, &J);
      // Of check_feasibility only Eqn 7 is left to test: every joint has passed its limits and its
      // slice's reach_interval (the arm's in joint(), the base's in sample(), q6's in build_slice).
      if (!in_catch_space(model, ee.p_WE, candidate[kBaseX], candidate[kBaseY])) return;
      // Rounding's margin: the share that wins is decided by c + m.cost < best below.
      const MatchedCatch m = match_catch(model, problem, candidate, t, *matching, ee, J, best - c + 1e-12 * best);
      if (m.beaten) sample_feasible = true;  // as the bound above: it passed every bound
      if (!m.ok) return;
      sample_feasible = true;
      if (!(c + m.cost < best)) return;
      best = c + m.cost;
      q_best = candidate;
      t_best = t;
      match_best = m;
      return;
    }
    sample_feasible = true;
    if (!(c < best) || !check_feasibility(model, problem, candidate, t).ok()) return;
    best = c;
    q_best = candidate;
    t_best = t;
  }
};

/// With matching on, the cost budget cuts almost nothing, and most branches that end do so at q2's,
/// q3's or q4's reach: these are then cut from their windows too, before their atan2, and the
/// angles are worked out only for a branch that passed every window (on Table I throws 11 atan2
/// per solution were, against the 5 it needs). A wrapper, so that without matching (where it would
/// only slow the cost's cuts) the visitor is as before.
struct ElbowWindowedVisitor {
  static constexpr bool kAnglesAtSolution = true;
  BoundedVisitor& v;
  /// A branch's prechecks all come before its solution, on that branch, so that a solution finds
  /// here its own sines and cosines: its forward kinematics needs no sin or cos of its own.
  bool precheck(int i, double s, double c) {
    if (i >= 1 && i <= 3) {
      const AngularWindow& w = (*v.window)[static_cast<std::size_t>(i)];
      if (c * w.cos_mid + s * w.sin_mid < w.cos_half - 1e-9) return false;
    }
    v.arm.sin[i] = s;
    v.arm.cos[i] = c;
    // The joints before it are costed only at the solution: their share of the budget counts 0 here.
    v.partial[BoundedVisitor::kDepth[i]] = 0.0;
    return v.precheck(i, s, c);
  }
  bool joint(int i, double angle) { return v.joint(i, angle); }
  void solution(const ArmVector& q) { v.solution(q); }
};

/// IK visitor for a sample's feasibility margin: each joint's slack to its limits and its ramp's
/// reach (negative outside), the smallest along a branch, the largest over branches. A branch is
/// cut once it cannot beat the best one (which starts at the caller's floor) or once its cost
/// overruns the budget, as a catch there could not improve the search.
struct MarginVisitor {
  MarginVisitor(const RobotModel& m, const CatchProblem& p) : model(m), problem(p) {}
  const RobotModel& model;
  const CatchProblem& problem;
  const std::array<ReachInterval, kDof>* reach = nullptr;
  double partial[kArmDof + 1] = {};
  double cost[kArmDof + 1] = {};
  double budget = kInf;
  double best = -kInf;
  /// q1's and q5's windows, and the cosine of each half-width narrowed by best: an angle farther
  /// from the centre has a slack below best. Worked out on first use after best changes, since
  /// many samples end before any joint (the wrist out of reach).
  const AngularWindow* windows[2] = {nullptr, nullptr};
  double cos_reach[2] = {-2.0, -2.0};
  bool reach_known = false;
  const ArmVector *cos_q0 = nullptr, *sin_q0 = nullptr;

  void set_best(double b) {
    best = b;
    reach_known = false;
  }

  void update_reach() {
    reach_known = true;
    double sb = 0.0, cb = 1.0;
    if (std::isfinite(best)) {
      sb = std::sin(best);
      cb = std::cos(best);
    }
    for (int j = 0; j < 2; ++j) {
      const AngularWindow& w = *windows[j];
      const double h = w.half - best;
      // cos(half - best) by the difference formula, from the window's own cos and sin.
      cos_reach[j] = !(h < kPi) ? -2.0 : h < 0.0 ? 2.0 : w.cos_half_raw * cb + w.sin_half * sb;
    }
  }

  /// Cuts from sin and cos alone what joint() would cut: q1 or q5 farther from its window's
  /// centre (the angular distance is at most the one joint() measures, so the slack only shrinks),
  /// and a joint whose cost alone overruns what is left of the budget, as BoundedVisitor does.
  bool precheck(int i, double s, double c) {
    if (budget < kInf && problem.weights.arm > 0.0) {
      const double left = (budget - cost[BoundedVisitor::kDepth[i]]) / problem.weights.arm;
      if (!within_cost(s, c, (*cos_q0)[i], (*sin_q0)[i], left)) return false;
    }
    if (i != 0 && i != 4) return true;
    if (!reach_known) update_reach();
    const int j = i == 0 ? 0 : 1;
    return c * windows[j]->cos_mid + s * windows[j]->sin_mid >= cos_reach[j] - 1e-9;
  }

  bool joint(int i, double angle) {
    const JointLimits& lim = model.limits(i);
    const ReachInterval& r = (*reach)[static_cast<std::size_t>(i)];
    if (!wrap_into_limits(angle, lim)) angle = std::remainder(angle, 2.0 * kPi);
    const double lo = std::max(r.lo, lim.q_min), hi = std::min(r.hi, lim.q_max);
    const int depth = BoundedVisitor::kDepth[i];
    const double d = angle - problem.q0[i];
    cost[depth + 1] = cost[depth] + problem.weights.arm * d * d;
    partial[depth + 1] = std::min(partial[depth], std::min(angle - lo, hi - angle));
    return partial[depth + 1] > best && cost[depth + 1] <= budget;
  }

  void solution(const ArmVector&) { set_best(partial[kArmDof - 1]); }
};

}  // namespace

double DiscreteSearchPlanner::catch_margin(const TimeSlice& s, const CatchProblem& problem, const BaseSample& base,
                                           double floor, double budget) const {
  // A time at which no base can catch has no slope to follow; far below any reachable margin.
  constexpr double kUnusable = -1e3;
  if (!s.usable) return std::min(kUnusable, std::nextafter(floor, -kInf));
  const JointLimits &lx = model_.limits(kBaseX), &ly = model_.limits(kBaseY);
  const ReachInterval &rx = s.reach[kBaseX], &ry = s.reach[kBaseY];
  const Eigen::Vector3d p_D0 = s.c_D0 - base.d_D0;
  const CatchSpace& space = model_.catch_space;
  const double slack = std::min({base.x - std::max(rx.lo, lx.q_min), std::min(rx.hi, lx.q_max) - base.x,
                                 base.y - std::max(ry.lo, ly.q_min), std::min(ry.hi, ly.q_max) - base.y,
                                 space.radius - std::sqrt(p_D0.x() * p_D0.x() + p_D0.y() * p_D0.y()), p_D0.z(),
                                 space.height - p_D0.z()});
  // At or below the floor, only that matters: the result is then strictly below it.
  const double below = std::nextafter(floor, -kInf);
  if (slack <= floor) return below;
  MarginVisitor visitor(model_, problem);
  visitor.reach = &s.reach;
  visitor.partial[0] = slack;
  const double d6 = params_.q6 - problem.q0[5];
  visitor.cost[0] = problem.weights.arm * d6 * d6;
  visitor.budget = budget;
  visitor.cos_q0 = &cos_q0_;
  visitor.sin_q0 = &sin_q0_;
  visitor.windows[0] = &s.window[0];
  visitor.windows[1] = &s.window[4];
  visitor.set_best(floor);
  detail::enumerate_ik(geometry_, p_D0, s.n_D0, params_.q6, visitor);
  if (visitor.best > floor) return visitor.best;
  if (floor > -kInf) return below;
  // No IK solution: graded by how far the wrist centre is beyond the arm's reach, below the
  // margins of solutions (for joints within a turn, starting at rest, no slack is below -2 pi).
  const Eigen::Vector3d p05 = p_D0 - geometry_.d6_tool * s.n_D0;
  const double beyond = std::hypot(std::hypot(p05.x(), p05.y()), p05.z() - geometry_.d1) - std::sqrt(geometry_.reach_sq);
  return std::min(slack, -2.0 * kPi - std::max(beyond, 0.0));
}

bool DiscreteSearchPlanner::build_slice(TimeSlice& s, double t, const CatchProblem& problem) const {
  // Ball, normal and every joint's reach at one catch time; a time at which q6 cannot be held, or
  // at which no base offset can bring the ball into Eqn 7's semi-cylinder or the arm's reach,
  // drops out.
  const JointVector& q0 = problem.q0;
  s.t = t;
  s.usable = false;
  const Eigen::Vector3d v = problem.ball.velocity(t);
  const double speed = v.norm();
  if (!(speed > 0.0)) return false;
  for (int i = 0; i < kDof; ++i)
    s.reach[static_cast<std::size_t>(i)] = reach_interval(q0[i], problem.qd0[i], t, model_.limits(i));
  if (!joint_end_feasible(s.reach[5], model_.limits(5), params_.q6)) return false;
  // The base moves horizontally by at most this much by t: its window, cut by its reach.
  const ReachInterval &rx = s.reach[kBaseX], &ry = s.reach[kBaseY];
  if (rx.lo > rx.hi || ry.lo > ry.hi) return false;
  const double max_offset = std::hypot(std::min(window_x_, std::max(rx.hi - q0[kBaseX], q0[kBaseX] - rx.lo)),
                                       std::min(window_y_, std::max(ry.hi - q0[kBaseY], q0[kBaseY] - ry.lo))) *
                            (1.0 + 1e-9);
  s.window[0] = angular_window(s.reach[0], model_.limits(0));
  s.window[4] = angular_window(s.reach[4], model_.limits(4));
  if (params_.matching.on())
    for (int i = 1; i < 4; ++i)
      s.window[static_cast<std::size_t>(i)] = angular_window(s.reach[static_cast<std::size_t>(i)], model_.limits(i));
  s.c_D0 = R_D0W_ * (problem.ball.position(t) - model_.p_BA);
  const CatchSpace& space = model_.catch_space;
  const Eigen::Vector3d d_base = R_D0W_ * Eigen::Vector3d(q0[kBaseX], q0[kBaseY], 0.0);
  const double rho = std::hypot(s.c_D0.x() - d_base.x(), s.c_D0.y() - d_base.y());
  const double shoulder_dist = std::hypot(rho, s.c_D0.z() - geometry_.d1);
  if (s.c_D0.z() < 0.0 || s.c_D0.z() > space.height || rho > space.radius + max_offset ||
      shoulder_dist > arm_reach_ + max_offset)
    return false;
  s.n_D0 = R_D0W_ * (-v / speed);
  s.speed = speed;
  s.usable = true;
  return true;
}

/// One plan's search (Algorithm 1): every sample of the grid (base offset x catch time) through
/// the analytic IK, the base offsets in order of distance, each sample pruned by the incumbent's
/// cost; then, when asked, catch times between the slices and a polish of the winner's time.
struct DiscreteSearchPlanner::Search {
  Search(DiscreteSearchPlanner& planner, const CatchProblem& p, PlanResult& r)
      : ds(planner), problem(p), result(r), visitor(planner.model_, p) {}

  DiscreteSearchPlanner& ds;
  const CatchProblem& problem;
  PlanResult& result;
  BoundedVisitor visitor;
  const CatchMatching* matching = nullptr;
  double horizon = 0.0, q6_cost = 0.0, r_sq = 0.0;
  long nt = 0;           ///< slices in the horizon
  std::size_t used = 0;  ///< slices the grid visits

  /// The slices of the horizon, in time order; without refinement or solve_t, the usable ones only.
  void build_slices() {
    horizon = catch_horizon(problem, ds.params_.t_cap);
    nt = std::isfinite(horizon) && horizon > 0.0
             ? std::min<long>(steps_within(horizon, ds.params_.dt), static_cast<long>(ds.slices_.size()))
             : 0;
    result.stats.grid_samples = static_cast<int>(ds.offsets_.size() * static_cast<std::size_t>(nt));
    const bool keep_all = ds.params_.refine_t > 0 || ds.params_.solve_t > 0;
    for (long k = 1; k <= nt; ++k)
      if (ds.build_slice(ds.slices_[used], static_cast<double>(k) * ds.params_.dt, problem) || keep_all) ++used;
    if (ds.params_.refine_t > 0) std::fill(ds.between_built_.begin(), ds.between_built_.end(), 0);
  }

  /// The incumbent's visitor: the start configuration's sines and cosines, q6 fixed (Algorithm 1's
  /// 5-D catch spec leaves it free; the paper holds it at q6_fixed).
  void start_visitor() {
    const JointVector& q0 = problem.q0;
    const double d6 = ds.params_.q6 - q0[5];
    q6_cost = problem.weights.arm * d6 * d6;
    r_sq = ds.model_.catch_space.radius * ds.model_.catch_space.radius;
    visitor.candidate = q0;
    for (int i = 0; i < kArmDof; ++i) {
      ds.cos_q0_[i] = std::cos(q0[i]);
      ds.sin_q0_[i] = std::sin(q0[i]);
    }
    visitor.cos_q0 = &ds.cos_q0_;
    visitor.sin_q0 = &ds.sin_q0_;
    visitor.candidate[5] = ds.params_.q6;
    visitor.arm.sin[5] = std::sin(ds.params_.q6);
    visitor.arm.cos[5] = std::cos(ds.params_.q6);
    matching = ds.params_.matching.on() ? &ds.params_.matching : nullptr;
    visitor.matching = matching;
  }

  /// One sample (Algorithm 1, lines 4-9): the base's reach by then and Eqn 7 before the IK (the
  /// catch point must be the ball's position, so that is tested directly), then the IK's branches.
  /// 0 when the ball is outside this base's catch, 1 inside, 2 when a branch passed every bound.
  int sample(BoundedVisitor& v, const TimeSlice& s, const BaseSample& base) {
    const RobotModel& model = ds.model_;
    if (!s.usable || !joint_end_feasible(s.reach[kBaseX], model.limits(kBaseX), base.x) ||
        !joint_end_feasible(s.reach[kBaseY], model.limits(kBaseY), base.y))
      return 0;
    const Eigen::Vector3d p_D0 = s.c_D0 - base.d_D0;
    if (p_D0.x() * p_D0.x() + p_D0.y() * p_D0.y() > r_sq || p_D0.z() < 0.0 ||
        p_D0.z() > model.catch_space.height)
      return 0;
    if (v.matching != nullptr) {
      const double least = (1.0 - v.matching->share) * s.speed;
      if (v.matching->bound && least > problem.impact_speed_max * (1.0 + 1e-12)) return 1;
      v.impact_floor = v.matching->weight * least * least * (1.0 - 1e-9);
    }
    ++result.stats.evaluated_samples;
    v.reach = &s.reach;
    v.window = &s.window;
    v.t = s.t;
    v.sample_feasible = false;
    if (v.matching != nullptr) {
      ElbowWindowedVisitor windowed{v};
      detail::enumerate_ik(ds.geometry_, p_D0, s.n_D0, ds.params_.q6, windowed);
    } else {
      detail::enumerate_ik(ds.geometry_, p_D0, s.n_D0, ds.params_.q6, v);
    }
    if (!v.sample_feasible) return 1;
    ++result.stats.feasible_samples;
    return 2;
  }

  /// How feasible a catch at slice s is from this base (solve_t's objective), cut at floor.
  double margin(const TimeSlice& s, const BaseSample& base, double base_cost, double floor) const {
    return ds.catch_margin(s, problem, base, floor, visitor.best * (1.0 + kPruneSlack) - (base_cost - q6_cost));
  }

  /// refine_t: the catch times between slices k - 1 and k, where the ball enters or leaves this
  /// base's catch; built the first time any base needs them in this plan.
  void refine_between(long k, const BaseSample& base) {
    const int refine = ds.params_.refine_t;
    const std::size_t gap = static_cast<std::size_t>(k - 2);
    TimeSlice* between = &ds.between_[gap * static_cast<std::size_t>(refine)];
    if (!ds.between_built_[gap]) {
      const double step = ds.params_.dt / static_cast<double>(refine + 1);
      for (int j = 1; j <= refine; ++j)
        ds.build_slice(between[j - 1], static_cast<double>(k - 1) * ds.params_.dt + static_cast<double>(j) * step,
                       problem);
      ds.between_built_[gap] = 1;
    }
    for (int j = 0; j < refine; ++j) sample(visitor, between[j], base);
  }

  /// solve_t: a golden-section search in (a, b) for the most feasible catch time; it ends at the
  /// first time whose sample passes every bound (a feasible margin can still lose on cost). Each
  /// new probe is only compared with the one kept, so the kept one's margin is its floor.
  void solve_between(double a, double b, const BaseSample& base, double base_cost) {
    golden_section(
        a, b, ds.params_.solve_t,
        [&](double t, int slot, double kept, double& f) {
          TimeSlice& s = ds.probes_[static_cast<std::size_t>(slot)];
          ds.build_slice(s, t, problem);
          f = margin(s, base, base_cost, kept);
          return f >= 0.0 && sample(visitor, s, base) == 2;
        },
        [](double f1, double f2, double) { return f1 >= f2; });
  }

  /// One base offset's slices in time order, with refine_t's and solve_t's catch times between
  /// them where the ball enters or leaves this base's catch.
  void walk_in_time(const BaseSample& base, double base_cost) {
    int was = 0;
    double margin_was = 0.0;
    bool margin_was_known = false;
    for (long k = 1; k <= nt; ++k) {
      const TimeSlice& slice = ds.slices_[static_cast<std::size_t>(k - 1)];
      const int now = sample(visitor, slice, base);
      bool margin_now_known = false;
      double margin_now = 0.0;
      if (k > 1 && ds.params_.refine_t > 0 && (now > 0) != (was > 0)) refine_between(k, base);
      if (k > 1 && ds.params_.solve_t > 0 && (now > 0 || was > 0) && now < 2 && was < 2) {
        if (!margin_was_known)
          margin_was = margin(ds.slices_[static_cast<std::size_t>(k - 2)], base, base_cost, -kSolveWithin);
        margin_now = margin(slice, base, base_cost, -kSolveWithin);
        margin_now_known = true;
        if (std::max(margin_was, margin_now) > -kSolveWithin)
          solve_between(static_cast<double>(k - 1) * ds.params_.dt, static_cast<double>(k) * ds.params_.dt, base,
                        base_cost);
      }
      was = now;
      margin_was = margin_now;
      margin_was_known = margin_now_known;
    }
  }

  /// The grid (Algorithm 1, lines 2-3): base offsets nearest first, each over every slice. Offsets
  /// come sorted by distance: once the base's fixed cost alone is worse, every later one is too.
  void grid() {
    const JointVector& q0 = problem.q0;
    for (const BaseOffset& off : ds.offsets_) {
      const double base_cost = problem.weights.base * off.dist_sq + q6_cost;
      if (base_cost > visitor.best * (1.0 + kPruneSlack)) break;
      const double x_b = q0[kBaseX] + off.dx;
      const double y_b = q0[kBaseY] + off.dy;
      const BaseSample base{x_b, y_b, ds.R_D0W_ * Eigen::Vector3d(x_b, y_b, 0.0)};
      visitor.candidate[kBaseX] = x_b;
      visitor.candidate[kBaseY] = y_b;
      visitor.bound = base_cost;
      if (ds.params_.refine_t == 0 && ds.params_.solve_t == 0) {
        for (std::size_t k = 0; k < used; ++k) sample(visitor, ds.slices_[k], base);
        continue;
      }
      walk_in_time(base, base_cost);
    }
    result.stats.ik_solutions = visitor.ik_solutions;
  }

  /// The incumbent as the plan, when there is one.
  void take_best() {
    const BoundedVisitor& v = visitor;
    if (!std::isfinite(v.best)) return;
    result.status = PlanStatus::Success;
    result.q_f = v.q_best;
    result.t_f = v.t_best;
    result.cost = v.best;
    result.matched = matching != nullptr;
    result.match = v.match_best;
  }

  /// solve_t's cost polish, past the paper: the winner's catch time moved within dt either side, at
  /// its base, by as many golden-section steps, to the cheapest feasible branch there.
  void polish_time() {
    const JointVector& q0 = problem.q0;
    const double x_b = visitor.q_best[kBaseX], y_b = visitor.q_best[kBaseY];
    const BaseSample base{x_b, y_b, ds.R_D0W_ * Eigen::Vector3d(x_b, y_b, 0.0)};
    BoundedVisitor probe(ds.model_, problem);
    probe.matching = matching;
    probe.candidate = visitor.q_best;
    probe.arm = visitor.arm;
    probe.cos_q0 = &ds.cos_q0_;
    probe.sin_q0 = &ds.sin_q0_;
    const double ox = x_b - q0[kBaseX], oy = y_b - q0[kBaseY];
    probe.bound = problem.weights.base * (ox * ox + oy * oy) + q6_cost;
    const auto cost_at = [&](double t) {
      ds.build_slice(ds.probes_[0], t, problem);
      probe.best = kInf;
      sample(probe, ds.probes_[0], base);
      if (probe.best < visitor.best) {
        visitor.best = probe.best;
        visitor.q_best = probe.q_best;
        visitor.t_best = t;
        visitor.match_best = probe.match_best;
      }
      return probe.best;
    };
    const double a = std::max(visitor.t_best - ds.params_.dt, 0.5 * visitor.t_best);
    const double b = std::min(visitor.t_best + ds.params_.dt, horizon);
    golden_section(
        a, b, ds.params_.solve_t,
        [&](double t, int, double, double& f) {
          f = cost_at(t);
          return false;
        },
        // The side with the cheaper probe; when neither is feasible, the side that holds the winner.
        [&](double f1, double f2, double x2) { return f1 < f2 || (f1 == f2 && visitor.t_best <= x2); });
    result.stats.ik_solutions += probe.ik_solutions;
  }
};

long DiscreteSearchPlanner::cells_x() const { return steps_within(window_x_, params_.dx); }
long DiscreteSearchPlanner::cells_y() const { return steps_within(window_y_, params_.dy); }

PlanResult DiscreteSearchPlanner::plan_at_cell(const CatchProblem& problem, long ix, long iy, long k) {
  const auto start = std::chrono::steady_clock::now();
  validate_problem(problem);
  PlanResult result;
  result.status = PlanStatus::NoSolution;
  result.softness = params_.matching.softness;
  Search search(*this, problem, result);
  search.start_visitor();
  const double horizon = catch_horizon(problem, params_.t_cap);
  const long nt = std::isfinite(horizon) && horizon > 0.0 ? std::min(steps_within(horizon, params_.dt), slices()) : 0;
  if (std::abs(ix) <= cells_x() && std::abs(iy) <= cells_y() && k >= 1 && k <= nt) {
    // As the grid builds them: the offset, its squared distance, the slice's time.
    const double ox = static_cast<double>(ix) * params_.dx, oy = static_cast<double>(iy) * params_.dy;
    const double x_b = problem.q0[kBaseX] + ox, y_b = problem.q0[kBaseY] + oy;
    BoundedVisitor& v = search.visitor;
    v.candidate[kBaseX] = x_b;
    v.candidate[kBaseY] = y_b;
    v.bound = problem.weights.base * (ox * ox + oy * oy) + search.q6_cost;
    TimeSlice& slice = probes_[0];
    build_slice(slice, static_cast<double>(k) * params_.dt, problem);
    search.sample(v, slice, {x_b, y_b, R_D0W_ * Eigen::Vector3d(x_b, y_b, 0.0)});
    search.take_best();
  }
  result.stats.compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PlanResult DiscreteSearchPlanner::solve(const CatchProblem& problem) {
  PlanResult result;
  result.status = PlanStatus::NoSolution;
  Search search(*this, problem, result);
  search.build_slices();
  search.start_visitor();
  search.grid();
  if (params_.solve_t > 0 && std::isfinite(search.visitor.best)) search.polish_time();
  result.softness = params_.matching.softness;
  search.take_best();
  return result;
}

}  // namespace catchsim
