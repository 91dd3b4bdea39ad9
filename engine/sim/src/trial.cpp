#include "catchsim/sim/trial.hpp"

#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/registry.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/robot/trapezoid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

namespace catchsim {

namespace {
/// The camera noise's random streams start here, clear of the sensors' (1 to 4) and the odometry's.
constexpr std::uint64_t kCameraStreams = 1000;
}  // namespace
namespace {

using Clock = std::chrono::steady_clock;

/// Adds the time since `mark` to `bucket` and moves the mark.
void lap(Clock::time_point& mark, double& bucket) {
  const Clock::time_point now = Clock::now();
  bucket += std::chrono::duration<double>(now - mark).count();
  mark = now;
}

/// A plan waiting for its modelled computation time to pass, or already driving the robot.
struct ActivePlan {
  CatchTrajectory trajectory;
  double t_start = 0.0;   ///< time the trajectory was generated from (the plan's t = 0)
  double t_active = 0.0;  ///< time from which it drives the robot
  double t_catch = 0.0;   ///< absolute planned catch time
  double cost = 0.0;
  double match_share = -1.0;  ///< -1: unmatched
};

}  // namespace

BallParams load_ball_params(const std::string& path) {
  BallParams b;
  fields::from_json(fields::read_file(path, "ball description", 1u << 20), path, b);
  return b;
}

std::string find_named_asset(const std::string& assets, const std::string& folder, const std::string& name_or_path,
                             const std::string& what) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(assets) / folder;
  const fs::path named = dir / (name_or_path + ".json");
  std::error_code ec;
  if (!name_or_path.empty() && name_or_path.find('/') == std::string::npos && fs::is_regular_file(named, ec))
    return named.string();
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  std::set<std::string> names;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".json") names.insert(it->path().stem().string());
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown " + what + " '" + name_or_path + "' (neither " + named.string() +
                   " nor a file of that name" + (known.empty() ? "" : "; the shipped ones: " + known) + ")");
}

void resolve_surfaces(const PairTable& table, WorldParams& world, CupDescription& cup) {
  const BallParams& b = world.ball;
  if (b.material.empty()) {
    // A ball file from before the pair table: the product rule, as Bullet applied it.
    using L = LegacyBodies;
    if (cup.shape.kind != CupKind::LinedCup && cup.shape.kind != CupKind::Urdf)
      throw InputError("ball: a ball without a material meets only the surfaces catchsim had before the pair table "
                       "(the lined cup); give it a material (assets/balls/) to catch with a " +
                       std::string(to_string(cup.shape.kind)));
    const auto legacy = [&](SurfaceContact& s, double r, double f) { s = product_rule(b.restitution, b.friction, r, f); };
    legacy(world.floor, L::kFloorRestitution, L::kFloorFriction);
    legacy(world.links, L::kLinkRestitution, L::kLinkFriction);
    legacy(cup.surface, L::kLiningRestitution, L::kLiningFriction);
    return;
  }
  world.floor = table.find(b.material, world.floor.material);
  world.links = table.find(b.material, world.links.material);
  cup.surface = table.find(b.material, cup.surface.material);
}

void TrialConfig::shared_fields(fields::Archive& a) {
  a.object("mocap", mocap);
  // Optional: files from before cameras saw the ball all sensed it by motion capture.
  a.text("sensing", sensing, fields::Need::Optional, {"mocap", "cameras"});
  a.objects("cameras", cameras, 0, 8, fields::Need::Optional);
  a.object("estimator", estimator);
  a.object("gains", gains);
  // Optional: files from before controllers could be chosen were all PD's.
  a.nested("controller", [&](fields::Archive& c) { c.text("spec", controller); }, fields::Need::Optional);
  // Recordings made before it have none: they were made with the ideal actuator, its default.
  a.object("actuation", actuation, fields::Need::Optional);
  a.object("odometry", odometry, fields::Need::Optional);
  a.object("world", world);
  a.object("cup", cup);
  if (world.legacy_cup_surface) {
    cup.surface = *world.legacy_cup_surface;
    world.legacy_cup_surface.reset();
  }
  a.number("plan_latency", plan_latency, fields::closed(0.0, 2.0));
  a.boolean("measured_plan_latency", measured_plan_latency, fields::Need::Optional);
  a.number("max_time", max_time, fields::above_up_to(0.0, 60.0));
  a.number("hold_time", hold_time, fields::closed(0.0, 10.0));
  a.number("windup", windup, fields::closed(0.0, 1.0), fields::Need::Optional);
  a.boolean("recorded_sensing_errors", recorded_sensing_errors, fields::Need::Optional);
}

void TrialConfig::set_fields(const std::vector<FieldValue>& values, const std::string& where, const PairTable* pairs) {
  bool sensor_noise = false, estimator_noise = false, observation_noise = false, material = false;
  const auto set_all = [&] {
    for (const FieldValue& v : values) {
      const fields::FieldList shared = [&](fields::Archive& a) { shared_fields(a); };
      fields::read_json(v.path.find('[') != std::string::npos ? fields::path_set(shared, v.path, v.json, where)
                                                             : fields::path_patch(v.path, v.json, where),
                        where, shared, fields::Mode::Overrides);
      sensor_noise = sensor_noise || v.path == "mocap.noise_sigma";
      estimator_noise = estimator_noise || v.path == "estimator.noise_sigma";
      observation_noise = observation_noise || v.path == "estimator.observation_noise";
      const std::string_view tail = ".material";
      if (v.path.size() >= tail.size() && v.path.compare(v.path.size() - tail.size(), tail.size(), tail) == 0) {
        if (pairs == nullptr)
          throw InputError(where + ": " + v.path + ": a material is resolved through the pair table, which this " +
                               "setting has none of; choose it by the ball or cup file (--ball, --cup, --config)",
                           v.path);
        material = true;
      }
    }
  };
  set_all();
  if (material) {
    resolve_surfaces(*pairs, world, cup);
    set_all();  // a pair value given with the material is the one meant
  }
  if (sensor_noise && !estimator_noise) estimator_assumes_mocap_noise();
  // An assumed noise given is the one every observation gets, a camera's detections' too.
  if (estimator_noise && !observation_noise) estimator.observation_noise = ObservationNoise::Fixed;
}

void TrialConfig::fields(fields::Archive& a) {
  a.text("planner", planner);
  shared_fields(a);
  a.unsigned64("seed", seed);
  a.unsigned64("index", index);
  a.boolean("oracle", oracle);
}

void TrialConfig::validate() const {
  fields::validate(fields::of(*this), "trial");
  world.validate();
  mocap.validate();
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const std::string at = "cameras[" + std::to_string(k) + "]";
    cameras[k].validate(at);
    if (cameras[k].rate_hz * world.dt > 1.0 + 1e-9)
      throw InputError(at + ".rate_hz: " + format_value(cameras[k].rate_hz) + " Hz is above the control rate 1/world.dt = " +
                           format_value(1.0 / world.dt) + " Hz; the loop takes at most one frame a step",
                       at + ".rate_hz");
    if (cameras[k].exposure > 0.0 && cameras[k].depth)
      throw InputError(at + ".exposure: motion blur is modelled for colour cameras (depth false); a depth camera's "
                           "frame is taken at an instant (0), got " + format_value(cameras[k].exposure),
                       at + ".exposure");
    if (cameras[k].exposure > 0.0 && cameras[k].exposure + 1e-12 < world.dt)
      throw InputError(at + ".exposure: the exposure averages a sub-frame at each control step within it, so it is 0 "
                           "or at least world.dt = " + format_value(world.dt) + " s, got " +
                           format_value(cameras[k].exposure),
                       at + ".exposure");
  }
  if (sensing == "cameras" && cameras.empty())
    throw InputError("sensing: \"cameras\" with no cameras: give trial.cameras", "sensing");
  if (sensing == "cameras" && windup > 0.0)
    throw InputError("windup: the wind-up is the motion capture's view of the hand, and sensing is \"cameras\"", "windup");
  // The loop delivers at most one sample per control step: a faster sensor would be sampled at the
  // control rate, not its own.
  if (mocap.rate_hz * world.dt > 1.0 + 1e-9)
    throw InputError("mocap.rate_hz: " + format_value(mocap.rate_hz) + " Hz is above the control rate 1/world.dt = " +
                         format_value(1.0 / world.dt) + " Hz; the loop cannot take samples faster than it steps",
                     "mocap.rate_hz");
  actuation.validate(world.dt);
  odometry.validate();
  estimator.validate();
  cup.validate(world.ball.radius);
}

std::string trial_config_json(const TrialConfig& config) { return fields::to_json(config); }

TrialConfig trial_config_from_json(const std::string& text, const std::string& where) {
  TrialConfig c;
  fields::from_json(text, where, c);
  try {
    c.validate();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return c;
}

void TrialSummary::fields(fields::Archive& a) {
  a.enumeration("outcome", outcome, kOutcomeNames);
  if (a.reading()) a.number("catch_time", planned_catch_time, {}, fields::Need::Optional);
  a.number("planned_catch_time", planned_catch_time, {}, a.reading() ? fields::Need::Optional : fields::Need::Required);
  a.number("closest_distance", closest_distance);
  a.number("closest_time", closest_time);
  a.number("end_time", end_time);
  a.integer("plans", plans, 0, 1LL << 31);
  a.integer("plan_failures", plan_failures, 0, 1LL << 31);
  a.number("cost", cost);
  a.number("max_tracking_error", max_tracking_error, fields::non_negative());
  a.number("max_qd_ratio", max_qd_ratio, fields::non_negative(), fields::Need::Optional);
  a.number("max_qdd_ratio", max_qdd_ratio, fields::non_negative(), fields::Need::Optional);
  a.number("impact_speed", impact_speed, fields::finite(), fields::Need::Optional);
  a.number("impact_impulse", impact_impulse, fields::finite(), fields::Need::Optional);
  a.number("impact_wrist_torque", impact_wrist_torque, fields::finite(), fields::Need::Optional);
  a.number("match_share", match_share, fields::closed(-1.0, 1.0), fields::Need::Optional);
  a.number("mean_plan_ms", mean_plan_ms, fields::non_negative());
  a.number("max_plan_ms", max_plan_ms, fields::non_negative());
  a.integer("slow_plans", slow_plans, 0, 1LL << 31, fields::Need::Optional);
}

const char* to_string(Outcome outcome) {
  for (const auto& [name, o] : kOutcomeNames)
    if (o == outcome) return name;
  return "unknown";
}

Outcome classify_outcome(const OutcomeFacts& f, const CupShape& cup) {
  if (f.held) return Outcome::Caught;
  if (f.numerical_failure) return Outcome::NumericalFailure;
  if (f.plans == 0 && !f.acted) return Outcome::NoPlan;
  if (f.was_inside) return Outcome::BouncedOut;
  if (f.hit_cup_outside) return Outcome::HitRim;
  if (f.acted) return Outcome::Missed;  // a policy's commands have no references to be late on
  // The references would have met the ball, but the robot had not got there.
  if (f.closest_to_reference < cup.inner_radius && f.closest_distance >= cup.inner_radius) return Outcome::Late;
  return Outcome::Missed;
}

struct Trial::State final : ControlContext {
  State(const RobotModel& m, const RobotDescription& d, const TrialConfig& c, TrialObserver* o, CameraRenderer* r)
      : model(m),
        config(c),
        observer(o),
        world(with_cup(d, c.cup, c.world.cup_link), m, c.world),
        actuation(c.actuation, c.world.dt, m),
        odometry(c.odometry, c.seed, c.index),
        mocap(c.mocap, c.seed, c.index),
        estimator(c.estimator),
        planner(make_planner(c.planner, m)),
        controller(make_controller(c.controller, {m, config.gains, c.world.dt})),
        impact_speed_max(c.cup.retention_speed(c.world.ball.radius)),
        cup_link(d.link_index(c.world.cup_link)),
        max_steps(static_cast<long>(std::ceil(c.max_time / c.world.dt))),
        q_hold(m.q_start),
        window_steps(std::max(1L, std::lround(kAccelerationWindow / c.world.dt))),
        qd_history(static_cast<std::size_t>(window_steps + 1)) {
    if (cup_link < 0) throw InputError(d.source + ": no link named '" + c.world.cup_link + "' (world.cup_link)");
    for (std::size_t k = 0; k < c.cameras.size(); ++k) {
      const std::string& link = c.cameras[k].link;
      const int index = link.empty() ? -1 : d.link_index(link);
      if (!link.empty() && index < 0)
        throw InputError("trial: cameras[" + std::to_string(k) + "].link: " + d.source + " has no link named '" + link +
                             "'",
                         "cameras[" + std::to_string(k) + "].link");
      camera_links.push_back(index);
    }
    camera_frames.assign(c.cameras.size(), 0);
    exposures.resize(c.cameras.size());
    camera_renderer = r;
    if (c.sensing == "cameras" && r == nullptr)
      throw InputError("trial: sensing \"cameras\" needs a renderer to draw the cameras' frames (catchsim's run, "
                       "explain, campaign and sweep and Python's Trial give one; this caller gave none)",
                       "sensing");
    world.set_motor_time_constants(actuation.motor_time_constants());
    q_seen = m.q_start;  // before the first step, the start state
  }

  bool sense(double t, const Eigen::Vector3d& ball, std::optional<BallParabola>& fit);
  /// Each camera whose frame is due by t: drawn, its noise added, the ball detected in it, and the
  /// detection (in the world) into the latency queue.
  void sense_cameras(double t);
  /// A sample into the latency queue, which stays in order of availability.
  void enqueue(const MocapObservation& obs);
  /// The recorded samples due by t, into the latency queue; true when any was due.
  bool sense_recorded(double t, const Eigen::Vector3d& ball);
  /// Puts the ball on the recorded path at t, until it has touched the robot.
  void fly_recorded(double t);
  /// A step up to its planning call: the state sensed, and whether the planner is due.
  struct StepStart {
    double t = 0.0;
    JointVector q, qd;
    Eigen::Vector3d ball;
    std::optional<BallParabola> fit;
    bool plan_due = false;
  };
  StepStart begin_step(bool acting);
  /// The problem a plan due at t is given; false when the estimate stopped being finite.
  bool pose_problem(double t, const Eigen::Vector3d& ball, const std::optional<BallParabola>& fit,
                    CatchProblem& problem);
  /// A plan (the planner's or a policy's) for that problem: the ramps built, pending its latency.
  void take_plan(double t, const CatchProblem& problem, const PlanResult& plan);
  /// The rest of the step: the plan taking over, control, score and physics; false when it ended.
  bool end_step(const StepStart& begun, const JointVector* action);
  void reference(double t, JointVector& q_ref, JointVector& qd_ref) const override;
  ActuationForecast forecast() const override { return actuation.forecast(step, qd_seen); }
  void control(double t, const JointVector& q, const JointVector& qd, const Eigen::Vector3d& ball,
               JointVector& q_ref, const JointVector* action);
  /// One control step: the planner and controller's, or `action`'s commands in their place.
  bool advance(const JointVector* action);
  bool score(double t, const JointVector& q, const JointVector& q_ref, const Eigen::Vector3d& ball);
  void measure_limits(const JointVector& qd);
  bool physics();
  void finish();

  const RobotModel& model;
  TrialConfig config;
  TrialObserver* observer;
  World world;
  Actuation actuation;
  Odometry odometry;
  MocapSensor mocap;
  BallEstimator estimator;
  std::unique_ptr<Planner> planner;
  std::unique_ptr<Controller> controller;
  /// This step's joint state as the controller sees it.
  JointVector q_seen = JointVector::Zero(), qd_seen = JointVector::Zero();
  std::size_t samples_taken = 0;  ///< steps at which the estimator took in a new sample
  double impact_speed_max;  ///< the cup's retention speed, for matched planners' bound
  int cup_link;
  long max_steps;
  JointVector q_hold;
  /// Accelerations are measured over this window: a velocity's change over one 1 ms step is
  /// dominated by the motors' discrete response, not by what the joint does.
  static constexpr double kAccelerationWindow = 0.010;
  long window_steps;
  std::vector<JointVector> qd_history;  ///< the last window_steps + 1 measured velocities, by step
  long last_ball_contact = -1;          ///< the last step whose physics step had the ball push on the robot
  /// After the ball's push, the motors recover the joints' speeds at their effort limit: the
  /// first step since then in which none was at it, or -1 while one still is.
  long motors_recovered = -1;

  long step = 0;
  bool done = false;
  std::vector<MocapObservation> in_flight;  ///< measured, not yet available (latency)
  CameraRenderer* camera_renderer = nullptr;
  std::vector<int> camera_links;   ///< per camera: its link's index, -1 in the world
  std::vector<long> camera_frames; ///< per camera: frames taken
  /// A frame being exposed: its sub-frames' summed colour, their times and the camera's poses.
  struct Exposure {
    std::vector<std::uint32_t> sum;
    std::vector<double> times;
    std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> poses;
  };
  std::vector<Exposure> exposures;  ///< per camera
  // A trial from a recording: its samples, the path the ball flies, and whether it flies free.
  std::optional<RecordedFlight> recorded;
  std::optional<FlightPath> path;
  std::size_t next_recorded = 0;
  bool ball_free = false;
  std::optional<ActivePlan> active, pending;
  /// step_to_plan: the step stopped at its planning call, and the problem it poses.
  struct Paused {
    StepStart start;
    CatchProblem problem;
  };
  std::optional<Paused> paused;
  bool inside = false;  ///< the ball inside the cup at the last score, before its physics step
  double inside_since = -1.0;
  OutcomeFacts facts;
  TrialResult result;
  Clock::time_point start = Clock::now(), mark = start;
};

/// Samples the ball when due, holds samples through the latency and hands them to the estimator
/// in order; true when there is something new to plan from. `fit` is the estimator's parabola at
/// t when an observer already needed it.
bool Trial::State::sense(double t, const Eigen::Vector3d& ball, std::optional<BallParabola>& fit) {
  bool new_estimate = false;
  if (recorded) {
    new_estimate = sense_recorded(t, ball);
  } else if (config.oracle) {
    new_estimate = mocap.sample_due(t);
    if (new_estimate) mocap.observe(ball, t);  // keeps the sample clock moving
  } else if (config.sensing == "cameras") {
    sense_cameras(t);
  } else if (mocap.sample_due(t)) {
    const double cup_distance = (ball - world.link_frame(cup_link).translation()).norm();
    if (auto obs = mocap.observe(ball, t, cup_distance)) {
      in_flight.push_back(*obs);
      if (observer != nullptr) observer->observation(*obs);
    }
  }
  while (!in_flight.empty() && in_flight.front().t_available <= t + 1e-12) {
    const MocapObservation obs = in_flight.front();
    in_flight.erase(in_flight.begin());
    fit.reset();
    const bool accepted = estimator.observe(obs.t_measured, obs.p_W, obs.sigma) == ObserveStatus::Accepted;
    if (accepted && observer != nullptr && estimator.has_state()) {
      if (estimator.has_fit()) fit = estimator.fit(t);
      observer->estimate(t, estimator, fit ? &*fit : nullptr);
    }
    new_estimate = accepted || new_estimate;
  }
  return new_estimate;
}

void Trial::State::enqueue(const MocapObservation& obs) {
  const auto later = std::upper_bound(in_flight.begin(), in_flight.end(), obs.t_available,
                                      [](double t, const MocapObservation& o) { return t < o.t_available; });
  in_flight.insert(later, obs);
  if (observer != nullptr) observer->observation(obs);
}

void Trial::State::sense_cameras(double t) {
  // This step's detections: a depth camera's as it is, colour-only cameras' triangulated when two
  // or more saw the ball (each from its apparent size otherwise), all fused into one observation.
  std::vector<PointEstimate> seen, colour_only;
  std::vector<BallRay> rays;
  double stamp = t, available = t;
  for (std::size_t k = 0; k < config.cameras.size(); ++k) {
    const CameraParams& camera = config.cameras[k];
    long& n = camera_frames[k];
    const double tick = static_cast<double>(n) / camera.rate_hz;
    // An exposure integrates the control steps from `exposure` before the frame's tick to it.
    if (t + 1e-9 < tick - camera.exposure) continue;
    const Eigen::Isometry3d X_WP = camera_links[k] < 0 ? Eigen::Isometry3d::Identity() : world.link_frame(camera_links[k]);
    Eigen::Isometry3d X_WC = X_WP * camera.mount();
    CameraFrame frame = camera_renderer->render(camera, X_WC, world);
    double frame_t = t;
    if (camera.exposure > 0.0) {
      Exposure& e = exposures[k];
      if (e.sum.empty()) e.sum.assign(frame.rgb.size(), 0);
      for (std::size_t i = 0; i < frame.rgb.size(); ++i) e.sum[i] += frame.rgb[i];
      e.times.push_back(t);
      e.poses.push_back(X_WC);
      if (t + 1e-9 < tick) continue;
      // The average of the sub-frames, stamped at their middle as a RealSense stamps a frame at
      // the middle of its exposure; the camera where it was then.
      const auto m = static_cast<std::uint32_t>(e.times.size());
      for (std::size_t i = 0; i < frame.rgb.size(); ++i) frame.rgb[i] = static_cast<std::uint8_t>((e.sum[i] + m / 2) / m);
      frame_t = 0.0;
      for (const double ti : e.times) frame_t += ti / m;
      X_WC = e.poses[m / 2];
      e.sum.clear();
      e.times.clear();
      e.poses.clear();
    }
    n = static_cast<long>(std::floor(t * camera.rate_hz + 1e-9)) + 1;  // frames skipped are not taken
    // Frame n of camera k draws its own stream: its noise does not depend on the other cameras.
    Rng rng(config.seed, config.index, kCameraStreams + (static_cast<std::uint64_t>(k) << 40) + static_cast<std::uint64_t>(n));
    add_camera_noise(camera, frame, rng);
    BallColour colour;
    colour.radius = config.world.ball.radius;
    const std::optional<BallDetection> d = detect_ball(camera, frame, colour);
    if (observer != nullptr) observer->camera_frame(k, frame_t, X_WC, frame, d ? &*d : nullptr, world);
    if (!d) continue;
    available = std::max(available, frame_t + camera.latency);  // the latency counts from mid-exposure
    stamp = std::min(stamp, frame_t);
    (camera.depth ? seen : colour_only).push_back({X_WC * d->p_C, d->sigma});
    if (!camera.depth) rays.push_back(ball_ray(camera, X_WC, *d));
  }
  if (const std::optional<PointEstimate> met = triangulate(rays)) seen.push_back(*met);
  else seen.insert(seen.end(), colour_only.begin(), colour_only.end());
  if (seen.empty()) return;
  const PointEstimate p = seen.size() == 1 ? seen.front() : fuse(seen);
  enqueue(MocapObservation{stamp, available, p.p, p.sigma});
}

bool Trial::State::sense_recorded(double t, const Eigen::Vector3d& ball) {
  bool due = false;
  double cup_distance = -1.0;  // the cup's pose is costly: found once a sample needs it
  for (; next_recorded < recorded->t.size() && recorded->t[next_recorded] <= t + 1e-9; ++next_recorded) {
    due = true;
    if (config.oracle) continue;
    if (cup_distance < 0.0) cup_distance = (ball - world.link_frame(cup_link).translation()).norm();
    const double stamp = recorded->t[next_recorded];
    const Eigen::Vector3d& p = recorded->p_W[next_recorded];
    std::optional<MocapObservation> obs;
    if (config.recorded_sensing_errors) obs = mocap.observe_recorded(p, stamp, cup_distance);
    else obs = MocapObservation{stamp, stamp + config.mocap.latency, p};
    if (obs) {
      in_flight.push_back(*obs);
      if (observer != nullptr) observer->observation(*obs);
    }
  }
  return due;
}

void Trial::State::fly_recorded(double t) {
  if (!path || ball_free) return;
  Eigen::Vector3d p, v;
  path->state(t, p, v);
  world.set_ball_state(p, v, config.world.ball.spin);
}

/// The references at time t: the active plan's, or the start pose held.
void Trial::State::reference(double t, JointVector& q_ref, JointVector& qd_ref) const {
  q_ref = q_hold;
  qd_ref = JointVector::Zero();
  JointVector qdd_ref;
  if (active) active->trajectory.sample(t - active->t_start, q_ref, qd_ref, qdd_ref);
}

/// At most one plan in computation at a time, posed from the state the references will be in
/// when the plan takes over after its modelled latency, with the ball as predicted for then: the
/// new references continue the old ones in position and velocity, so the hand-over keeps every
/// joint within its limits.
bool Trial::State::pose_problem(double t, const Eigen::Vector3d& ball, const std::optional<BallParabola>& fit,
                                CatchProblem& problem) {
  const BallParabola now = config.oracle && path ? path->future(t)
                           : config.oracle        ? BallParabola::ballistic(ball, world.ball_velocity())
                           : fit                  ? *fit
                                                  : estimator.fit(t);
  problem.ball = now.shifted(config.plan_latency);
  problem.impact_speed_max = impact_speed_max;
  if (!problem.ball.a0.allFinite() || !problem.ball.a1.allFinite() || !problem.ball.a2.allFinite()) {
    facts.numerical_failure = true;  // the estimate, not the input, stopped being finite
    return false;
  }
  reference(t + config.plan_latency, problem.q0, problem.qd0);
  return true;
}

void Trial::State::take_plan(double t, const CatchProblem& problem, const PlanResult& plan) {
  const double t_start = t + config.plan_latency;
  const double t_active =
      config.measured_plan_latency ? std::max(t_start, t + 1e-3 * plan.stats.compute_ms) : t_start;
  result.plan_ms.push_back(plan.stats.compute_ms);
  bool accepted = false;
  if (plan.status == PlanStatus::Success) {
    const CatchTrajectoryResult traj = plan_catch_trajectory(model, problem.q0, problem.qd0, plan.q_f, plan.t_f,
                                                             plan.matched ? &plan.match.qd_f : nullptr, plan.softness);
    if (traj.status == RampStatus::Ok) {
      facts.plans = ++result.plans;
      accepted = true;
      pending = ActivePlan{traj.trajectory, t_start, t_active, t_start + plan.t_f, plan.cost,
                           plan.matched ? plan.match.share : -1.0};
    } else {
      ++result.plan_failures;
    }
  } else {
    ++result.plan_failures;
  }
  if (observer != nullptr) observer->plan(t, plan, accepted, t_start);
}

/// The active plan's references (or the start pose held), the controller on the joint state as it
/// sees it (the base through odometry when configured), and the motor commands; the tracking
/// error, limits and record are of the true state.
void Trial::State::control(double t, const JointVector& q, const JointVector& qd, const Eigen::Vector3d& ball,
                           JointVector& q_ref, const JointVector* action) {
  JointVector qd_ref;
  reference(t, q_ref, qd_ref);
  result.max_tracking_error = std::max(result.max_tracking_error, (q - q_ref).head<kArmDof>().cwiseAbs().maxCoeff());
  ControlInput in;
  in.t = t;
  in.dt = config.world.dt;
  in.q_ref = q_ref;
  in.qd_ref = qd_ref;
  in.q = q;
  in.qd = qd;
  odometry.measure(in.q, in.qd, config.world.dt);
  q_seen = in.q;
  qd_seen = in.qd;
  if (estimator.has_state()) {
    in.ball_estimated = true;
    in.ball_t = estimator.state().t;
    in.ball_p = estimator.state().p_W;
    in.ball_v = estimator.state().v_W;
  }
  in.context = this;
  JointVector wanted;
  if (action != nullptr) {
    for (int i = 0; i < kDof; ++i) wanted[i] = std::clamp((*action)[i], -model.limits(i).qd_max, model.limits(i).qd_max);
  } else {
    wanted = controller->command(in);
  }
  const JointVector cmd = actuation.apply(step, wanted);
  world.command_velocities(cmd);
  if (observer != nullptr) observer->step(step, {t, ball, world.ball_velocity(), q, qd, q_ref, qd_ref, cmd}, world);
  measure_limits(qd);
}

/// The measured joint speeds, and accelerations over the window, against each joint's limits. A
/// window in which the ball struck the robot is left out: the impact's impulse is the ball's
/// doing, not the robot's motion (a 57 g ball at 6 m/s changes the elbow's speed by ~0.03 rad/s
/// in one step, 0.4 of its acceleration limit over 10 ms, and 4 % of its speed limit when the
/// joint was already at it). So is the motors' recovery from it, while a motor is at its effort
/// limit (a lab catch's knock: three steps), but for no longer than a window.
void Trial::State::measure_limits(const JointVector& qd) {
  const std::size_t n = qd_history.size();
  // The window's first velocity too must come after the impact and the motors' recovery: at
  // least the step after the impact's, as before the recovery was measured.
  const long recovered = last_ball_contact + (motors_recovered < 0 ? window_steps
                                                                    : std::min(motors_recovered - last_ball_contact, window_steps));
  const bool struck = last_ball_contact >= 0 && step - window_steps <= std::max(last_ball_contact + 2, recovered);
  const JointVector* past =
      step >= window_steps && !struck ? &qd_history[static_cast<std::size_t>(step - window_steps) % n] : nullptr;
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& l = model.limits(i);
    if (!struck) result.max_qd_ratio = std::max(result.max_qd_ratio, std::abs(qd[i]) / l.qd_max);
    if (past != nullptr) {
      const double qdd = (qd[i] - (*past)[i]) / (static_cast<double>(window_steps) * config.world.dt);
      result.max_qdd_ratio = std::max(result.max_qdd_ratio, std::abs(qdd) / l.qdd_max);
    }
  }
  qd_history[static_cast<std::size_t>(step) % n] = qd;
}

/// The outcome's facts on the state before the physics step; true once the ball has been held.
bool Trial::State::score(double t, const JointVector& q, const JointVector& q_ref, const Eigen::Vector3d& ball) {
  const Eigen::Vector3d p_catch = forward_kinematics(model, q).p_WE;
  const double d = (ball - p_catch).norm();
  if (d < facts.closest_distance) {
    facts.closest_distance = result.closest_distance = d;
    result.closest_time = t;
  }
  facts.closest_to_reference =
      std::min(facts.closest_to_reference, (ball - forward_kinematics(model, q_ref).p_WE).norm());
  inside = config.cup.shape.inside(world.link_frame(cup_link).inverse() * ball);
  if (!inside) {
    inside_since = -1.0;
    return false;
  }
  if (inside_since < 0.0) inside_since = t;
  facts.was_inside = true;
  if (t - inside_since < config.hold_time) return false;
  facts.held = true;
  result.end_time = t;
  return true;
}

/// One physics step; false when the trial ends with it (a non-finite state, the ball on the floor).
bool Trial::State::physics() {
  world.step();
  ++result.timing.steps;
  result.timing.physics_steps += world.last_substeps();
  lap(mark, result.timing.physics);
  if (!world.state_finite()) {
    facts.numerical_failure = true;
    return false;
  }
  const BallContacts& contacts = world.ball_contacts();
  if (observer != nullptr)
    for (const BallImpact& impact : contacts.impacts) observer->contact(impact);
  if (contacts.robot || contacts.robot_impulse) {
    last_ball_contact = step;
    motors_recovered = -1;
    ball_free = true;
  }
  if (last_ball_contact >= 0 && motors_recovered < 0 && !world.last_step_at_effort_limit()) motors_recovered = step;
  if (contacts.robot && contacts.robot_link == cup_link && !inside) facts.hit_cup_outside = true;
  bool struck_cup = false;
  for (const BallImpact& impact : contacts.impacts) {
    if (impact.link != cup_link) continue;
    struck_cup = true;
    if (result.impact_speed < 0.0) result.impact_speed = impact.speed;
    result.impact_impulse = std::max(result.impact_impulse, impact.impulse);
  }
  if (struck_cup) {
    const JointVector effort = world.last_peak_efforts();
    result.impact_wrist_torque = std::max(result.impact_wrist_torque, effort.segment<3>(3).maxCoeff());
    // Soft hands from the ball's first impact inside the cup, if that comes before the planned
    // catch: no further plan, and the stop from the references there.
    if (active && inside && active->trajectory.softness > 0.0) {
      active->trajectory.stop_at(world.time() - active->t_start, model);
      active->t_catch = std::min(active->t_catch, world.time());
      pending.reset();
    }
  }
  result.end_time = world.time();
  lap(mark, result.timing.control);
  return !contacts.floor;
}

void Trial::State::finish() {
  done = true;
  result.timing.total = std::chrono::duration<double>(Clock::now() - start).count();
  result.outcome = classify_outcome(facts, config.cup.shape);
  result.closest_distance = facts.closest_distance;
  if (!result.plan_ms.empty()) {
    double sum = 0.0;
    for (double ms : result.plan_ms) {
      sum += ms;
      result.max_plan_ms = std::max(result.max_plan_ms, ms);
      result.slow_plans += ms > 1e3 * config.plan_latency;
    }
    result.mean_plan_ms = sum / static_cast<double>(result.plan_ms.size());
  }
  if (observer != nullptr) observer->finish(result);
}

Trial::Trial(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
             const Throw& ball_throw, TrialObserver* observer, CameraRenderer* cameras) {
  config.validate();
  if (!ball_throw.p.allFinite() || !ball_throw.v.allFinite())
    throw InputError("trial: the throw's release state must be finite");
  s_ = std::make_unique<State>(model, description, config, observer, cameras);
  s_->world.set_robot_state(model.q_start, JointVector::Zero());
  s_->world.set_ball_state(ball_throw.p, ball_throw.v, config.world.ball.spin);
  if (config.windup > 0.0 && !config.oracle) {
    // The hand's samples, at the sensor's rate before release: p(t) = p_r + v t + v t^2 / (2 W).
    const double W = config.windup, rate = config.mocap.rate_hz;
    for (long j = static_cast<long>(std::floor(W * rate + 1e-9)); j >= 1; --j) {
      const double t = -static_cast<double>(j) / rate;
      const Eigen::Vector3d p = ball_throw.p + ball_throw.v * t + ball_throw.v * (t * t / (2.0 * W));
      s_->in_flight.push_back(s_->mocap.observe_hand(p, t));
    }
  }
}

Trial::Trial(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
             const RecordedFlight& flight, TrialObserver* observer, CameraRenderer* cameras) {
  config.validate();
  flight.validate("trial: recorded flight");
  if (config.sensing == "cameras")
    throw InputError("trial: sensing \"cameras\" with a recorded throw: its samples are the recording's", "sensing");
  s_ = std::make_unique<State>(model, description, config, observer, cameras);
  s_->recorded = flight;
  s_->path.emplace(flight, kGravity);
  s_->world.set_robot_state(model.q_start, JointVector::Zero());
  s_->fly_recorded(0.0);
}

Trial::~Trial() = default;

bool Trial::step() { return s_->advance(nullptr); }

bool Trial::step(const JointVector& action) {
  if (!action.allFinite()) {
    std::string shown;
    for (int i = 0; i < kDof; ++i) shown += (i ? ", " : "") + format_value(action[i]);
    throw InputError("action: every command must be finite, got [" + shown + "]");
  }
  s_->facts.acted = true;
  return s_->advance(&action);
}

Trial::Observation Trial::observation() const {
  const State& s = *s_;
  Observation o;
  o.t = s.world.time();
  o.q = s.q_seen;
  o.qd = s.qd_seen;
  if (s.estimator.has_state()) {
    o.ball_estimated = true;
    o.ball_t = s.estimator.state().t;
    o.ball_p = s.estimator.state().p_W;
    o.ball_v = s.estimator.state().v_W;
  }
  o.samples = s.samples_taken;
  return o;
}

Trial::Truth Trial::truth() const {
  const State& s = *s_;
  Truth t;
  t.t = s.world.time();
  t.q = s.world.joint_positions();
  t.qd = s.world.joint_velocities();
  t.ball_p = s.world.ball_position();
  t.ball_v = s.world.ball_velocity();
  const EndEffector ee = forward_kinematics(s.model, t.q);
  t.cup_p = ee.p_WE;
  t.cup_n = ee.n_W;
  return t;
}

Trial::State::StepStart Trial::State::begin_step(bool acting) {
  StepStart s;
  s.t = world.time();
  fly_recorded(s.t);
  s.q = world.joint_positions();
  s.qd = world.joint_velocities();
  s.ball = world.ball_position();
  const bool new_estimate = sense(s.t, s.ball, s.fit);
  lap(mark, result.timing.estimation);
  if (new_estimate) ++samples_taken;
  const bool catching = !active || s.t < active->t_catch;
  s.plan_due = !acting && new_estimate && (config.oracle || estimator.has_fit()) && catching && !pending;
  return s;
}

bool Trial::State::end_step(const StepStart& begun, const JointVector* action) {
  if (facts.numerical_failure) {
    finish();
    return false;
  }
  const double t = begun.t;
  if (pending && t >= pending->t_active - 1e-12) {
    active = pending;
    pending.reset();
    result.planned_catch_time = active->t_catch;
    result.cost = active->cost;
    result.match_share = active->match_share;
  }
  lap(mark, result.timing.planning);

  JointVector q_ref;
  control(t, begun.q, begun.qd, begun.ball, q_ref, action);
  const bool held = score(t, begun.q, q_ref, begun.ball);
  lap(mark, result.timing.control);
  if (held || !physics() || ++step > max_steps) {
    finish();
    return false;
  }
  return true;
}

bool Trial::State::advance(const JointVector* action) {
  if (done) return false;
  if (paused) throw InputError("trial: a planning call is pending (step_to_plan): resume() it first");
  const StepStart begun = begin_step(action != nullptr);
  CatchProblem problem;
  if (begun.plan_due && pose_problem(begun.t, begun.ball, begun.fit, problem)) {
    PlanResult plan;
    try {
      plan = planner->plan(problem);
    } catch (const InputError& e) {
      throw InputError("trial: planner " + config.planner + " at t = " + format_value(begun.t) + " s: " + e.what());
    }
    take_plan(begun.t, problem, plan);
  }
  return end_step(begun, action);
}

const CatchProblem* Trial::step_to_plan() {
  State& s = *s_;
  while (!s.paused && !s.done) {
    const State::StepStart start = s.begin_step(false);
    CatchProblem problem;
    if (start.plan_due && s.pose_problem(start.t, start.ball, start.fit, problem)) {
      s.paused = State::Paused{start, problem};
      break;
    }
    s.end_step(start, nullptr);
  }
  return s.paused ? &s.paused->problem : nullptr;
}

bool Trial::resume(const PlanResult& plan) {
  State& s = *s_;
  if (!s.paused) throw InputError("trial: resume() without a pending planning call (step_to_plan first)");
  const std::string problem_with = plan_result_problem(plan);
  if (!problem_with.empty()) throw InputError("trial: the plan resumed with is no catch: " + problem_with);
  const State::Paused p = std::move(*s.paused);
  s.paused.reset();
  s.take_plan(p.start.t, p.problem, plan);
  return s.end_step(p.start, nullptr);
}

Planner& Trial::planner() { return *s_->planner; }

const TrialResult& Trial::run() {
  while (step()) {
  }
  return s_->result;
}

bool Trial::done() const { return s_->done; }
double Trial::time() const { return s_->world.time(); }
const World& Trial::world() const { return s_->world; }
const OutcomeFacts& Trial::facts() const { return s_->facts; }
const TrialResult& Trial::result() const { return s_->result; }

TrialResult run_trial(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
                      const Throw& ball_throw, TrialObserver* observer, CameraRenderer* cameras) {
  Trial trial(model, description, config, ball_throw, observer, cameras);
  return trial.run();
}

TrialResult run_trial(const RobotModel& model, const RobotDescription& description, const TrialConfig& config,
                      const RecordedFlight& flight, TrialObserver* observer, CameraRenderer* cameras) {
  Trial trial(model, description, config, flight, observer, cameras);
  return trial.run();
}

}  // namespace catchsim
