#include "scenario_flags.hpp"

#include "catchsim/sim/trial.hpp"
#include "catchsim/sim/surfaces.hpp"

#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <tuple>

namespace catchsim::app {
namespace {

/// A number flag and the scenario field it sets.
struct NumberFlag {
  const char* name;
  const char* path;  ///< of the field in the trial configuration, as validation names it
  const char* heading;
  const char* help;
  double& (*field)(Scenario&);
  const char* shown = nullptr;  ///< the default to show, where it is not the default scenario's number
};

const NumberFlag kNumbers[] = {
    {"--noise", "mocap.noise_sigma", "Motion capture", "position noise sigma, m (the estimator assumes it unless --estimator-noise)",
     [](Scenario& s) -> double& { return s.trial.mocap.noise_sigma; }},
    {"--rate", "mocap.rate_hz", "Motion capture", "sample rate, Hz", [](Scenario& s) -> double& { return s.trial.mocap.rate_hz; }},
    {"--latency", "mocap.latency", "Motion capture", "delay from measurement to availability, s",
     [](Scenario& s) -> double& { return s.trial.mocap.latency; }},
    {"--dropout", "mocap.dropout", "Motion capture", "probability that a sample is lost",
     [](Scenario& s) -> double& { return s.trial.mocap.dropout; }},
    {"--dropout-burst", "mocap.dropout_burst", "Motion capture",
     "mean length of a run of lost samples (occlusion); 0: independent",
     [](Scenario& s) -> double& { return s.trial.mocap.dropout_burst; }},
    {"--outliers", "mocap.outlier_rate", "Motion capture", "probability that a sample is a ghost marker",
     [](Scenario& s) -> double& { return s.trial.mocap.outlier_rate; }},
    {"--outlier-distance", "mocap.outlier_distance", "Motion capture", "how far a ghost marker is from the ball, m",
     [](Scenario& s) -> double& { return s.trial.mocap.outlier_distance; }},
    {"--timestamp-jitter", "mocap.timestamp_jitter", "Motion capture",
     "std of the error of each sample's time stamp, s (at most a tenth of the period)",
     [](Scenario& s) -> double& { return s.trial.mocap.timestamp_jitter; }},
    {"--occlusion-release", "mocap.occlusion_after_release", "Motion capture",
     "samples are lost for this long after release (the thrower's hand), s",
     [](Scenario& s) -> double& { return s.trial.mocap.occlusion_after_release; }},
    {"--occlusion-cup", "mocap.occlusion_near_cup", "Motion capture",
     "samples are lost while the ball is this close to the cup, m",
     [](Scenario& s) -> double& { return s.trial.mocap.occlusion_near_cup; }},
    {"--windup", "windup", "Motion capture",
     "the motion capture sees the ball in the thrower's hand for this long before release, s",
     [](Scenario& s) -> double& { return s.trial.windup; }},
    {"--estimator-gate", "estimator.gate", "Estimator",
     "refuse observations beyond this squared Mahalanobis distance (16.27: chi-square 99.9 %); 0: none",
     [](Scenario& s) -> double& { return s.trial.estimator.gate; }},
    {"--estimator-noise", "estimator.noise_sigma", "Estimator", "the measurement noise sigma the estimator assumes, m",
     [](Scenario& s) -> double& { return s.trial.estimator.noise_sigma; }},
    {"--odometry-scale", "odometry.scale_error", "Base",
     "the controller sees the base through wheel odometry with this relative distance error (0: the motion capture's truth)",
     [](Scenario& s) -> double& { return s.trial.odometry.scale_error; }},
    {"--odometry-slip", "odometry.slip_sigma", "Base",
     "odometry's random walk from wheel slip, m per square root of the metre driven",
     [](Scenario& s) -> double& { return s.trial.odometry.slip_sigma; }},
    {"--dt", "world.dt", "Physics", "control step, s (the physics steps divide it)",
     [](Scenario& s) -> double& { return s.trial.world.dt; }},
    {"--physics-dt", "world.contact.physics_dt", "Physics", "physics step far from the robot, s",
     [](Scenario& s) -> double& { return s.trial.world.contact.physics_dt; }},
    {"--finest-physics-dt", "world.contact.finest_physics_dt", "Physics",
     "finest physics step, taken while the ball is near the robot, s",
     [](Scenario& s) -> double& { return s.trial.world.contact.finest_physics_dt; }},
    {"--penetration-budget", "world.contact.penetration_budget", "Physics",
     "how far the ball may move against a link in one physics step near the robot, m",
     [](Scenario& s) -> double& { return s.trial.world.contact.penetration_budget; }},
    {"--max-time", "max_time", "Physics", "simulated time limit after release, s",
     [](Scenario& s) -> double& { return s.trial.max_time; }},
    {"--hold-time", "hold_time", "Physics", "the ball must stay in the cup this long to count as caught, s",
     [](Scenario& s) -> double& { return s.trial.hold_time; }},
    {"--plan-latency", "plan_latency", "Planning", "modelled planning time before a plan drives the robot, s",
     [](Scenario& s) -> double& { return s.trial.plan_latency; }},
    {"--arm-rate", "actuation.arm.rate_hz", "Actuation",
     "the arm's interface rate, Hz (UR CB-series 125, e-Series 500; 0: every control step)",
     [](Scenario& s) -> double& { return s.trial.actuation.arm.rate_hz; }},
    {"--arm-lag", "actuation.arm.time_constant", "Actuation", "time constant of the arm joints' velocity response, s",
     [](Scenario& s) -> double& { return s.trial.actuation.arm.time_constant; }},
    {"--arm-accel-cap", "actuation.arm.acceleration_cap", "Actuation",
     "the arm's commanded acceleration limit (speedj's a), rad/s^2; 0: none",
     [](Scenario& s) -> double& { return s.trial.actuation.arm.acceleration_cap; }},
    {"--base-rate", "actuation.base.rate_hz", "Actuation", "the base's command rate, Hz (0: every control step)",
     [](Scenario& s) -> double& { return s.trial.actuation.base.rate_hz; }},
    {"--base-lag", "actuation.base.time_constant", "Actuation", "time constant of the base's velocity loop, s",
     [](Scenario& s) -> double& { return s.trial.actuation.base.time_constant; }},
    {"--base-accel-cap", "actuation.base.acceleration_cap", "Actuation",
     "the base's commanded acceleration limit, m/s^2; 0: none",
     [](Scenario& s) -> double& { return s.trial.actuation.base.acceleration_cap; }},
    {"--base-speed-cap", "actuation.base.velocity_cap", "Actuation",
     "the base drive's velocity limit, m/s (Ridgeback 1.1); 0: none",
     [](Scenario& s) -> double& { return s.trial.actuation.base.velocity_cap; }},
    {"--cup-restitution", "cup.surface.restitution", "Cup",
     "the ball's restitution on the cup at the pair's reference speed",
     [](Scenario& s) -> double& { return s.trial.cup.surface.restitution; }, "the pair's"},
    {"--cup-friction", "cup.surface.friction", "Cup", "the ball's friction on the cup",
     [](Scenario& s) -> double& { return s.trial.cup.surface.friction; }, "the pair's"},
};

}  // namespace

std::vector<double> parse_numbers(const std::string& flag, const std::string& text, int n, const std::string& layout) {
  std::vector<double> v;
  std::size_t start = 0;
  for (int i = 0; i < n; ++i) {
    const std::size_t comma = text.find(',', start);
    const std::string cell = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    v.push_back(std::strtod(cell.c_str(), &end));
    if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v.back()))
      throw InputError(flag + ": value " + std::to_string(i + 1) + " '" + cell + "' is not a finite number (expected " +
                       layout + ")");
    if ((comma == std::string::npos) != (i == n - 1))
      throw InputError(flag + ": expected " + std::to_string(n) + " comma-separated values, got '" + text + "'");
    start = comma + 1;
  }
  return v;
}

ScenarioFlags::ScenarioFlags(const Context& context, const std::string& distribution)
    : context_(context),
      robot_(context.assets + "/robot/ur10_ridgeback.json"),
      urdf_(context.assets + "/robot/ur10_ridgeback.urdf"),
      links_(context.assets + "/robot/links.json"),
      ball_("tennis"),
      cup_("lined_cup"),
      pairs_(context.assets + "/contact/pairs.json"),
      distribution_(distribution) {
  Scenario s;
  for (const NumberFlag& f : kNumbers) numbers_[f.name] = f.field(s);
}

void ScenarioFlags::define(Options& o, unsigned groups) {
  groups_ = groups;
  if (groups & (kRobot | kSimulation))
    o.option("--robot", robot_, "the robot's kinematic model (JSON); CATCHSIM_ASSETS moves the assets")
        .shown_default("ASSETS/robot/ur10_ridgeback.json")
        .group("Robot");
  if (groups & kDistribution) {
    o.option("--distribution", distribution_, "throw distribution: a name under assets/throws/ or a file").group("Throws");
    o.option("--seed", seed_, "seed of the throws (and of the sensor noise)").group("Throws");
  }
  if (!(groups & kSimulation)) return;
  o.option("--profile", profile_, "ideal (the paper's idealised world), lab (the real set-up as published; docs/explanation/simulator.md), or "
                                  "a scenario file: the defaults, then it, then --config, then the flags")
      .group("Scenario");
  o.option("--config", config_, "a scenario file (JSON; a campaign's manifest.json is one), or its JSON itself ({...}): the defaults, "
                                "then it, then the flags")
      .group("Scenario");
  o.option("--urdf", urdf_, "the robot's URDF, for the physics").shown_default("ASSETS/robot/ur10_ridgeback.urdf").group("Robot");
  o.option("--links", links_, "the robot's physical data (masses, effort limits, shapes)")
      .shown_default("ASSETS/robot/links.json")
      .group("Robot");
  o.option("--ball", ball_, "the ball: a name under assets/balls/ (tennis, table_tennis, lacrosse) or a file").group("Ball");
  o.option("--cup", cup_, "the cup: a name under assets/cups/ (lined_cup, bottle_bottom, bottle_top) or a file")
      .group("Cup");
  o.option("--pairs", pairs_, "the contact pair table: how each ball meets each surface material")
      .shown_default("ASSETS/contact/pairs.json")
      .group("Cup");
  o.flag("--drag", drag_, "quadratic air drag on the ball (overrides the ball file)").group("Ball");
  o.option("--spin", spin_, "the ball's spin at release wx,wy,wz, rad/s in the world; with the Magnus force on")
      .shown_default("0,0,0")
      .group("Ball");
  o.option("--mocap-bias", bias_, "calibration error bx,by,bz added to every sample, m").shown_default("0,0,0").group("Motion capture");
  o.option("--estimator", estimator_, "ball model: parabola (the paper's fit over the last 30 states) or drag (EKF "
                                      "with air drag, parabola fitted to the predicted flight)")
      .choices({"parabola", "drag"})
      .group("Estimator");
  o.flag("--recorded-sensing-errors", recorded_errors_,
         "recorded throws: add the motion capture's noise, bias, dropouts, ghosts, stamp jitter and occlusion to the "
         "recorded samples (its latency applies anyway)")
      .group("Motion capture");
  for (const NumberFlag& f : kNumbers) {
    auto& option = o.option(f.name, numbers_[f.name], f.help).group(f.heading);
    if (f.shown != nullptr) option.shown_default(f.shown);
  }
}

Scenario ScenarioFlags::defaults() const {
  Scenario s;
  s.inputs.robot.path = robot_;
  s.inputs.urdf.path = urdf_;
  s.inputs.links.path = links_;
  s.inputs.ball.path = find_named_asset(context_.assets, "balls", ball_, "ball");
  s.inputs.cup.path = find_named_asset(context_.assets, "cups", cup_, "cup");
  s.inputs.pairs.path = pairs_;
  s.campaign.distribution = distribution_;
  return s;
}

void ScenarioFlags::read_config(Scenario& s) const {
  // A scenario may name the ball and the cup as the flags do (a profile does).
  auto named_inputs = [&](const std::string& where) {
    for (auto [file, folder, what] : {std::tuple{&s.inputs.ball, "balls", "ball"}, std::tuple{&s.inputs.cup, "cups", "cup"}}) {
      try {
        file->path = find_named_asset(context_.assets, folder, file->path, what);
      } catch (const InputError& e) {
        throw InputError(where + ": inputs." + what + ".path: " + e.what());
      }
    }
  };
  if (!profile_.empty()) {
    const bool named = profile_ == "ideal" || profile_ == "lab";
    if (!named && profile_.find('/') == std::string::npos && profile_.find(".json") == std::string::npos)
      throw InputError("--profile: '" + profile_ + "' is neither ideal, lab nor a .json file");
    const std::string path = named ? context_.assets + "/profiles/" + profile_ + ".json" : profile_;
    read_scenario(path, s);
    named_inputs(path);
  }
  if (config_.empty()) return;
  if (inline_config())
    fields::from_json(config_, "--config", s, fields::Mode::Overrides);
  else
    read_scenario(config_, s);
  named_inputs(inline_config() ? "--config" : config_);
}

bool ScenarioFlags::inline_config() const { return !config_.empty() && config_.front() == '{'; }

void ScenarioFlags::apply_paths(const Options& o, Scenario& s) const {
  auto path = [&](const char* flag, const std::string& value, InputFile& file) {
    if (!o.given(flag)) return;
    file.path = value;
    file.hash.clear();  // another file than the configuration's: nothing to hold it to
  };
  if (groups_ & (kRobot | kSimulation)) path("--robot", robot_, s.inputs.robot);
  if (groups_ & kSimulation) {
    path("--urdf", urdf_, s.inputs.urdf);
    path("--links", links_, s.inputs.links);
    auto named = [&](const char* flag, const std::string& value, const char* folder, const char* what, InputFile& file) {
      if (!o.given(flag)) return;
      try {
        path(flag, find_named_asset(context_.assets, folder, value, what), file);
      } catch (const InputError& e) {
        throw InputError(std::string(flag) + ": " + e.what());
      }
    };
    named("--ball", ball_, "balls", "ball", s.inputs.ball);
    named("--cup", cup_, "cups", "cup", s.inputs.cup);
    path("--pairs", pairs_, s.inputs.pairs);
  }
  if (groups_ & kDistribution) {
    if (o.given("--distribution")) {
      s.campaign.distribution = distribution_;
      s.inputs.distribution = {};
    }
    if (o.given("--seed")) s.campaign.seed = seed_;
  }
}

void ScenarioFlags::apply_values(const Options& o, Scenario& s) const {
  if (!(groups_ & kSimulation)) return;
  for (const NumberFlag& f : kNumbers)
    if (o.given(f.name)) f.field(s) = numbers_.at(f.name);
  if (o.given("--noise") && !o.given("--estimator-noise")) s.trial.estimator_assumes_mocap_noise();
  if (o.given("--mocap-bias")) {
    const std::vector<double> b = parse_numbers("--mocap-bias", bias_, 3, "x,y,z");
    s.trial.mocap.bias_W = Eigen::Vector3d(b[0], b[1], b[2]);
  }
  if (o.given("--estimator")) s.trial.estimator.model = estimator_ == "drag" ? BallModel::Drag : BallModel::Parabola;
  if (drag_) s.trial.world.ball.drag = true;
  if (recorded_errors_) s.trial.recorded_sensing_errors = true;
  if (o.given("--spin")) {
    const std::vector<double> w = parse_numbers("--spin", spin_, 3, "x,y,z");
    s.trial.world.ball.spin = Eigen::Vector3d(w[0], w[1], w[2]);
    s.trial.world.ball.magnus = true;
  }
}

ScenarioFlags::Setup ScenarioFlags::resolve(const Options& o) const {
  Setup setup;
  Scenario& s = setup.scenario;
  s = defaults();
  read_config(s);
  apply_paths(o, s);
  setup.model = load_robot_model(s.inputs.robot.path);
  if (groups_ & kSimulation) {
    // The asset files first, then what the configuration says over them, then the flags.
    Scenario base = defaults();
    base.inputs = s.inputs;
    base.trial.world.ball = load_ball_params(s.inputs.ball.path);
    base.trial.cup = load_cup(s.inputs.cup.path);
    read_config(base);
    apply_paths(o, base);
    // The pairs of the materials now chosen, then any pair values the configuration sets.
    resolve_surfaces(load_pair_table(s.inputs.pairs.path), base.trial.world, base.trial.cup);
    read_config(base);
    s = base;
    setup.description = load_robot_description(s.inputs.urdf.path);
  }
  apply_values(o, s);
  try {
    s.trial.validate();
  } catch (const InputError& e) {
    // Name the flag when a value given on the command line is the one refused.
    const std::string what = e.what();
    auto names = [&](const std::string& path) {
      const std::size_t at = what.find(path + ":");
      return at != std::string::npos && (at == 0 || what[at - 1] == ' ');
    };
    for (const NumberFlag& f : kNumbers)
      if (o.given(f.name) && names(f.path)) throw InputError(std::string(f.name) + ": " + what);
    if (o.given("--mocap-bias") && what.find(" mocap.bias[") != std::string::npos)
      throw InputError("--mocap-bias: " + what);
    if (o.given("--spin") && what.find(" world.ball.spin[") != std::string::npos) throw InputError("--spin: " + what);
    throw;
  }
  return setup;
}

ThrowDistribution ScenarioFlags::distribution(Setup& setup) const {
  ThrowDistribution d = find_throw_distribution(context_.assets, setup.scenario.campaign.distribution, setup.model);
  // campaign.distribution chooses the throws; a configuration whose inputs name another file (a
  // manifest edited by hand) would otherwise be run from the one it does not name, silently.
  InputFile& named = setup.scenario.inputs.distribution;
  std::error_code ec_named, ec_source;
  if (!named.path.empty() && std::filesystem::weakly_canonical(named.path, ec_named) !=
                                 std::filesystem::weakly_canonical(d.source, ec_source))
    throw InputError((inline_config() ? std::string("--config") : config_.empty() ? profile_ : config_) +
                     ": inputs.distribution.path: " +
                     shown_path(named.path) + " is not the file campaign.distribution " +
                     fields::shown_text(setup.scenario.campaign.distribution) + " names (" + shown_path(d.source) + ")");
  named.path = d.source;
  return d;
}

void ScenarioFlags::hash_inputs(Setup& setup) const {
  Scenario& s = setup.scenario;
  const InputFiles now =
      catchsim::hash_inputs(s.inputs.robot.path, s.inputs.urdf.path, s.inputs.links.path, s.inputs.ball.path,
                            s.inputs.cup.path, s.inputs.pairs.path, s.inputs.distribution.path, setup.description);
  check_inputs_unchanged(s.inputs, now, inline_config() ? "--config" : config_);
  s.inputs = now;
}

}  // namespace catchsim::app
