#include "scenario_flags.hpp"

#include "catchsim/planners/plugin.hpp"
#include "catchsim/robot/kinematics.hpp"
#include "catchsim/sim/camera.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/sim/surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <stdexcept>
#include <tuple>

namespace catchsim::app {
namespace {

/// A number flag and the trial field it sets, by its path in the field list: the flag sets it
/// through TrialConfig::set_fields, as --set, a sweep's --param and a scenario file do.
struct NumberFlag {
  const char* name;
  const char* path;
  const char* heading;
  const char* help;
  const char* shown = nullptr;  ///< the default to show, where it is not the default scenario's number
};

/// A number for a field patch; a flag's value may be inf or nan, which JSON cannot hold.
std::string number_json(const std::string& flag, double v) {
  if (!std::isfinite(v)) throw InputError(flag + ": must be finite, got " + format_value(v));
  return format_value(v);  // the shortest text that reads back to v, valid JSON
}

const NumberFlag kNumbers[] = {
    {"--noise", "mocap.noise_sigma", "Motion capture", "position noise sigma, m (the estimator assumes it unless --estimator-noise)"},
    {"--rate", "mocap.rate_hz", "Motion capture", "sample rate, Hz"},
    {"--latency", "mocap.latency", "Motion capture", "delay from measurement to availability, s"},
    {"--dropout", "mocap.dropout", "Motion capture", "probability that a sample is lost"},
    {"--dropout-burst", "mocap.dropout_burst", "Motion capture",
     "mean length of a run of lost samples (occlusion); 0: independent"},
    {"--outliers", "mocap.outlier_rate", "Motion capture", "probability that a sample is a ghost marker"},
    {"--outlier-distance", "mocap.outlier_distance", "Motion capture", "how far a ghost marker is from the ball, m"},
    {"--timestamp-jitter", "mocap.timestamp_jitter", "Motion capture",
     "std of the error of each sample's time stamp, s (at most a tenth of the period)"},
    {"--occlusion-release", "mocap.occlusion_after_release", "Motion capture",
     "samples are lost for this long after release (the thrower's hand), s"},
    {"--occlusion-cup", "mocap.occlusion_near_cup", "Motion capture",
     "samples are lost while the ball is this close to the cup, m"},
    {"--windup", "windup", "Motion capture",
     "the motion capture sees the ball in the thrower's hand for this long before release, s"},
    {"--estimator-gate", "estimator.gate", "Estimator",
     "refuse observations beyond this squared Mahalanobis distance (16.27: chi-square 99.9 %); 0: none"},
    {"--estimator-noise", "estimator.noise_sigma", "Estimator", "the measurement noise sigma the estimator assumes, m"},
    {"--odometry-scale", "odometry.scale_error", "Base",
     "the controller sees the base through wheel odometry with this relative distance error (0: the motion capture's truth)"},
    {"--odometry-slip", "odometry.slip_sigma", "Base",
     "odometry's random walk from wheel slip, m per square root of the metre driven"},
    {"--dt", "world.dt", "Physics", "control step, s (the physics steps divide it)"},
    {"--physics-dt", "world.contact.physics_dt", "Physics", "physics step far from the robot, s"},
    {"--finest-physics-dt", "world.contact.finest_physics_dt", "Physics",
     "finest physics step, taken while the ball is near the robot, s"},
    {"--penetration-budget", "world.contact.penetration_budget", "Physics",
     "how far the ball may move against a link in one physics step near the robot, m"},
    {"--max-time", "max_time", "Physics", "simulated time limit after release, s"},
    {"--hold-time", "hold_time", "Physics", "the ball must stay in the cup this long to count as caught, s"},
    {"--plan-latency", "plan_latency", "Planning", "modelled planning time before a plan drives the robot, s"},
    {"--arm-rate", "actuation.arm.rate_hz", "Actuation",
     "the arm's interface rate, Hz (UR CB-series 125, e-Series 500; 0: every control step)"},
    {"--arm-lag", "actuation.arm.time_constant", "Actuation", "time constant of the arm joints' velocity response, s"},
    {"--arm-accel-cap", "actuation.arm.acceleration_cap", "Actuation",
     "the arm's commanded acceleration limit (speedj's a), rad/s^2; 0: none"},
    {"--base-rate", "actuation.base.rate_hz", "Actuation", "the base's command rate, Hz (0: every control step)"},
    {"--base-lag", "actuation.base.time_constant", "Actuation", "time constant of the base's velocity loop, s"},
    {"--base-accel-cap", "actuation.base.acceleration_cap", "Actuation",
     "the base's commanded acceleration limit, m/s^2; 0: none"},
    {"--base-speed-cap", "actuation.base.velocity_cap", "Actuation",
     "the base drive's velocity limit, m/s (Ridgeback 1.1); 0: none"},
    {"--cup-restitution", "cup.surface.restitution", "Cup",
     "the ball's restitution on the cup at the pair's reference speed", "the pair's"},
    {"--cup-friction", "cup.surface.friction", "Cup", "the ball's friction on the cup", "the pair's"},
};

}  // namespace

std::vector<std::pair<std::string, std::string>> scenario_flag_fields() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const NumberFlag& f : kNumbers) out.emplace_back(f.name, f.path);
  return out;
}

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
  // Each flag's default is its field's in the default scenario, read from the field list.
  Scenario s;
  const fields::Flat flat = fields::flatten([&](fields::Archive& a) { s.trial.shared_fields(a); });
  for (const NumberFlag& f : kNumbers) {
    const auto it = std::find_if(flat.begin(), flat.end(), [&](const auto& kv) { return kv.first == f.path; });
    if (it == flat.end()) throw std::logic_error(std::string(f.name) + " names no trial field " + f.path);
    numbers_[f.name] = std::stod(it->second);
  }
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
  if (groups & kThrowsFile)
    o.option("--throws-file", throws_file_, "throws listed in a CSV instead of drawn (as `catchsim throws --out` "
                                            "writes: px,py,pz,vx,vy,vz in the world at t = 0; row i is trial i's "
                                            "throw); its hash goes into the manifest")
        .excludes("--distribution")
        .group("Throws");
  o.option("--plugin", plugins_, "a plug-in to load first: a shared library built with CATCHSIM_PLUGIN whose planners "
                                 "and controllers specs then name (repeatable; its path and hash go into the manifest)")
      .group("Scenario");
  if (!(groups & kSimulation)) return;
  o.option("--controller", controller_, "the controller between the references and the motors: pd (with the "
                                        "gains) or a plug-in's spec, NAME:KEY=VALUE,...")
      .shown_default("pd")
      .group("Control");
  o.option("--profile", profile_, "ideal (the paper's idealised world), lab (the real set-up as published; docs/explanation/simulator.md), or "
                                  "a scenario file: the defaults, then it, then --config, then the flags")
      .group("Scenario");
  o.option("--config", config_, "a scenario file (JSON; a campaign's manifest.json is one, or its directory), or its JSON itself "
                                "({...}): the defaults, then it, then the flags")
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
  o.option("--camera", cameras_,
           "see the ball with this camera instead of the motion capture: a name under assets/cameras/ (d435_848x480, "
           "d435_848x100) or a file; repeatable, replaces the configuration's cameras (docs/how-to/cameras.md)")
      .group("Cameras");
  for (const NumberFlag& f : kNumbers) {
    auto& option = o.option(f.name, numbers_[f.name], f.help + std::string(" (") + f.path + ")").group(f.heading);
    if (f.shown != nullptr) option.shown_default(f.shown);
  }
  o.option("--set", sets_,
           "PATH=VALUE: set any field of the scenario's trial section as a scenario file or a sweep's --param does "
           "(--set world.ball.radius=0.0335); repeatable, applied after the other flags; the fields: "
           "docs/reference/scenario.schema.json")
      .group("Scenario");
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

Scenario ScenarioFlags::builtin() const {
  const ScenarioFlags fresh(context_);
  Scenario s = fresh.defaults();
  s.trial.world.ball = load_ball_params(s.inputs.ball.path);
  s.trial.cup = load_cup(s.inputs.cup.path);
  resolve_surfaces(load_pair_table(s.inputs.pairs.path), s.trial.world, s.trial.cup);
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
    if (s.profile.empty()) s.profile = profile_;
  }
  if (config_.empty()) return;
  if (inline_config())
    fields::from_json(config_, "--config", s, fields::Mode::Overrides);
  else
    read_scenario(config_file(), s);
  named_inputs(inline_config() ? "--config" : config_file());
}

bool ScenarioFlags::inline_config() const { return !config_.empty() && config_.front() == '{'; }

std::string ScenarioFlags::config_file() const {
  std::error_code ec;
  if (!inline_config() && std::filesystem::is_directory(config_, ec))
    return (std::filesystem::path(config_) / "manifest.json").string();
  return config_;
}

void ScenarioFlags::load_plugins(Scenario& s) const {
  // The configuration's plug-ins (a manifest's, with their hashes), then those given here.
  for (const std::string& p : plugins_) {
    const std::string path = std::filesystem::absolute(p).string();
    if (std::none_of(s.plugins.begin(), s.plugins.end(), [&](const InputFile& f) { return f.path == path; }))
      s.plugins.push_back({path, ""});
  }
  for (InputFile& f : s.plugins) {
    load_plugin(f.path);
    const std::string hash = content_hash(fields::read_file(f.path, "plug-in", 1ull << 30));
    if (!f.hash.empty() && f.hash != hash)
      throw InputError(f.path + ": the plug-in changed since the configuration recorded it (hash " + f.hash +
                       " there, " + hash + " now)");
    f.hash = hash;
  }
}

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
  if ((groups_ & kThrowsFile) && o.given("--throws-file"))
    s.throws_file = {std::filesystem::absolute(throws_file_).string(), ""};
  if (groups_ & kDistribution) {
    if (o.given("--distribution")) {
      s.campaign.distribution = distribution_;
      s.inputs.distribution = {};
      s.throws_file = {};  // drawn again, whatever the configuration listed
    }
    if (o.given("--seed")) s.campaign.seed = seed_;
  }
}

std::vector<ScenarioFlags::Given> ScenarioFlags::given_values(const Options& o) const {
  std::vector<Given> given;
  if (!(groups_ & kSimulation)) return given;
  auto vector3 = [](const char* flag, const std::string& text) {
    const std::vector<double> v = parse_numbers(flag, text, 3, "x,y,z");
    return "[" + number_json(flag, v[0]) + "," + number_json(flag, v[1]) + "," + number_json(flag, v[2]) + "]";
  };
  for (const NumberFlag& f : kNumbers)
    if (o.given(f.name)) given.push_back({f.name, {f.path, number_json(f.name, numbers_.at(f.name))}});
  if (o.given("--mocap-bias")) given.push_back({"--mocap-bias", {"mocap.bias", vector3("--mocap-bias", bias_)}});
  if (o.given("--estimator")) given.push_back({"--estimator", {"estimator.model", fields::value_json(estimator_)}});
  if (o.given("--controller")) given.push_back({"--controller", {"controller.spec", fields::value_json(controller_)}});
  if (drag_) given.push_back({"--drag", {"world.ball.drag", "true"}});
  if (recorded_errors_) given.push_back({"--recorded-sensing-errors", {"recorded_sensing_errors", "true"}});
  if (o.given("--spin")) {
    given.push_back({"--spin", {"world.ball.spin", vector3("--spin", spin_)}});
    given.push_back({"--spin", {"world.ball.magnus", "true"}});
  }
  if (!cameras_.empty()) {
    std::string list = "[";
    for (const std::string& name : cameras_) {
      CameraParams camera;
      try {
        camera = load_camera(find_named_asset(context_.assets, "cameras", name, "camera"));
      } catch (const InputError& e) {
        throw InputError(std::string("--camera: ") + e.what());
      }
      list += (list.size() > 1 ? "," : "") + fields::write_json(fields::of(camera));
    }
    given.push_back({"--camera", {"sensing", "\"cameras\""}});
    given.push_back({"--camera", {"cameras", list + "]"}});
  }
  for (const std::string& set : sets_) {
    const std::size_t eq = set.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == set.size())
      throw InputError("--set: expected PATH=VALUE, got " + fields::shown_text(set));
    given.push_back({"--set " + set.substr(0, eq), {set.substr(0, eq), fields::value_json(set.substr(eq + 1))}});
  }
  return given;
}

ScenarioFlags::Setup ScenarioFlags::resolve(const Options& o) const {
  Setup setup;
  Scenario& s = setup.scenario;
  std::optional<PairTable> pairs;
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
    pairs = load_pair_table(s.inputs.pairs.path);
    resolve_surfaces(*pairs, base.trial.world, base.trial.cup);
    read_config(base);
    s = base;
    setup.description = load_robot_description(s.inputs.urdf.path);
  }
  load_plugins(s);
  if (!s.throws_file.path.empty() && !(groups_ & kThrowsFile))
    throw InputError((inline_config() ? std::string("--config") : config_.empty() ? profile_ : config_file()) +
                     ": throws_file: this command draws its throws from a distribution and cannot fly the ones " +
                     shown_path(s.throws_file.path) + " lists (campaign, converge and run can)");
  const std::vector<Given> given = given_values(o);
  std::vector<TrialConfig::FieldValue> values;
  for (const Given& g : given) values.push_back(g.value);
  try {
    s.trial.set_fields(values, "trial", pairs ? &*pairs : nullptr);
    s.trial.validate();
  } catch (const InputError& e) {
    // Name the flag when a value given on the command line is the one refused: the error's field
    // is the flag's, or one inside it.
    // The most specific such flag: --set cameras[0].rate_hz before --camera's cameras.
    const Given* named = nullptr;
    for (const Given& g : given)
      if ((fields::within_path(e.field(), g.value.path) ||
           (!e.field().empty() && fields::within_path(g.value.path, e.field()))) &&
          (named == nullptr || g.value.path.size() > named->value.path.size()))
        named = &g;
    if (named != nullptr) throw e.within(named->flag + ": ");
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
    throw InputError((inline_config() ? std::string("--config") : config_.empty() ? profile_ : config_file()) +
                     ": inputs.distribution.path: " +
                     shown_path(named.path) + " is not the file campaign.distribution " +
                     fields::shown_text(setup.scenario.campaign.distribution) + " names (" + shown_path(d.source) + ")");
  named.path = d.source;
  return d;
}

std::vector<ResolvedThrow> ScenarioFlags::listed_throws(Setup& setup) const {
  return load_listed_throws(setup.scenario, forward_kinematics(setup.model, setup.model.q_start).p_WE);
}

void ScenarioFlags::hash_inputs(Setup& setup) const {
  Scenario& s = setup.scenario;
  const InputFiles now =
      catchsim::hash_inputs(s.inputs.robot.path, s.inputs.urdf.path, s.inputs.links.path, s.inputs.ball.path,
                            s.inputs.cup.path, s.inputs.pairs.path, s.inputs.distribution.path, setup.description);
  check_inputs_unchanged(s.inputs, now, inline_config() ? "--config" : config_file());
  s.inputs = now;
}

}  // namespace catchsim::app
