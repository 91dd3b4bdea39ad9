#include "catchsim/throws/bench_planners.hpp"
#include "catchsim/planners/discrete_search.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/ik.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace catchsim {
namespace {

using testing::robot;
using ::testing::HasSubstr;

CatchProblem table1_problem(std::uint64_t seed, std::uint64_t index) {
  return testing::start_problem(testing::table1_throw(seed, index));
}


// ---- One conformance suite for every planner (same cases, success counts) ----

class PlannerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Planner> planner = make_planner(GetParam(), robot());
};

TEST_P(PlannerConformance, CatchesTable1ThrowsAndEverySuccessVerifies) {
  const int n = testing::scaled(300);
  int successes = 0;
  for (int i = 0; i < n; ++i) {
    const CatchProblem p = table1_problem(testing::test_seed(), static_cast<std::uint64_t>(i));
    const PlanResult r = planner->plan(p);
    if (r.status != PlanStatus::Success) continue;
    ++successes;
    const CatchVerification v =
        verify_catch(robot(), p, r.q_f, r.t_f, 1e-3, kPi / 180.0, r.matched ? &r.match.qd_f : nullptr);
    EXPECT_TRUE(v.ok) << planner->name() << " throw " << i << ": " << v.failure;
    EXPECT_NEAR(r.cost, catch_cost(p, r.q_f) + (r.matched ? r.match.cost : 0.0), 1e-12 * (1 + r.cost));
    EXPECT_TRUE(check_feasibility(robot(), p, r.q_f, r.t_f).ok());
  }
  // A matched catch is a narrower problem (the cup must arrive moving, or at rest, within Table II
  // from rest): measured on these throws, DS 92 %, DS+SQP 91 %, SQP (its share picked afterwards) 64 %.
  const bool matched = GetParam().find("match=") != std::string::npos;
  const bool sqp_only = GetParam().rfind("sqp", 0) == 0;
  EXPECT_GE(successes, n * (matched ? (sqp_only ? 55 : 85) : 97) / 100) << planner->name();
}

TEST_P(PlannerConformance, BallOutOfReachIsNotCaught) {
  CatchProblem p;
  p.q0 = robot().q_start;
  // Lands 6 m away from the robot, never within reach.
  p.ball = BallParabola::ballistic({6, -6, 1.5}, {1, -1, 2});
  const PlanResult r = planner->plan(p);
  EXPECT_NE(r.status, PlanStatus::Success);
}

TEST_P(PlannerConformance, BallBelowTheFloorHasNoPlan) {
  CatchProblem p;
  p.q0 = robot().q_start;
  p.ball = BallParabola::ballistic({0.5, 0.5, -0.1}, {0, 0, -1});
  EXPECT_NE(planner->plan(p).status, PlanStatus::Success);
}

TEST_P(PlannerConformance, IsDeterministic) {
  const CatchProblem p = table1_problem(7, 3);
  const PlanResult a = planner->plan(p);
  const PlanResult b = make_planner(GetParam(), robot())->plan(p);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.t_f, b.t_f);
  EXPECT_EQ(a.cost, b.cost);
  for (int i = 0; i < kDof; ++i) EXPECT_EQ(a.q_f[i], b.q_f[i]);
}

TEST_P(PlannerConformance, NanBallStateIsAnInputError) {
  CatchProblem p = table1_problem(1, 0);
  p.ball.a2.x() = std::nan("");
  try {
    planner->plan(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ball.a2[0]"));
    EXPECT_THAT(e.what(), HasSubstr("nan"));
  }
}

TEST_P(PlannerConformance, FittedParabolaWithHorizontalDrift) {
  // A fitted parabola (Eqn 2) can have horizontal a0, e.g. from drag; the normal must still be
  // -b_v(t_f), not the drag-free direction. Built so that the start catch point is hit at 0.5 s.
  const RobotModel& m = robot();
  const EndEffector ee = forward_kinematics(m, m.q_start);
  CatchProblem p;
  p.q0 = m.q_start;
  p.ball.a0 = Eigen::Vector3d(0.4, 0.4, -0.5 * kGravity);
  const double t = 0.5;
  const Eigen::Vector3d v_t = -4.5 * ee.n_W;
  p.ball.a1 = v_t - 2.0 * p.ball.a0 * t;
  p.ball.a2 = ee.p_WE - (p.ball.a0 * t + p.ball.a1) * t;
  const PlanResult r = planner->plan(p);
  ASSERT_EQ(r.status, PlanStatus::Success) << planner->name();
  const CatchVerification v = verify_catch(m, p, r.q_f, r.t_f);
  EXPECT_TRUE(v.ok) << v.failure;
  // The drift turns -b_v by ~7 deg from the drag-free direction, so the 1 deg cone still tells.
  EXPECT_LE(v.normal_error, 0.99 * kPi / 180.0 * (1 + 1e-9));
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerConformance,
                         ::testing::Values("ds", "ds:range=auto", "ds:refine_t=4", "ds:solve_t=8", "sqp",
                                           "sqp:approach=equalities", "ds+sqp", "ds:match=0.5",
                                           "ds:match=0.5,solve_t=8,soft=1", "sqp:match=0.5", "ds+sqp:match=0.5"),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string name;
                           for (char c : p.param) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return name;
                         });

// ---- DS against an exhaustive search over the same grid ----

struct Exhaustive {
  bool found = false;
  double cost = std::numeric_limits<double>::infinity();
  JointVector q_f;
  double t_f = 0.0;
};

/// Algorithm 1 verbatim: every grid sample, the public IK, the shared feasibility and cost; with
/// matching on, every share of the grid too (match_catch's is the best share for a configuration).
Exhaustive exhaustive_search(const CatchProblem& p, const DiscreteSearchParams& g) {
  const RobotModel& m = robot();
  Exhaustive best;
  const long nx = static_cast<long>(std::floor(g.range_x / g.dx + 1e-9));
  const long ny = static_cast<long>(std::floor(g.range_y / g.dy + 1e-9));
  const long nt = static_cast<long>(std::floor(catch_horizon(p, g.t_cap) / g.dt + 1e-9));
  for (long ix = -nx; ix <= nx; ++ix)
    for (long iy = -ny; iy <= ny; ++iy)
      for (long k = 1; k <= nt; ++k) {
        const double x = p.q0[kBaseX] + static_cast<double>(ix) * g.dx;
        const double y = p.q0[kBaseY] + static_cast<double>(iy) * g.dy;
        const double t = static_cast<double>(k) * g.dt;
        const IkSolutions s = solve_ik(m, {p.ball.position(t), -p.ball.velocity(t), x, y}, g.q6);
        for (int b = 0; b < s.count; ++b) {
          JointVector q;
          q.head<kArmDof>() = s.q[static_cast<std::size_t>(b)];
          q[kBaseX] = x;
          q[kBaseY] = y;
          if (!check_feasibility(m, p, q, t).ok()) continue;
          double c = catch_cost(p, q);
          if (g.matching.on()) {
            const MatchedCatch match = match_catch(m, p, q, t, g.matching);
            if (!match.ok) continue;
            c += match.cost;
          }
          if (c < best.cost) best = {true, c, q, t};
        }
      }
  return best;
}

void expect_same_optimum(const DiscreteSearchParams& params, int throws, std::uint64_t seed) {
  DiscreteSearchPlanner ds(robot(), params);
  int solved = 0;
  for (int i = 0; i < throws; ++i) {
    const CatchProblem p = table1_problem(seed, static_cast<std::uint64_t>(i));
    const PlanResult r = ds.plan(p);
    const Exhaustive e = exhaustive_search(p, params);
    ASSERT_EQ(r.status == PlanStatus::Success, e.found) << "throw " << i;
    if (!e.found) continue;
    ++solved;
    EXPECT_NEAR(r.cost, e.cost, 1e-12 * (1 + e.cost)) << "throw " << i;
    EXPECT_EQ(r.t_f, e.t_f) << "throw " << i;
    EXPECT_LT((r.q_f - e.q_f).norm(), 1e-9) << "throw " << i;
  }
  EXPECT_GT(solved, throws / 2);
}

TEST(DiscreteSearch, SameOptimumAsExhaustiveOnATinyGrid) {
  DiscreteSearchParams g;
  g.dx = g.dy = 0.1;
  g.dt = 0.1;
  g.range_x = g.range_y = 0.2;
  g.q6 = robot().q6_fixed;
  expect_same_optimum(g, testing::scaled(200), testing::test_seed());
}

TEST(DiscreteSearch, MatchedSameOptimumAsExhaustiveOverTheGridAndTheShares) {
  // The extended problem: the cup's velocity at the catch joins the grid as its share of the
  // ball's, and the impact's cost the cost. A low weight lets Eqn 9 and the impact trade.
  for (const double weight : {1.0, 0.01}) {
    DiscreteSearchParams g;
    g.dx = g.dy = 0.1;
    g.dt = 0.05;
    g.range_x = g.range_y = 0.3;
    g.q6 = robot().q6_fixed;
    g.matching.share = 0.6;
    g.matching.steps = 6;
    g.matching.weight = weight;
    expect_same_optimum(g, testing::scaled(60), testing::test_seed() + 9);
  }
}

TEST(DiscreteSearch, MatchedWithTheRetentionBoundSameOptimumAsExhaustive) {
  DiscreteSearchParams g;
  g.q6 = robot().q6_fixed;
  g.matching.share = 0.5;
  g.matching.bound = true;
  DiscreteSearchPlanner ds(robot(), g);
  int bounded = 0;
  for (int i = 0; i < testing::scaled(40); ++i) {
    CatchProblem p = table1_problem(testing::test_seed() + 10, static_cast<std::uint64_t>(i));
    p.impact_speed_max = 5.0;
    const PlanResult r = ds.plan(p);
    const Exhaustive e = exhaustive_search(p, g);
    ASSERT_EQ(r.status == PlanStatus::Success, e.found) << "throw " << i;
    if (!e.found) {
      ++bounded;
      continue;
    }
    EXPECT_NEAR(r.cost, e.cost, 1e-12 * (1 + e.cost)) << "throw " << i;
    EXPECT_LE(r.match.impact_speed, 5.0);
  }
  EXPECT_GT(bounded, 0) << "the bound never bit: the test shows nothing";
}

// A catch-point policy answers with a cell of DS's grid: DS's own cell must give DS's plan exactly,
// and the cheapest cell over the grid must be DS's optimum.
TEST(DiscreteSearch, ItsOwnCellAloneIsItsPlanBitForBitAndTheCheapestCell) {
  for (const bool matched : {false, true}) {
    DiscreteSearchParams g = DiscreteSearchParams::defaults(robot());
    if (matched) {
      g.matching.share = 0.6;
      g.matching.steps = 6;
    }
    DiscreteSearchPlanner ds(robot(), g);
    int solved = 0;
    for (int i = 0; i < testing::scaled(12); ++i) {
      const CatchProblem p = table1_problem(testing::test_seed() + 11, static_cast<std::uint64_t>(i));
      const PlanResult r = ds.plan(p);
      double cheapest = std::numeric_limits<double>::infinity();
      for (long ix = -ds.cells_x(); ix <= ds.cells_x(); ++ix)
        for (long iy = -ds.cells_y(); iy <= ds.cells_y(); ++iy)
          for (long k = 1; k <= ds.slices(); ++k) {
            const PlanResult a = ds.plan_at_cell(p, ix, iy, k);
            if (a.status == PlanStatus::Success) cheapest = std::min(cheapest, a.cost);
          }
      ASSERT_EQ(r.status == PlanStatus::Success, std::isfinite(cheapest)) << "throw " << i;
      if (r.status != PlanStatus::Success) continue;
      ++solved;
      EXPECT_EQ(cheapest, r.cost) << "throw " << i;
      const long ix = std::lround((r.q_f[kBaseX] - p.q0[kBaseX]) / g.dx);
      const long iy = std::lround((r.q_f[kBaseY] - p.q0[kBaseY]) / g.dy);
      const long k = std::lround(r.t_f / g.dt);
      const PlanResult a = ds.plan_at_cell(p, ix, iy, k);
      ASSERT_EQ(a.status, PlanStatus::Success) << "throw " << i;
      EXPECT_TRUE((a.q_f.array() == r.q_f.array()).all()) << "throw " << i;
      EXPECT_EQ(a.t_f, r.t_f);
      EXPECT_EQ(a.cost, r.cost);
      EXPECT_EQ(a.matched, matched);
      EXPECT_EQ(a.match.share, r.match.share);
      EXPECT_TRUE((a.match.qd_f.array() == r.match.qd_f.array()).all());
      EXPECT_EQ(ds.plan_at_cell(p, ds.cells_x() + 1, iy, k).status, PlanStatus::NoSolution);
      EXPECT_EQ(ds.plan_at_cell(p, ix, iy, 0).status, PlanStatus::NoSolution);
      EXPECT_EQ(ds.plan_at_cell(p, ix, iy, ds.slices() + 1).status, PlanStatus::NoSolution);
    }
    EXPECT_GT(solved, testing::scaled(12) / 2) << (matched ? "matched" : "unmatched");
  }
}

TEST(Matching, JointVelocitiesMoveTheCupAlongTheBallWithoutTurningIt) {
  const RobotModel& m = robot();
  for (int i = 0; i < 50; ++i) {
    const CatchProblem p = table1_problem(testing::test_seed() + 11, static_cast<std::uint64_t>(i));
    const PlanResult r = make_planner("ds", m)->plan(p);
    if (r.status != PlanStatus::Success) continue;
    const Eigen::Vector3d v = 0.3 * p.ball.velocity(r.t_f);
    const JointVector qd = cup_velocity_to_joints(m, r.q_f, v);
    EndEffectorJacobian J;
    forward_kinematics(m, r.q_f, &J);
    EXPECT_LT((J.J_p * qd - v).norm(), 1e-6 * v.norm()) << "throw " << i;
    EXPECT_LT((J.J_n * qd).norm(), 1e-6) << "throw " << i;
    // The cheapest such velocity in each joint's share of its limit: no null-space motion added.
    JointVector scaled;
    for (int j = 0; j < kDof; ++j) scaled[j] = qd[j] / m.limits(j).qd_max;
    Eigen::Matrix<double, 6, kDof> A;
    A << J.J_p, J.J_n;
    for (int j = 0; j < kDof; ++j) A.col(j) *= m.limits(j).qd_max;
    const Eigen::Matrix<double, kDof, kDof> null = Eigen::Matrix<double, kDof, kDof>::Identity() -
                                                   A.completeOrthogonalDecomposition().pseudoInverse() * A;
    EXPECT_LT((null * scaled).norm(), 1e-6) << "throw " << i;
  }
}

TEST(Matching, AMatchCutAtACostTriesNoShareThatCostsMore) {
  // DS passes the most a branch's impact may cost and still win: the shares past it are not tried.
  CatchMatching matching;
  matching.share = 1.0;
  matching.steps = 10;
  int cut = 0;
  for (int i = 0; i < 20; ++i) {
    const CatchProblem p = table1_problem(testing::test_seed() + 17, static_cast<std::uint64_t>(i));
    const PlanResult r = make_planner("ds:match=1,match_steps=10", robot())->plan(p);
    if (r.status != PlanStatus::Success) continue;
    EndEffectorJacobian J;
    const EndEffector ee = forward_kinematics(robot(), r.q_f, &J);
    const MatchedCatch full = match_catch(robot(), p, r.q_f, r.t_f, matching);
    ASSERT_TRUE(full.ok) << "throw " << i;
    const MatchedCatch at = match_catch(robot(), p, r.q_f, r.t_f, matching, ee, J, full.cost);
    EXPECT_TRUE(at.ok && !at.beaten) << "throw " << i;
    EXPECT_EQ(at.share, full.share) << "throw " << i;
    EXPECT_EQ(at.qd_f, full.qd_f) << "throw " << i;
    const MatchedCatch below = match_catch(robot(), p, r.q_f, r.t_f, matching, ee, J, std::nextafter(full.cost, 0.0));
    EXPECT_FALSE(below.ok) << "throw " << i;
    EXPECT_TRUE(below.beaten) << "throw " << i;
    ++cut;
  }
  EXPECT_GT(cut, 10);
}

TEST(Matching, AShareWhoseStopPassesAPositionLimitIsRefused) {
  // A cup that arrives moving must stop after the catch: each matched catch is moved next to a
  // limit in the direction of its fastest joint, so that the stop from the chosen share passes it.
  CatchMatching matching;
  matching.share = 1.0;
  matching.steps = 10;
  int tried = 0;
  for (int i = 0; i < 40; ++i) {
    const CatchProblem p = table1_problem(testing::test_seed() + 13, static_cast<std::uint64_t>(i));
    const PlanResult r = make_planner("ds:match=1,match_steps=10", robot())->plan(p);
    if (r.status != PlanStatus::Success || !(r.match.share > 0.0)) continue;
    int j = 0;
    for (int k = 0; k < kDof; ++k)
      if (std::abs(r.match.qd_f[k]) / robot().limits(k).qd_max > std::abs(r.match.qd_f[j]) / robot().limits(j).qd_max) j = k;
    const StopRamp stop = plan_stop(r.q_f[j], r.match.qd_f[j], robot().limits(j));
    const double travel = stop.final_position() - r.q_f[j];
    ASSERT_NE(travel, 0.0);
    RobotModel tight = robot();
    JointLimits& lim = tight.joints[static_cast<std::size_t>(j)].limits;
    (travel > 0 ? lim.q_max : lim.q_min) = r.q_f[j] + 0.5 * travel;
    const MatchedCatch before = match_catch(robot(), p, r.q_f, r.t_f, matching);
    const MatchedCatch after = match_catch(tight, p, r.q_f, r.t_f, matching);
    EXPECT_TRUE(before.ok);
    EXPECT_EQ(before.share, r.match.share) << "throw " << i;
    EXPECT_LT(after.share, before.share) << "throw " << i;
    if (after.ok) {
      EXPECT_TRUE(stops_within_limits(tight, plan_stops(tight, r.q_f, after.qd_f, 0.0))) << "throw " << i;
    }
    // Soft hands stop later and farther: their stop is the one checked.
    CatchMatching soft = matching;
    soft.softness = 0.5;
    const MatchedCatch gentle = match_catch(robot(), p, r.q_f, r.t_f, soft);
    if (gentle.ok) {
      EXPECT_TRUE(stops_within_limits(robot(), plan_stops(robot(), r.q_f, gentle.qd_f, 0.5)));
    }
    ++tried;
  }
  EXPECT_GT(tried, 10);
}

TEST(Matching, OffIsThePapersPlannerBitForBit) {
  // match=0 with every other matching key set: the same plans as the plain spec.
  for (const char* spec : {"ds", "sqp", "ds+sqp"}) {
    auto plain = make_planner(spec, robot());
    auto off = make_planner(std::string(spec) + ":match=0,match_steps=7,impact_weight=3,impact_bound=true", robot());
    for (int i = 0; i < 30; ++i) {
      const CatchProblem p = table1_problem(testing::test_seed() + 12, static_cast<std::uint64_t>(i));
      const PlanResult a = plain->plan(p), b = off->plan(p);
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.cost, b.cost);
      EXPECT_EQ(a.t_f, b.t_f);
      EXPECT_FALSE(b.matched);
      for (int j = 0; j < kDof; ++j) EXPECT_EQ(a.q_f[j], b.q_f[j]);
    }
  }
}

TEST(Matching, BadSpecValuesAreRefusedByName) {
  const std::pair<const char*, const char*> cases[] = {
      {"ds:match=1.5", "match"},         {"ds:match=-0.1", "match"},   {"sqp:match_steps=0", "match_steps"},
      {"ds+sqp:match_steps=21", "match_steps"}, {"ds:impact_weight=-1", "impact_weight"},
      {"ds:soft=2", "soft"},             {"sqp:impact_bound=maybe", "impact_bound"}, {"ds:match=nan", "match"}};
  for (const auto& [spec, key] : cases) {
    try {
      make_planner(spec, robot());
      ADD_FAILURE() << spec << " was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(key)) << spec;
    }
  }
}

TEST(DiscreteSearch, SameOptimumAsExhaustiveOnThePapersGrid) {
  DiscreteSearchParams g;
  g.q6 = robot().q6_fixed;
  expect_same_optimum(g, testing::scaled(60), testing::test_seed() + 1);
}

/// A 0.1 m grid sized by reach, with the exhaustive search's window set to what auto_range covers.
DiscreteSearchParams auto_range_grid() {
  DiscreteSearchParams g;
  g.q6 = robot().q6_fixed;
  g.dx = g.dy = 0.1;
  g.auto_range = true;
  g.range_x = robot().limits(kBaseX).qd_max * g.t_cap;
  g.range_y = robot().limits(kBaseY).qd_max * g.t_cap;
  return g;
}

TEST(DiscreteSearch, AutoRangeSameOptimumAsExhaustiveOverTheReachableGrid) {
  // The exhaustive search walks the whole window and lets check_feasibility's reach test drop
  // what the base cannot reach by t_f; DS cuts it per time slice. They must agree.
  expect_same_optimum(auto_range_grid(), testing::scaled(60), testing::test_seed() + 2);
}

TEST(DiscreteSearch, AutoRangeFromAMovingBase) {
  // From a base already moving, the reachable window is off-centre: the exhaustive search over
  // the whole window must still agree with DS.
  const DiscreteSearchParams g = auto_range_grid();
  DiscreteSearchPlanner ds(robot(), g);
  int solved = 0;
  const int n = testing::scaled(40);
  for (int i = 0; i < n; ++i) {
    CatchProblem p = table1_problem(testing::test_seed() + 3, static_cast<std::uint64_t>(i));
    p.qd0[kBaseX] = 0.6;
    p.qd0[kBaseY] = -0.4;
    const PlanResult r = ds.plan(p);
    const Exhaustive e = exhaustive_search(p, g);
    ASSERT_EQ(r.status == PlanStatus::Success, e.found) << "throw " << i;
    if (!e.found) continue;
    ++solved;
    EXPECT_NEAR(r.cost, e.cost, 1e-12 * (1 + e.cost)) << "throw " << i;
  }
  EXPECT_GT(solved, n / 3);
}

TEST(DiscreteSearch, RefinedTimesAddCatchesAndLieOnTheFinerGrid) {
  // refine_t = 4 adds samples on the 0.01 s grid only where the ball enters or leaves a base's
  // catch: it keeps every grid catch at no more cost, and can never beat DS at dt = 0.01.
  auto coarse = make_planner("ds", robot());
  auto refined = make_planner("ds:refine_t=4", robot());
  auto fine = make_planner("ds(0.05,0.05,0.01)", robot());
  int gained = 0;
  const int n = testing::scaled(300);
  for (int i = 0; i < n; ++i) {
    const CatchProblem p = testing::hard_planning_problem(static_cast<std::uint64_t>(i));
    const PlanResult c = coarse->plan(p), r = refined->plan(p), f = fine->plan(p);
    if (c.status == PlanStatus::Success) {
      ASSERT_EQ(r.status, PlanStatus::Success) << "throw " << i;
      EXPECT_LE(r.cost, c.cost) << "throw " << i;
    }
    if (r.status != PlanStatus::Success) continue;
    gained += c.status != PlanStatus::Success;
    EXPECT_TRUE(verify_catch(robot(), p, r.q_f, r.t_f).ok) << "throw " << i;
    ASSERT_EQ(f.status, PlanStatus::Success) << "throw " << i;
    EXPECT_GE(r.cost, f.cost * (1.0 - 1e-9)) << "throw " << i;
  }
  EXPECT_GT(gained, 0);
}

TEST(DiscreteSearch, TimesSolvedBetweenSlicesAddCatchesOffTheGrid) {
  // solve_t keeps every grid catch at no more cost, and its step on the cost makes most of them
  // cheaper; what it adds are catches at times between the slices, and on these throws it catches
  // at least what DS at dt = 0.01 catches.
  auto coarse = make_planner("ds", robot());
  auto solved = make_planner("ds:solve_t=8", robot());
  auto fine = make_planner("ds(0.05,0.05,0.01)", robot());
  int gained = 0, off_grid = 0, by_solved = 0, by_fine = 0, both = 0, cheaper = 0;
  const int n = testing::scaled(600);
  for (int i = 0; i < n; ++i) {
    const CatchProblem p = testing::hard_planning_problem(static_cast<std::uint64_t>(i));
    const PlanResult c = coarse->plan(p), s = solved->plan(p), f = fine->plan(p);
    by_fine += f.status == PlanStatus::Success;
    if (c.status == PlanStatus::Success) {
      ASSERT_EQ(s.status, PlanStatus::Success) << "throw " << i;
      EXPECT_LE(s.cost, c.cost) << "throw " << i;
      ++both;
      cheaper += s.cost < c.cost * (1.0 - 1e-9);
    }
    if (s.status != PlanStatus::Success) continue;
    ++by_solved;
    EXPECT_TRUE(verify_catch(robot(), p, s.q_f, s.t_f).ok) << "throw " << i;
    if (c.status == PlanStatus::Success) continue;
    ++gained;
    // Not on the 0.01 s grid either: the time was solved for, not sampled.
    const double hundredths = s.t_f / 0.01;
    off_grid += std::abs(hundredths - std::round(hundredths)) > 1e-6;
  }
  std::printf("hard_planning, %d throws: DS %d more with solve_t=8 (%d off the 0.01 s grid), cheaper on %d of the %d "
              "both catch; solve_t=8 %d, dt=0.01 %d\n",
              n, gained, off_grid, cheaper, both, by_solved, by_fine);
  EXPECT_GT(gained, 0);
  EXPECT_EQ(off_grid, gained);
  EXPECT_GT(cheaper, both / 2);
  EXPECT_GE(by_solved, by_fine);
}

TEST(DiscreteSearch, GridMatchesThePaper) {
  // [-0.35, 0.35]^2 at 0.05 is 15 x 15 offsets; t_f in (0, 1] at 0.05 is 20 times.
  DiscreteSearchPlanner ds(robot(), DiscreteSearchParams{});
  CatchProblem p = table1_problem(1, 0);
  p.ball = BallParabola::ballistic({0.5, 0.5, 20.0}, {0, 0, 0});  // high enough for a 1 s horizon
  EXPECT_EQ(ds.plan(p).stats.grid_samples, 15 * 15 * 20);
  EXPECT_EQ(ds.name(), "DS(0.05,0.05,0.05)");
}

// ---- Bad input: every message names the value ----

void expect_input_error(const std::string& spec, const std::string& fragment) {
  try {
    make_planner(spec, robot());
    ADD_FAILURE() << "expected InputError for '" << spec << "'";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(fragment)) << "spec '" << spec << "'";
  }
}

TEST(PlannerSpec, BadSpecsAreClearErrors) {
  expect_input_error("ds:dx=-0.05", "ds: dx: must be finite and > 0, got -0.05");
  expect_input_error("ds(0.1,0,0.05)", "ds: dy: must be finite and > 0, got 0");
  expect_input_error("ds:dt=0", "ds: dt: must be finite and > 0, got 0");
  expect_input_error("ds:dt=2,t_cap=1", "empty sample space");
  expect_input_error("ds:range=-1", "ds: range_x: must be finite and >= 0, got -1");
  expect_input_error("ds:dx=abc", "'abc' is not a finite number");
  expect_input_error("ds:dz=0.1", "unknown parameter 'dz' (known: dx, dy, dt, range_x, range_y, t_cap, q6_deg, auto_range, refine_t, solve_t, match, match_steps, impact_weight, impact_bound, soft, range)");
  expect_input_error("sqp:max_evals=1.5", "sqp: max_evals: must be an integer in [1, 1000000000], got '1.5'");
  expect_input_error("sqp(1,2)", "sqp: takes key=value parameters");
  expect_input_error("ds:dx=1e-6,dy=1e-6", "exceeds the cap");
  // A step so small that the count overflows any integer (was undefined behaviour; fuzz_config).
  expect_input_error("ds:dt=1e-300", "exceeds the cap");
  expect_input_error("ds(0.1,0.1)", "expected ds(dx,dy,dt)");
  expect_input_error("rrt", "unknown planner 'rrt'");
  expect_input_error("sqp:max_evals=0", "max_evals");
  expect_input_error("sqp:t_init=nan", "'nan' is not a finite number");
  expect_input_error("ds:dx=0.3,dx=0.05", "planner spec 'ds:dx=0.3,dx=0.05': dx is given twice");  // once the last won
  try {  // a 200 KB spec was echoed whole, twice
    make_planner("ds:" + std::string(200000, 'x'), robot());
    ADD_FAILURE() << "a 200 KB spec was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected key=value, got 'xxxx"));
    EXPECT_LT(std::string(e.what()).size(), 400u);
  }
  expect_input_error("ds:range=wide", "ds: range_x: 'wide' is not a finite number");
  expect_input_error("ds:auto_range=yes", "ds: auto_range: must be true or false, got 'yes'");
  expect_input_error("sqp:approach=ring", "sqp: approach: must be one of cone, equalities, got 'ring'");
  expect_input_error("ds+sqp:polish_iterations=0", "ds+sqp: polish_iterations");
  expect_input_error("ds:refine_t=100", "ds: refine_t: must be an integer in [0, 99], got '100'");
  expect_input_error("ds:solve_t=61", "ds: solve_t: must be an integer in [0, 60], got '61'");
  expect_input_error("ds:solve_t=1", "ds: solve_t: a golden-section search needs at least 2 evaluations, got 1 (0 turns it off)");
  expect_input_error("ds+sqp(0.1,0.1)", "expected ds+sqp(dx,dy,dt)");
  expect_input_error("ds+sqp:dx=1e-6,dy=1e-6", "exceeds the cap");
}

TEST(PlannerSpec, ParsesNamesAndParameters) {
  EXPECT_EQ(make_planner("ds", robot())->name(), "DS(0.05,0.05,0.05)");
  EXPECT_EQ(make_planner("DS(0.10,0.10,0.05)", robot())->name(), "DS(0.10,0.10,0.05)");
  EXPECT_EQ(make_planner("ds:dt=0.01", robot())->name(), "DS(0.05,0.05,0.01)");
  EXPECT_EQ(make_planner("sqp", robot())->name(), "SQP");
  // Every parameter away from its default shows in the name; two decimals only where exact.
  EXPECT_EQ(make_planner("sqp:max_evals=50", robot())->name(), "SQP(max_evals=50)");
  EXPECT_EQ(make_planner("ds:dt=0.005,range=0.7", robot())->name(), "DS(0.05,0.05,0.005 range_x=0.7 range_y=0.7)");
  EXPECT_EQ(make_planner("ds:q6_deg=90", robot())->name(), "DS(0.05,0.05,0.05)");
  EXPECT_EQ(make_planner("ds:range=auto", robot())->name(), "DS(0.05,0.05,0.05 range=auto)");
  EXPECT_EQ(make_planner("ds:auto_range=true", robot())->name(), "DS(0.05,0.05,0.05 range=auto)");
  EXPECT_EQ(make_planner("ds:range=auto,refine_t=4", robot())->name(), "DS(0.05,0.05,0.05 refine_t=4 range=auto)");
  EXPECT_EQ(make_planner("sqp:approach=equalities", robot())->name(), "SQP(approach=equalities)");
  EXPECT_EQ(make_planner("ds+sqp", robot())->name(), "DS+SQP(0.10,0.10,0.05)");
  EXPECT_EQ(make_planner("ds+sqp:range=fixed", robot())->name(), "DS+SQP(0.10,0.10,0.05 auto_range=false)");
}

TEST(DiscreteSearch, AutoRangeCoversWhatTheBaseCanReach) {
  // The base reaches qd_max * t_cap at most: 0.9 m in 1 s at 0.05 m, 18 steps a side.
  const auto ds = make_planner("ds:range=auto", robot());
  const auto* p = dynamic_cast<const DiscreteSearchPlanner*>(ds.get());
  ASSERT_NE(p, nullptr);
  EXPECT_DOUBLE_EQ(p->window_x(), robot().limits(kBaseX).qd_max * 1.0);
  EXPECT_DOUBLE_EQ(p->window_y(), robot().limits(kBaseY).qd_max * 1.0);
}

}  // namespace
}  // namespace catchsim
