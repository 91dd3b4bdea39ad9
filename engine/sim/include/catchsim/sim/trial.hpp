#pragma once
/// One closed-loop catch: throw -> motion capture -> estimator -> planner (re-planned on every
/// estimate) -> trapezoidal references -> PD -> joint motors -> outcome. A trial is a pure function
/// of its configuration, seed and trial index: wall-clock time is measured, never used.

#include "catchsim/throws/recorded_flight.hpp"
#include "catchsim/throws/throw.hpp"
#include "catchsim/sim/camera.hpp"
#include "catchsim/sim/cup.hpp"
#include "catchsim/sim/mocap.hpp"
#include "catchsim/sim/odometry.hpp"
#include "catchsim/sim/robot_description.hpp"
#include "catchsim/sim/world.hpp"
#include "catchsim/planners/estimation.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/actuation.hpp"
#include "catchsim/robot/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <iterator>
#include <utility>
#include <string>
#include <vector>

namespace catchsim {

/// Reads a ball description (assets/balls/): InputError naming the file, field and value.
BallParams load_ball_params(const std::string& path);
/// An asset named as --distribution names one: NAME for ASSETS/FOLDER/NAME.json, or a file's
/// path; InputError "unknown WHAT" listing the shipped names otherwise.
std::string find_named_asset(const std::string& assets, const std::string& folder, const std::string& name_or_path,
                             const std::string& what);
/// Gives every surface the ball meets (world.floor, world.links, cup.surface) its pair from the
/// table, by the ball's material and each surface's. A ball without a material keeps Bullet's
/// product rule with the bodies' values from before the table (LegacyBodies); it knows only the
/// rigid floor and links and the lined cup's lining. InputError naming the pair that is missing.
void resolve_surfaces(const PairTable& table, WorldParams& world, CupDescription& cup);

struct TrialConfig {
  std::string planner = "ds";
  MocapParams mocap;
  /// What the estimator sees the ball with: "mocap" (the motion capture above), or "cameras" (the
  /// ball detected in each of `cameras`' frames, rendered by the CameraRenderer the trial is given,
  /// through each camera's latency into the same estimator).
  std::string sensing = "mocap";
  std::vector<CameraParams> cameras;
  EstimatorParams estimator;
  PdGains gains;
  /// The controller's spec: "pd" (PD with `gains`), or a registered kind's (catchsim/planners/registry.hpp).
  std::string controller = "pd";
  ActuationParams actuation;  ///< how the controller's commands reach the motors (ideal by default)
  OdometryParams odometry;    ///< where the controller sees the base (the motion capture's truth by default)
  WorldParams world;
  CupDescription cup;  ///< the cup on world.cup_link, built from here
  /// Modelled planning latency: a plan computed at t becomes active at t + plan_latency. Modelled,
  /// not measured, so that the trial stays deterministic; measured times are reported beside it.
  double plan_latency = 0.005;
  /// A plan takes over at the later of plan_latency and its measured compute time after the call
  /// (its trajectory still starts at plan_latency, so a late plan takes over part-way along it),
  /// to show what a slow planner costs in closed loop. Such trials do not reproduce: the manifest
  /// records the setting, golden cases refuse it, and their replays are not verified.
  bool measured_plan_latency = false;
  double max_time = 2.5;   ///< s of simulated time after release
  double hold_time = 0.5;  ///< the ball must stay in the cup this long to count as caught
  /// The thrower's wind-up, s: for this long before release the motion capture sees the ball in
  /// the hand, accelerated uniformly from rest to the release velocity, ending at the release
  /// point. Those samples reach the estimator first, so without its release detection
  /// (estimator.release_window) they enter the track. 0: the motion capture starts at release.
  double windup = 0.0;
  std::uint64_t seed = 1;
  std::uint64_t index = 0;
  /// Plan from the true ball state at every sample time instead of the estimator: the planner's
  /// catches free of sensing and estimation error. Not an upper bound on outcomes: whether the
  /// ball stays in the cup also depends on how the cup moves at the catch.
  bool oracle = false;
  /// In a trial from a recording, also add the motion capture's errors (noise, bias, dropouts,
  /// ghosts, stamp jitter, occlusion) to the recorded samples, which already carry the lab's own.
  /// Its latency applies either way: a recording's stamps are when each sample was taken.
  bool recorded_sensing_errors = false;

  /// Every field: the planner, what every trial of a campaign shares, then seed, index and oracle.
  /// Replay headers hold this list, and a replay re-simulates from it.
  void fields(fields::Archive& a);
  /// What every trial of a campaign shares (sensing, estimation, control, physics, timing).
  void shared_fields(fields::Archive& a);
  void validate() const;
  /// The estimator assumes the motion capture's noise (a flag or a sweep that sets the sensor's
  /// and not the estimator's); the 0.1 mm floor keeps its filter well posed for a noise-free sensor.
  void estimator_assumes_mocap_noise() { estimator.noise_sigma = std::max(mocap.noise_sigma, 1e-4); }
  /// A value for one shared field: its path ("mocap.noise_sigma") and the value as JSON ("0.002").
  struct FieldValue {
    std::string path, json;
  };
  /// Sets shared fields through their field list, each as a scenario file's "trial" section would:
  /// the one way in for the scenario flags, sweep parameters and Python keywords. When
  /// mocap.noise_sigma is set and estimator.noise_sigma is not, the estimator assumes the sensor's
  /// noise. A material (world.ball.material, cup.surface.material, ...) brings its pairs from
  /// `pairs`, as the ball and cup files' do, and then the other values are set again over them;
  /// without a table a material is refused. Not validated (validate() once all are set);
  /// InputError "where: path: what" carrying the path for a path that names no field or a value
  /// its field refuses.
  void set_fields(const std::vector<FieldValue>& values, const std::string& where, const PairTable* pairs = nullptr);
};

/// The configuration as JSON, every field written (replay headers).
std::string trial_config_json(const TrialConfig& config);
/// Reads a configuration written by trial_config_json: every field required, then validated;
/// InputError "where: path: what".
TrialConfig trial_config_from_json(const std::string& text, const std::string& where);

enum class Outcome { Caught, NoPlan, Late, HitRim, BouncedOut, Missed, NumericalFailure };
/// Every outcome with the name files and messages give it, in the enum's order.
inline constexpr std::pair<const char*, Outcome> kOutcomeNames[] = {
    {"caught", Outcome::Caught},           {"no_plan", Outcome::NoPlan}, {"late", Outcome::Late},
    {"hit_rim", Outcome::HitRim},          {"bounced_out", Outcome::BouncedOut}, {"missed", Outcome::Missed},
    {"numerical_failure", Outcome::NumericalFailure}};
inline constexpr std::size_t kOutcomeCount = std::size(kOutcomeNames);
const char* to_string(Outcome outcome);

/// What a trial's outcome is decided from, gathered step by step as it runs.
struct OutcomeFacts {
  bool held = false;               ///< the ball stayed inside the cup for hold_time
  bool numerical_failure = false;  ///< a state or an estimate stopped being finite
  int plans = 0;                   ///< plans accepted
  bool acted = false;              ///< some step ran on a caller's action (step(action)), not a plan
  bool was_inside = false;         ///< the ball was inside the cup at some step
  bool hit_cup_outside = false;    ///< it touched the cup while not inside
  double closest_distance = INFINITY;   ///< of the ball to the catch point, m
  double closest_to_reference = INFINITY;  ///< of the ball to the references' catch point, m
};

/// The outcome from the facts alone, the first that applies: caught (held), numerical_failure,
/// no_plan (no plan accepted, and no action given), bounced_out (was inside), hit_rim (touched the
/// cup from outside), late (the references met the ball within the cup's radius but the cup did
/// not; never for a trial an action drove, whose references are not what moved it), missed.
Outcome classify_outcome(const OutcomeFacts& facts, const CupShape& cup);

/// Wall-clock seconds spent in each part of the loop: measured for benchmarks, never used.
struct TrialTiming {
  double physics = 0.0;     ///< World::step
  double estimation = 0.0;  ///< sensing and the estimator
  double planning = 0.0;    ///< the fit, the planner and the ramps
  double control = 0.0;     ///< references, PD and the outcome checks
  double total = 0.0;
  long steps = 0;          ///< control steps
  long physics_steps = 0;  ///< physics steps (several per control step near the robot)
};

/// What a finished trial comes to, as the replay's /catchsim/outcome message and each line of a
/// campaign's results.jsonl hold it (its field list); the measured compute times come last.
struct TrialSummary {
  Outcome outcome = Outcome::Missed;
  /// The catch time the last active plan planned (since release), s, whatever the outcome: a
  /// plan's time, not a catch's (written as catch_time before issue 33, which reading accepts).
  double planned_catch_time = -1.0;
  double closest_distance = -1;  ///< closest approach of the ball to the catch point, m
  double closest_time = -1;      ///< when it happened, s
  double end_time = 0.0;         ///< simulated time when the trial ended, s
  int plans = 0;                 ///< successful plans
  int plan_failures = 0;         ///< re-plans that found nothing (the previous plan was kept)
  double cost = -1.0;            ///< Eqn 9 cost of the last plan that became active
  double max_tracking_error = 0.0;  ///< largest |q - q_ref| over the arm joints, rad
  /// The largest measured joint speed, and acceleration over a 10 ms window, over every joint and
  /// the whole trial, each divided by that joint's limit (Table II): above 1 breaks the limit.
  /// Windows in which the ball struck the robot, or the motors were still recovering from it at
  /// their effort limit (for at most a window), do not count for the acceleration. Absent from
  /// recordings made before they were, as the impact fields are.
  double max_qd_ratio = 0.0, max_qdd_ratio = 0.0;
  /// The catch as the physics met it (-1 when the ball never struck the cup): the normal approach
  /// speed of the ball's first impact on the cup, the largest normal impulse of one of its impacts
  /// there, N s, and the largest wrist-joint torque (joints 4-6) in a step the ball struck the cup.
  double impact_speed = -1.0, impact_impulse = -1.0, impact_wrist_torque = -1.0;
  /// The active plan's match share at the catch (-1: the paper's unmatched ramps).
  double match_share = -1.0;
  double mean_plan_ms = 0.0, max_plan_ms = 0.0;  ///< measured, never compared
  /// Planner calls whose measured compute time exceeded the modelled plan_latency: the plans a
  /// real robot would have had later than the trial assumed. Measured, never compared.
  int slow_plans = 0;

  void fields(fields::Archive& a);
};

/// A finished trial: its summary, and what only the run itself has.
struct TrialResult : TrialSummary {
  std::vector<double> plan_ms;  ///< measured compute time of every plan
  TrialTiming timing;
};

/// The state of one control step, before the physics step: what a recorder writes.
struct StepRecord {
  double t = 0.0;
  Eigen::Vector3d ball_p = Eigen::Vector3d::Zero(), ball_v = Eigen::Vector3d::Zero();
  JointVector q, qd, q_ref, qd_ref;
  JointVector cmd;  ///< the velocity command sent to the joint motors
};

/// Watches a trial without touching it (recording, plotting). Every callback is optional.
class TrialObserver {
 public:
  virtual ~TrialObserver() = default;
  virtual void observation(const MocapObservation& /*obs*/) {}
  /// After the estimator accepted an observation at time t. `fit` is its parabola at t (what a
  /// planner called now gets), nullptr before it has one; computed once for the trial and every
  /// observer.
  virtual void estimate(double /*t*/, const BallEstimator& /*estimator*/, const BallParabola* /*fit*/) {}
  /// After every planner call; `accepted` when its trajectory was built. Its trajectory starts at
  /// t_active = t + plan_latency, and its catch is at t_active + t_f (since release); under
  /// measured_plan_latency it takes over at t + its compute time when that is later.
  virtual void plan(double /*t*/, const PlanResult& /*plan*/, bool /*accepted*/, double /*t_active*/) {}
  virtual void step(long /*step*/, const StepRecord& /*s*/, const World& /*world*/) {}
  /// After the physics step in which the ball bounced off something.
  virtual void contact(const BallImpact& /*impact*/) {}
  /// Each camera frame taken at t, noise added, the camera's optical frame X_WC in the world, with
  /// what the detector found in it (nullptr: nothing) and the world as it was drawn.
  virtual void camera_frame(std::size_t /*camera*/, double /*t*/, const Eigen::Isometry3d& /*X_WC*/,
                            const CameraFrame& /*frame*/, const BallDetection* /*detection*/, const World& /*world*/) {}
  virtual void finish(const TrialResult& /*result*/) {}
};

/// Several observers watching one trial, called in order.
class TrialObservers : public TrialObserver {
 public:
  explicit TrialObservers(std::vector<TrialObserver*> observers) : list_(std::move(observers)) {}
  void observation(const MocapObservation& obs) override {
    for (TrialObserver* o : list_) o->observation(obs);
  }
  void estimate(double t, const BallEstimator& e, const BallParabola* fit) override {
    for (TrialObserver* o : list_) o->estimate(t, e, fit);
  }
  void plan(double t, const PlanResult& p, bool accepted, double t_active) override {
    for (TrialObserver* o : list_) o->plan(t, p, accepted, t_active);
  }
  void step(long step, const StepRecord& s, const World& w) override {
    for (TrialObserver* o : list_) o->step(step, s, w);
  }
  void contact(const BallImpact& impact) override {
    for (TrialObserver* o : list_) o->contact(impact);
  }
  void camera_frame(std::size_t camera, double t, const Eigen::Isometry3d& X_WC, const CameraFrame& frame,
                    const BallDetection* detection, const World& world) override {
    for (TrialObserver* o : list_) o->camera_frame(camera, t, X_WC, frame, detection, world);
  }
  void finish(const TrialResult& r) override {
    for (TrialObserver* o : list_) o->finish(r);
  }

 private:
  std::vector<TrialObserver*> list_;
};

/// One trial, stepped: each step() is one control step of config.world.dt, in the order sense
/// (motion capture), estimate, replan, control (references, PD, motor commands), then the physics
/// step and the score. Model and description are shared read-only; the world, sensor, estimator
/// and planner are the trial's own.
class Trial {
 public:
  /// InputError for a bad configuration, planner spec or throw, before anything runs.
  /// `cameras` draws the frames of config.cameras (needed when config.sensing is "cameras").
  Trial(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
        const Throw& ball_throw, TrialObserver* observer = nullptr, CameraRenderer* cameras = nullptr);
  /// A trial from a recorded throw: the motion capture delivers the recording's samples at their
  /// own times (t = 0 at the first), and the ball flies the flight's smooth path (ballistic past the
  /// last sample) until it first touches the robot, then is Bullet's from the path's state then.
  /// An oracle plans from the path's fit of the rest of the flight. Wind-up does not apply: a
  /// recording holds its own samples of the hand, which its segmentation cut off.
  Trial(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
        const RecordedFlight& flight, TrialObserver* observer = nullptr, CameraRenderer* cameras = nullptr);
  ~Trial();
  Trial(const Trial&) = delete;
  Trial& operator=(const Trial&) = delete;

  /// Runs one control step; false once the trial has ended (the ball held in the cup, on the
  /// floor, a non-finite state, or the time limit), when the result is final and the observer has
  /// been told. InputError when the planner refuses its problem.
  bool step();
  /// Runs one control step with `action` in place of the planner and the controller: 8 joint
  /// velocity commands (rad/s for the arm, m/s for the base), each limited to its joint's qd_max as
  /// PD's are, through the actuation model. The motion capture and the estimator run as always;
  /// no plan is made this step. InputError for a non-finite action.
  bool step(const JointVector& action);
  /// Steps to the end.
  const TrialResult& run();

  /// Planning by the caller (a policy choosing the catch in the planner's place): control steps
  /// until the trial would call its planner, stopped at that call; the problem it would have been
  /// given, or nullptr once the trial has ended. Until resume(), step() is refused.
  const CatchProblem* step_to_plan();
  /// Completes the stopped call with `plan` as the planner's answer (through the same ramps,
  /// latency and acceptance), then the rest of its step; false once the trial has ended.
  /// InputError without a stopped call, or for a plan that is no catch (plan_result_problem).
  bool resume(const PlanResult& plan);
  /// The trial's own planner (config.planner), for answers in its terms.
  Planner& planner();

  /// What the robot knows after the last step: the time, the joint state as the controller sees it
  /// (the base through odometry), and the estimator's ball.
  struct Observation {
    double t = 0.0;
    JointVector q = JointVector::Zero(), qd = JointVector::Zero();
    bool ball_estimated = false;
    double ball_t = 0.0;  ///< the estimate's time (behind t by the sensing's latency)
    Eigen::Vector3d ball_p = Eigen::Vector3d::Zero(), ball_v = Eigen::Vector3d::Zero();
    std::size_t samples = 0;  ///< motion-capture samples the estimator has taken in
  };
  Observation observation() const;
  /// What is: the time, the true joint state and ball, and the cup's point and normal.
  struct Truth {
    double t = 0.0;
    JointVector q = JointVector::Zero(), qd = JointVector::Zero();
    Eigen::Vector3d ball_p = Eigen::Vector3d::Zero(), ball_v = Eigen::Vector3d::Zero();
    Eigen::Vector3d cup_p = Eigen::Vector3d::Zero(), cup_n = Eigen::Vector3d::Zero();
  };
  Truth truth() const;

  bool done() const;
  double time() const;
  const World& world() const;
  const OutcomeFacts& facts() const;
  /// The result so far; final once done().
  const TrialResult& result() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

TrialResult run_trial(const RobotModel& model, const RobotDescription& description,
                      const TrialConfig& config, const Throw& ball_throw, TrialObserver* observer = nullptr,
                      CameraRenderer* cameras = nullptr);
TrialResult run_trial(const RobotModel& model, const RobotDescription& description,
                      const TrialConfig& config, const RecordedFlight& flight, TrialObserver* observer = nullptr,
                      CameraRenderer* cameras = nullptr);

}  // namespace catchsim
