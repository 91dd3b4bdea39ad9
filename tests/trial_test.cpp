#include "catchsim/experiments/store.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/sim/world.hpp"
#include "catchsim/planners/discrete_search.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace catchsim {
namespace {

TrialConfig config(const std::string& planner) {
  TrialConfig c;
  c.planner = planner;
  testing::use_ball_and_cup(c);
  return c;
}

class NominalCatch : public ::testing::TestWithParam<std::string> {};

TEST_P(NominalCatch, IsCaughtWithSensorNoise) {
  const RobotModel& m = testing::robot();
  int caught = 0;
  for (std::uint64_t i = 0; i < 3; ++i) {
    TrialConfig c = config(GetParam());
    c.index = i;
    const TrialResult r = run_trial(m, testing::robot_description(), c, nominal_throw(m));
    EXPECT_GT(r.plans, 10);
    EXPECT_LT(r.closest_distance, 0.01) << "index " << i;
    caught += r.outcome == Outcome::Caught;
  }
  EXPECT_EQ(caught, 3) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Planners, NominalCatch, ::testing::Values("ds", "sqp"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(Trial, OraclePlansFromTheTrueStateAndCatches) {
  const RobotModel& m = testing::robot();
  TrialConfig c = config("ds");
  c.oracle = true;
  const TrialResult r = run_trial(m, testing::robot_description(), c, nominal_throw(m));
  EXPECT_EQ(r.outcome, Outcome::Caught);
  // From the true state the first plan is right: the catch point meets the ball almost exactly.
  EXPECT_LT(r.closest_distance, 2e-3);
  EXPECT_GE(r.cost, 0.0);
}

TEST(Trial, ThrowOutOfReachEndsNoPlan) {
  const RobotModel& m = testing::robot();
  Throw t;
  t.p = Eigen::Vector3d(6, -6, 1.5);
  t.v = Eigen::Vector3d(1, -1, 2);
  const TrialResult r = run_trial(m, testing::robot_description(), config("ds"), t);
  EXPECT_EQ(r.outcome, Outcome::NoPlan);
  EXPECT_EQ(r.plans, 0);
}

TEST(Trial, UnlinedCupLetsTheBallBounceOut) {
  // The cup meets the ball, but a rigid (unlined) cup returns it at the ball's own restitution on
  // a rigid surface, over the rim; with the lining it stays. Both at the default physics step and
  // 4x finer.
  const RobotModel& m = testing::robot();
  for (const int refine : {1, 4}) {
    TrialConfig c = config("ds");
    c.world.contact = c.world.contact.refined(refine);
    EXPECT_EQ(run_trial(m, testing::robot_description(), c, nominal_throw(m)).outcome, Outcome::Caught) << refine;
    c.cup.surface = c.world.links;
    const TrialResult r = run_trial(m, testing::robot_description(), c, nominal_throw(m));
    EXPECT_LT(r.closest_distance, 0.01);
    EXPECT_EQ(r.outcome, Outcome::BouncedOut) << "physics " << refine << "x finer: " << to_string(r.outcome);
  }
}

TEST(Trial, CalibrationErrorPutsTheRimOrNothingUnderTheBall) {
  // A mocap-to-world calibration error moves every estimate, so the cup is placed beside the
  // ball: 7 cm off and the ball strikes the rim from outside (up to 5 cm it still drops in);
  // 12 cm off and it passes the cup. Both at the default physics step and 4x finer.
  const RobotModel& m = testing::robot();
  for (const int refine : {1, 4}) {
    TrialConfig c = config("ds");
    c.world.contact = c.world.contact.refined(refine);
    c.mocap.bias_W = Eigen::Vector3d(0.07, 0.0, 0.0);
    const TrialResult rim = run_trial(m, testing::robot_description(), c, nominal_throw(m));
    EXPECT_EQ(rim.outcome, Outcome::HitRim) << "physics " << refine << "x finer: " << to_string(rim.outcome);
    c.mocap.bias_W = Eigen::Vector3d(0.12, 0.0, 0.0);
    const TrialResult wide = run_trial(m, testing::robot_description(), c, nominal_throw(m));
    EXPECT_EQ(wide.outcome, Outcome::Missed) << to_string(wide.outcome);
    EXPECT_GT(wide.closest_distance, 0.1);
  }
}

TEST(Trial, DragEstimatorCatchesADragThrow) {
  const RobotModel& m = testing::robot();
  TrialConfig c = config("ds");
  c.world.ball.drag = true;
  c.estimator.model = BallModel::Drag;
  const TrialResult r = run_trial(m, testing::robot_description(), c, nominal_throw(m));
  EXPECT_EQ(r.outcome, Outcome::Caught) << to_string(r.outcome);
  EXPECT_LT(r.closest_distance, 0.01);
}

TEST(Trial, ARobotTooWeakToFollowItsReferencesEndsLate) {
  // The shipped robot with a tenth of every joint's effort: the references meet the ball, the
  // motors cannot get the cup there in time.
  const RobotModel& m = testing::robot();
  std::string urdf = testing::robot_description().urdf;
  int scaled = 0;
  for (std::size_t at = urdf.find("effort=\""); at != std::string::npos; at = urdf.find("effort=\"", at + 1)) {
    const std::size_t begin = at + 8, end = urdf.find('"', begin);
    urdf.replace(begin, end - begin, format_value(std::stod(urdf.substr(begin, end - begin)) / 10.0));
    ++scaled;
  }
  ASSERT_EQ(scaled, 8);
  const RobotDescription weak = parse_robot_description(urdf, "weak.urdf", testing::asset("robot"));
  TrialConfig c = config("ds");
  c.mocap.noise_sigma = 0.0;
  const TrialResult r = run_trial(m, weak, c, nominal_throw(m));
  EXPECT_GT(r.plans, 0);
  EXPECT_EQ(r.outcome, Outcome::Late) << to_string(r.outcome);
}

TEST(Trial, EachPlanContinuesTheReferencesItTakesOverFrom) {
  // A plan starts from where the references will be when it takes over, so the hand-over keeps
  // the joints within their limits (it used to step the velocity: 1.96x the acceleration limit).
  const RobotModel& m = testing::robot();
  const TrialResult r = run_trial(m, testing::robot_description(), config("sqp"), nominal_throw(m));
  EXPECT_EQ(r.outcome, Outcome::Caught);
  EXPECT_GT(r.plans, 10);
  EXPECT_LE(r.max_qd_ratio, 1.01);
  EXPECT_LE(r.max_qdd_ratio, 1.1);
  EXPECT_GT(r.max_qdd_ratio, 0.5) << "the arm accelerates at most of its limit: the measurement sees it";
}

TEST(Trial, IsAPureFunctionOfConfigSeedAndIndex) {
  const RobotModel& m = testing::robot();
  TrialConfig c = config("ds");
  c.index = 4;
  const TrialResult a = run_trial(m, testing::robot_description(), c, nominal_throw(m));
  const TrialResult b = run_trial(m, testing::robot_description(), c, nominal_throw(m));
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.planned_catch_time, b.planned_catch_time);
  EXPECT_EQ(a.closest_distance, b.closest_distance);
  EXPECT_EQ(a.end_time, b.end_time);
  EXPECT_EQ(a.plans, b.plans);
  c.index = 5;
  const TrialResult other = run_trial(m, testing::robot_description(), c, nominal_throw(m));
  EXPECT_NE(a.closest_distance, other.closest_distance);  // a different noise draw
}

TEST(Trial, BadConfigurationIsAnInputError) {
  const RobotModel& m = testing::robot();
  TrialConfig c = config("ds");
  c.mocap.rate_hz = -1;
  EXPECT_THROW(run_trial(m, testing::robot_description(), c, nominal_throw(m)), InputError);
  c = config("nope");
  EXPECT_THROW(run_trial(m, testing::robot_description(), c, nominal_throw(m)), InputError);
  Throw bad = nominal_throw(m);
  bad.v.x() = std::nan("");
  EXPECT_THROW(run_trial(m, testing::robot_description(), config("ds"), bad), InputError);
}

TEST(Trial, SteppedByHandEqualsRunToTheEnd) {
  const RobotModel& m = testing::robot();
  const TrialConfig c = config("ds");
  const TrialResult whole = run_trial(m, testing::robot_description(), c, nominal_throw(m));
  Trial trial(m, testing::robot_description(), c, nominal_throw(m));
  long steps = 0;
  double last = -1.0;
  while (!trial.done()) {
    EXPECT_GT(trial.time(), last);
    last = trial.time();
    const bool more = trial.step();
    ++steps;
    EXPECT_EQ(more, !trial.done());
    if (more) {
      EXPECT_NEAR(trial.time() - last, c.world.dt, 1e-12);
    }
  }
  EXPECT_FALSE(trial.step()) << "a finished trial stays finished";
  const TrialResult& r = trial.result();
  EXPECT_EQ(r.outcome, whole.outcome);
  EXPECT_EQ(r.planned_catch_time, whole.planned_catch_time);
  EXPECT_EQ(r.closest_distance, whole.closest_distance);
  EXPECT_EQ(r.end_time, whole.end_time);
  EXPECT_EQ(r.plans, whole.plans);
  EXPECT_EQ(r.timing.steps + 1, steps) << "every step but the caught one steps the physics";
  EXPECT_TRUE(trial.facts().held);
  EXPECT_TRUE(trial.facts().was_inside);
  EXPECT_EQ(trial.facts().plans, r.plans);
}

/// Every field of the two summaries but the measured compute times (and so which plans were slow).
void expect_same_trial(const TrialResult& a, const TrialResult& b, const std::string& what) {
  TrialSummary x = a, y = b;
  x.mean_plan_ms = x.max_plan_ms = y.mean_plan_ms = y.max_plan_ms = 0.0;
  x.slow_plans = y.slow_plans = 0;
  EXPECT_EQ(fields::to_json(x), fields::to_json(y)) << what;
}

// Planning by the caller: the trial stopped at each planning call and given the planner's own
// answer, or DS's cell answered alone, is the trial that plans for itself, bit for bit.
TEST(Trial, PlansGivenAtItsPlanningCallsEqualItsOwn) {
  const RobotModel& m = testing::robot();
  const TrialConfig c = config("ds");
  const Throw t = nominal_throw(m);
  const TrialResult whole = run_trial(m, testing::robot_description(), c, t);
  Trial given(m, testing::robot_description(), c, t), cells(m, testing::robot_description(), c, t);
  int calls = 0;
  while (const CatchProblem* p = given.step_to_plan()) {
    EXPECT_THROW(given.step(), InputError) << "a stopped call must be resumed first";
    given.resume(given.planner().plan(*p));
    ++calls;
  }
  expect_same_trial(given.result(), whole, "the planner's answers");
  EXPECT_EQ(calls, whole.plans + whole.plan_failures);
  EXPECT_THROW(given.resume(PlanResult{}), InputError) << "no call is stopped";
  auto& ds = dynamic_cast<DiscreteSearchPlanner&>(cells.planner());
  while (const CatchProblem* p = cells.step_to_plan()) {
    const PlanResult own = DiscreteSearchPlanner(m, ds.params()).plan(*p);
    if (own.status != PlanStatus::Success) {
      cells.resume(own);
      continue;
    }
    const DiscreteSearchParams& g = ds.params();
    cells.resume(ds.plan_at_cell(*p, std::lround((own.q_f[kBaseX] - p->q0[kBaseX]) / g.dx),
                                 std::lround((own.q_f[kBaseY] - p->q0[kBaseY]) / g.dy), std::lround(own.t_f / g.dt)));
  }
  expect_same_trial(cells.result(), whole, "DS's cells");
  EXPECT_EQ(whole.outcome, Outcome::Caught);
}

// measured_plan_latency: a plan whose compute took 150 ms takes over 150 ms after its call, not
// after the modelled 5 ms; its trajectory still starts at the modelled latency.
TEST(Trial, AMeasuredPlanLatencyDelaysTheTakeOverToTheComputeTime) {
  const RobotModel& m = testing::robot();
  const Throw t = nominal_throw(m);
  struct FirstMove : TrialObserver {
    double call = -1, moved = -1;
    JointVector start = JointVector::Zero();
    void plan(double at, const PlanResult&, bool accepted, double) override {
      if (accepted && call < 0) call = at;
    }
    void step(long, const StepRecord& s, const World&) override {
      if (s.t == 0.0) start = s.q_ref;
      if (call >= 0 && moved < 0 && (s.q_ref - start).norm() > 0) moved = s.t;
    }
  };
  const auto take_over = [&](bool measured) {
    TrialConfig c = config("ds");
    c.measured_plan_latency = measured;
    FirstMove watch;
    Trial trial(m, testing::robot_description(), c, t, &watch);
    while (const CatchProblem* p = trial.step_to_plan()) {
      PlanResult plan = trial.planner().plan(*p);
      plan.stats.compute_ms = 150.0;
      trial.resume(plan);
    }
    return watch.moved - watch.call;
  };
  const double dt = config("ds").world.dt;
  EXPECT_NEAR(take_over(false), 0.005, dt + 1e-9);
  EXPECT_NEAR(take_over(true), 0.150, dt + 1e-9);
}

TEST(Trial, TheCupIsTheLinkTheConfigurationNames) {
  const RobotModel& m = testing::robot();
  const RobotDescription& shipped = testing::robot_description();
  // The shipped robot with its cup renamed: only a trial told the new name finds it.
  std::string urdf = shipped.urdf;
  for (const std::string& from : {std::string("<link name=\"cup\""), std::string("<child link=\"cup\"")}) {
    const auto at = urdf.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    urdf.replace(at, from.size(), from.substr(0, from.size() - 4) + "mug\"");
  }
  const RobotDescription renamed =
      parse_robot_description(urdf, "renamed.urdf", testing::asset("robot"));
  TrialConfig c = config("ds");
  try {
    run_trial(m, renamed, c, nominal_throw(m));
    ADD_FAILURE() << "a robot without the named cup link was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no link named 'cup' to carry the cup (world.cup_link)"), std::string::npos) << e.what();
  }
  c.world.cup_link = "mug";
  const TrialResult r = run_trial(m, renamed, c, nominal_throw(m));
  EXPECT_EQ(r.outcome, Outcome::Caught) << to_string(r.outcome);
  EXPECT_EQ(r.closest_distance, run_trial(m, shipped, config("ds"), nominal_throw(m)).closest_distance);
}

/// The fig5 throw `index` of seed 1, the default campaign's.
Throw fig5_throw(std::uint64_t index) {
  static const ThrowDistribution d = load_throw_distribution(testing::asset("throws/fig5.json"), testing::robot());
  return resolve_throw(d, 1, index).release;
}

/// `config(planner)` under a profile of assets/profiles/, with the cup given (a profile's own
/// inputs are the command line's to read).
TrialConfig profiled(const std::string& planner, const std::string& profile, const std::string& cup = "lined_cup") {
  Scenario s;
  s.trial = config(planner);
  testing::use_ball_and_cup(s.trial, "tennis", cup);
  read_scenario(testing::asset("profiles/" + profile + ".json"), s);
  s.trial.planner = planner;
  return s.trial;
}

// Table II in closed loop: the largest joint speed and 10 ms acceleration of each trial, over the
// default campaign's first throws, under both profiles (the README has all 300). Under lab the
// 125 Hz interface's steps would measure 1.6x the ramp and its dead time ring the loop (2.5x),
// unless the commands ramp at the planned limits and PD closes on the forecast state.
TEST(Trial, JointLimitsHoldInClosedLoopUnderBothProfiles) {
  for (const std::string profile : {"ideal", "lab"})
    for (const std::string planner : {"ds", "sqp"})
      for (std::uint64_t i = 0; i < 4; ++i) {
        TrialConfig c = profiled(planner, profile);
        c.index = i;
        const TrialResult r = run_trial(testing::robot(), testing::robot_description(), c, fig5_throw(i));
        EXPECT_EQ(r.outcome, Outcome::Caught) << profile << " " << planner << " " << i;
        EXPECT_LE(r.max_qd_ratio, 1.01) << profile << " " << planner << " " << i;
        EXPECT_LE(r.max_qdd_ratio, 1.1) << profile << " " << planner << " " << i;
        EXPECT_GT(r.max_qdd_ratio, 0.9) << "the ramps run at the limits: " << profile << " " << planner << " " << i;
      }
}

/// Steps at which some motor was at its effort limit, counted from the ball's first push on a link.
struct EffortLimitSteps : TrialObserver {
  void step(long, const StepRecord&, const World& world) override {
    // step() comes before the physics step: the world's answer is the last physics step's.
    if (struck) saturated += world.last_step_at_effort_limit() ? 1 : 0;
  }
  void contact(const BallImpact& impact) override { struck = struck || impact.link >= 0; }
  bool struck = false;
  int saturated = 0;
};

// The ball's knock and the motors' recovery from it are the ball's doing, not the robot's motion.
// Under lab, fig5 throw 45's matched catch bounces out of the bottle: the knock holds a motor at
// its effort limit for more steps after the impact's than the one the acceleration windows used to
// leave out, and the first window counted then measured the recovery's tail, 1.43x Table II.
TEST(Trial, AKnocksRecoveryAtTheMotorsEffortLimitIsLeftOutOfTheAccelerations) {
  TrialConfig c = profiled("ds:match=1,match_steps=10,impact_bound=false", "lab", "bottle_top");
  c.index = 45;
  EffortLimitSteps limits;
  const TrialResult r = run_trial(testing::robot(), testing::robot_description(), c, fig5_throw(45), &limits);
  std::printf("fig5 throw 45, lab, matched DS: %s, %d steps with a motor at its effort limit after the knock, "
              "largest acceleration %.4f of Table II\n",
              to_string(r.outcome), limits.saturated, r.max_qdd_ratio);
  EXPECT_EQ(r.outcome, Outcome::BouncedOut);
  EXPECT_GE(limits.saturated, 2) << "a recovery longer than the step after the impact's";
  EXPECT_LE(r.max_qd_ratio, 1.01);
  EXPECT_LE(r.max_qdd_ratio, 1.1);
  EXPECT_GT(r.max_qdd_ratio, 0.9) << "the ramps run at the limits";
}

// Why lab closes PD on the forecast: on the measured state the loop sees the joints 16-23 ms
// late and tracks the references about twice as far behind. Without drag, whose larger re-plans
// add tracking error of their own (the README has both over 300 throws).
TEST(Trial, ClosingTheLoopOnTheForecastHalvesTheLabsTrackingError) {
  double with = 0.0, without = 0.0;
  for (std::uint64_t i = 0; i < 3; ++i) {
    TrialConfig c = profiled("ds", "lab");
    c.world.ball.drag = false;
    c.index = i;
    with = std::max(with, run_trial(testing::robot(), testing::robot_description(), c, fig5_throw(i)).max_tracking_error);
    c.gains.predict = false;
    without =
        std::max(without, run_trial(testing::robot(), testing::robot_description(), c, fig5_throw(i)).max_tracking_error);
  }
  std::printf("lab, largest arm tracking error: %.4f rad closing on the forecast, %.4f on the measured state\n", with,
              without);
  EXPECT_LT(with, 0.7 * without);
}

// The solver's convergence decides the measured accelerations when the motors are its rows: at
// Bullet's 10 iterations they fall short where the arm reverses and overshoot Table II catching
// up; the default (up to 30, stopping once converged) agrees with 50. The direct motors (the
// default) reach their targets whatever the iterations, and measure what the converged rows do.
TEST(Trial, MeasuredAccelerationsConvergeInTheSolversIterations) {
  const Throw t = fig5_throw(76);  // the default campaign's worst at 10 iterations
  auto ratio = [&](bool direct, int iterations, double residual) {
    TrialConfig c = config("ds");
    c.index = 76;
    c.world.contact.direct_motors = direct;
    c.world.contact.solver_iterations = iterations;
    c.world.contact.solver_residual = residual;
    return run_trial(testing::robot(), testing::robot_description(), c, t).max_qdd_ratio;
  };
  const ContactParams defaults;
  const double r10 = ratio(false, 10, 0.0), r = ratio(false, defaults.solver_iterations, defaults.solver_residual),
               r50 = ratio(false, 50, 0.0), d10 = ratio(true, 10, 0.0),
               d = ratio(true, defaults.solver_iterations, defaults.solver_residual);
  std::printf("fig5 throw 76, ds: largest acceleration / Table II, motors as rows: at 10 iterations %.4f, the "
              "default %.4f, 50 %.4f; direct: at 10 %.4f, the default %.4f\n",
              r10, r, r50, d10, d);
  EXPECT_GT(r10, 1.08);
  EXPECT_NEAR(r, r50, 0.01);
  EXPECT_LE(r, 1.1);
  EXPECT_NEAR(d10, d, 1e-3) << "the direct motors do not iterate";
  EXPECT_NEAR(d, r50, 0.01) << "and do what the converged rows do";
}

}  // namespace
}  // namespace catchsim
