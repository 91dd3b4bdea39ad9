#include "catchsim/record/replay_tools.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <map>
#include <ostream>

#include "catchsim/throws/throws.hpp"
#include "catchsim/record/messages.hpp"

namespace catchsim {
namespace {

/// Collects what verification compares, sampled exactly as the recorder samples.
class StateCollector : public TrialObserver {
 public:
  std::vector<replay::State> states;
  void step(long step, const StepRecord& s, const World&) override {
    if (step % ReplayRecorder::kStateEvery == 0) states.push_back(state_of(s));
  }
};

std::string full(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string old_format_note(const replay::Replay& r) {
  const std::string lacks = r.header.format_version < 2 ? "Foxglove and Lichtblick drop its channels"
                                                        : "it holds no /catchsim/contacts";
  return "  format version " + std::to_string(r.header.format_version) + " (this catchsim writes " +
         std::to_string(replay::kFormatVersion) + "): it re-simulates, but " + lacks + "; `catchsim replay FILE --planner " +
         r.header.planner + " --record NEW` writes the trial in the current format\n";
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The first difference between two state streams, bitwise or within a tolerance.
std::optional<Divergence> compare_states(const std::vector<replay::State>& a, const std::vector<replay::State>& b,
                                         bool bitwise, double tol, std::size_t& compared, bool a_may_be_short) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < replay::kStateDoubles; ++i) {
      const double x = a[k][static_cast<std::size_t>(i)], y = b[k][static_cast<std::size_t>(i)];
      const bool equal = bitwise ? same_bits(x, y) : (same_bits(x, y) || std::abs(x - y) <= tol);
      if (!equal) return Divergence{a[k][0], "/catchsim/state", replay::state_field(i), full(x), full(y)};
    }
    ++compared;
  }
  if (a.size() != b.size() && !(a_may_be_short && a.size() < b.size()))
    return Divergence{n > 0 ? a[n - 1][0] : 0.0, "/catchsim/state", "sample count", std::to_string(a.size()),
                      std::to_string(b.size())};
  return std::nullopt;
}

}  // namespace

ReplayInputs replay_inputs(const replay::Replay& r, const std::string& mesh_dir, const RobotDescription* loaded) {
  ReplayInputs in{parse_robot_model(r.robot_json, r.path + ": attachment robot.json"),
                  loaded != nullptr && loaded->urdf == r.urdf
                      ? *loaded
                      : parse_robot_description(r.urdf, r.path + ": attachment robot.urdf", mesh_dir),
                  trial_config_from_json(r.header.config_json, r.path + ": catchsim.header config"),
                  throw_from_json(r.header.throw_json, r.path + ": catchsim.header"),
                  std::nullopt};
  if (!r.header.recorded_json.empty())
    in.recorded = recorded_flight_from_json(r.header.recorded_json, r.path + ": catchsim.header recorded");
  return in;
}

VerifyReport verify_replay(const replay::Replay& r, const std::string& mesh_dir, const RobotDescription* loaded,
                           const CameraRenderers& cameras) {
  const ReplayInputs in = replay_inputs(r, mesh_dir, loaded);
  if (in.config.measured_plan_latency)
    throw InputError(r.path + ": recorded with measured_plan_latency: its plans took over when their compute "
                     "finished, which no re-run reproduces, so there is nothing to verify");
  VerifyReport rep;
  rep.bitwise = r.header.fingerprint == build_fingerprint();
  rep.tolerance = rep.bitwise ? 0.0 : kCrossBuildTolerance;
  StateCollector now;
  const std::unique_ptr<CameraRenderer> renderer =
      in.config.sensing == "cameras" && cameras ? cameras(in.description, in.config) : nullptr;
  const auto start = std::chrono::steady_clock::now();
  const TrialResult result = in.recorded ? run_trial(in.model, in.description, in.config, *in.recorded, &now)
                                         : run_trial(in.model, in.description, in.config, in.ball_throw, &now, renderer.get());
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rep.outcome = result.outcome;
  const std::optional<TrialSummary> recorded = recorded_outcome(r);
  if (recorded) rep.recorded_outcome = recorded->outcome;
  rep.divergence = compare_states(r.states, now.states, rep.bitwise, rep.tolerance, rep.samples_compared, !r.complete);
  if (!rep.divergence && recorded) {
    if (recorded->outcome != rep.outcome) {
      rep.divergence = Divergence{result.end_time, "/catchsim/outcome", "outcome", to_string(recorded->outcome),
                                  to_string(rep.outcome)};
    } else if (recorded->plans != result.plans) {
      rep.divergence = Divergence{result.end_time, "/catchsim/outcome", "plans", std::to_string(recorded->plans),
                                  std::to_string(result.plans)};
    } else {
      const double ct = recorded->planned_catch_time;
      if (rep.bitwise ? !same_bits(ct, result.planned_catch_time) : std::abs(ct - result.planned_catch_time) > rep.tolerance)
        rep.divergence = Divergence{result.end_time, "/catchsim/outcome", "planned_catch_time", full(ct), full(result.planned_catch_time)};
    }
  }
  return rep;
}

void print_verify_report(const replay::Replay& r, const VerifyReport& rep, std::ostream& out) {
  out << "replay " << r.path << ": " << r.header.planner << ", seed " << r.header.seed << ", index " << r.header.index
      << "\n";
  if (!r.complete) out << "  salvaged: " << r.salvage_note << "\n";
  if (r.header.format_version < replay::kFormatVersion) out << old_format_note(r);
  out << "  comparison: "
      << (rep.bitwise ? "bit for bit (the build fingerprint matches)"
                      : "within " + full(rep.tolerance) + " (the recording's build differs: " + r.header.fingerprint + ")")
      << "\n";
  char buf[160];
  std::snprintf(buf, sizeof buf, "  re-simulated in %.3f s; %zu of %zu state samples compared\n", rep.seconds,
                rep.samples_compared, r.states.size());
  out << buf;
  if (rep.ok()) {
    if (!rep.recorded_outcome)
      out << "  outcome " << to_string(rep.outcome) << " (the recording, cut short, holds none); the recorded state stream matches\n";
    else
      out << "  outcome " << to_string(rep.outcome) << " matches; the state stream matches\n";
    return;
  }
  const Divergence& d = *rep.divergence;
  std::snprintf(buf, sizeof buf, "%.3f", d.t);
  out << "  MISMATCH: first divergence at t = " << buf << " s, channel " << d.channel << ", field " << d.field
      << ": recorded " << d.recorded << ", re-simulated " << d.now << "\n";
  out << "  outcome: recorded " << (rep.recorded_outcome ? to_string(*rep.recorded_outcome) : "(none)") << ", re-simulated "
      << to_string(rep.outcome) << "\n";
}

namespace {

/// How the trial saw the ball, for --info.
std::string sensing_text(const TrialConfig& config) {
  if (config.sensing != "cameras")
    return "mocap noise " + format_value(config.mocap.noise_sigma) + " m, latency " + format_value(config.mocap.latency) +
           " s at " + format_value(config.mocap.rate_hz) + " Hz";
  std::string s = "sensing by camera:";
  for (const CameraParams& c : config.cameras)
    s += " " + c.name + " (" + std::to_string(c.width) + "x" + std::to_string(c.height) + " at " +
         format_value(c.rate_hz) + " Hz, latency " + format_value(c.latency) + " s)";
  return s;
}

/// The cameras' optional channels, for viewers: what they hold.
void print_camera_channels(const replay::Replay& r, std::ostream& out) {
  std::size_t images = 0, detections = 0;
  for (const auto& entry : r.file.channels) {
    const std::string& topic = entry.second.topic;
    if (topic.rfind("/camera", 0) != 0) continue;
    const bool image = topic.size() > 6 && topic.compare(topic.size() - 6, 6, "/image") == 0;
    const bool detection = topic.size() > 11 && topic.compare(topic.size() - 11, 11, "/detections") == 0;
    for (const mcap::Message& m : r.file.messages) {
      if (m.channel_id != entry.second.id) continue;
      if (image) ++images;
      else if (detection) ++detections;
    }
  }
  if (images + detections > 0)
    out << "  camera frames: " << detections << " with what the detector found, " << images
        << " of them with their image and depth\n";
}

}  // namespace

void print_replay_info(const replay::Replay& r, std::ostream& out) {
  const TrialConfig config = trial_config_from_json(r.header.config_json, r.path + ": catchsim.header config");
  const Throw t = throw_from_json(r.header.throw_json, r.path + ": catchsim.header throw");
  out << "replay " << r.path << (r.complete ? "" : " (salvaged: " + r.salvage_note + ")") << "\n";
  out << "  recorded by catchsim " << r.header.catchsim_version << "; " << r.header.fingerprint << "\n";
  if (r.header.format_version < replay::kFormatVersion) out << old_format_note(r);
  out << "  planner " << r.header.planner << ", seed " << r.header.seed << ", index " << r.header.index
      << ", estimator " << to_string(config.estimator.model) << ", drag " << (config.world.ball.drag ? "on" : "off") << ", "
      << sensing_text(config) << ", plan latency " << (config.measured_plan_latency ? "measured, at least " : "")
      << format_value(config.plan_latency) << " s\n";
  print_camera_channels(r, out);
  char buf[200];
  std::snprintf(buf, sizeof buf, "  throw: p = (%.3f, %.3f, %.3f) m, v = (%.3f, %.3f, %.3f) m/s\n", t.p.x(), t.p.y(),
                t.p.z(), t.v.x(), t.v.y(), t.v.z());
  out << buf;
  if (!r.header.recorded_json.empty()) {
    const RecordedFlight f = recorded_flight_from_json(r.header.recorded_json, r.path + ": catchsim.header recorded");
    out << "  recorded throw " << f.throw_id << " of " << f.recording << " (" << f.hash << "): " << f.t.size()
        << " samples over " << format_value(f.duration()) << " s from its stamp " << format_value(f.t_origin) << " s"
        << (config.recorded_sensing_errors ? ", with the motion capture's errors added" : "") << "\n";
  }
  int accepted = 0;
  double compute = 0.0, t_f = -1.0;
  const auto plans = read_messages<PlanMessage>(r, replay::Topic::Plan);
  for (const auto& entry : plans) {
    const PlanMessage& p = entry.second;
    compute += p.compute_ms;
    if (p.accepted) {
      ++accepted;
      t_f = p.t_active + p.t_f;  // a plan's catch time counts from its activation
    }
  }
  std::snprintf(buf, sizeof buf, "  plans: %zu planner calls, %d accepted; last planned catch at %.3f s; compute %.3f ms in all\n",
                plans.size(), accepted, t_f, compute);
  out << buf;
  std::snprintf(buf, sizeof buf, "  recorded: %zu state samples over %.3f s, %zu observations, %zu estimates\n",
                r.states.size(), r.states.empty() ? 0.0 : r.states.back()[0], r.of(replay::Topic::Observation).size(),
                r.of(replay::Topic::Estimate).size());
  out << buf;
  const auto contacts = read_messages<ContactMessage>(r, replay::Topic::Contacts);
  if (!contacts.empty()) {
    std::map<std::string, int> by_link;
    double fastest = 0.0;
    for (const auto& entry : contacts) {
      const ContactMessage& c = entry.second;
      ++by_link[c.link];
      fastest = std::max(fastest, c.speed);
    }
    std::string where;
    for (const auto& [link, n] : by_link) where += (where.empty() ? "" : ", ") + std::to_string(n) + " on " + link;
    std::snprintf(buf, sizeof buf, "  bounces: %zu (%s), the first at %.3f s at %.2f m/s, the fastest %.2f m/s\n",
                  contacts.size(), where.c_str(), contacts.front().second.t, contacts.front().second.speed, fastest);
    out << buf;
  }
  if (const std::optional<TrialSummary> o = recorded_outcome(r)) {
    std::snprintf(buf, sizeof buf, "  outcome: %s; closest approach %.1f mm at %.3f s; trial ended at %.3f s\n",
                  to_string(o->outcome), 1e3 * o->closest_distance, o->closest_time, o->end_time);
    out << buf;
  } else {
    out << "  outcome: not recorded (the file was cut short)\n";
  }
}

bool diff_replays(const replay::Replay& a, const replay::Replay& b, std::ostream& out) {
  bool same = true;
  out << "diff " << a.path << " " << b.path << "\n";
  const TrialConfig ca = trial_config_from_json(a.header.config_json, a.path + ": catchsim.header config");
  const TrialConfig cb = trial_config_from_json(b.header.config_json, b.path + ": catchsim.header config");
  for (const fields::Difference& d : fields::differences(fields::flatten(fields::of(ca)), fields::flatten(fields::of(cb)))) {
    same = false;
    out << "  config " << d.path << ": " << d.a << " -> " << d.b << "\n";
  }
  const Throw ta = throw_from_json(a.header.throw_json, a.path + ": catchsim.header throw");
  const Throw tb = throw_from_json(b.header.throw_json, b.path + ": catchsim.header throw");
  for (const fields::Difference& d : fields::differences(fields::flatten(fields::of(ta)), fields::flatten(fields::of(tb)))) {
    same = false;
    out << "  throw " << d.path << ": " << d.a << " -> " << d.b << "\n";
  }
  if (a.header.fingerprint != b.header.fingerprint)
    out << "  build: " << a.header.fingerprint << " -> " << b.header.fingerprint << "\n";
  const std::optional<TrialSummary> oa = recorded_outcome(a), ob = recorded_outcome(b);
  const fields::Flat fa = oa ? fields::flatten(fields::of(*oa)) : fields::Flat{};
  const fields::Flat fb = ob ? fields::flatten(fields::of(*ob)) : fields::Flat{};
  for (const fields::Difference& d : fields::differences(fa, fb)) {
    if (d.path == "mean_plan_ms" || d.path == "max_plan_ms" || d.path == "slow_plans") continue;  // measured
    same = false;
    out << "  outcome " << d.path << ": " << d.a << " -> " << d.b << "\n";
  }
  std::size_t compared = 0;
  const auto d = compare_states(a.states, b.states, true, 0.0, compared, false);
  if (d) {
    same = false;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.3f", d->t);
    out << "  state: first difference at t = " << buf << " s, field " << d->field << ": " << d->recorded << " -> "
        << d->now << " (" << compared << " samples identical before it)\n";
  } else {
    out << "  state: " << compared << " samples identical bit for bit\n";
  }
  if (same) out << "  the same trial with the same result\n";
  return same;
}

void GoldenCase::fields(fields::Archive& a) {
  a.text("name", name);
  a.text("why", why);
  a.text("ball", ball, fields::Need::Optional);
  a.text("cup", cup, fields::Need::Optional);
  if (a.reading() && defaults != nullptr) {
    // Shipped names only: the defaults are read from the assets as the case is parsed.
    if (!ball.empty()) fields::require_plain_name(ball, "the case named " + fields::shown_text(name) + ": ball");
    if (!cup.empty()) fields::require_plain_name(cup, "the case named " + fields::shown_text(name) + ": cup");
    config = (*defaults)(ball, cup);
  }
  a.text("distribution", distribution, fields::Need::Optional);
  a.text("recorded", recorded, fields::Need::Optional);
  a.integer("throw_id", throw_id, -(1LL << 62), 1LL << 62, fields::Need::Optional);
  a.nested("throw", [&](fields::Archive& t) { ball_throw.fields(t); }, fields::Need::Optional, &has_throw);
  a.patch("config", [&](fields::Archive& c) { config.fields(c); });
}

namespace {

/// replays/golden/cases.json: {"cases": [...]}, each case's configuration over the defaults.
struct GoldenCaseFile {
  const GoldenDefaults& defaults;
  std::vector<GoldenCase> cases;
  std::string recorded;  ///< why the files were last re-recorded
  void fields(fields::Archive& a) {
    a.text("recorded", recorded, fields::Need::Optional);
    std::size_t n = cases.size();
    a.sequence("cases", n, 1, 1000, [&](std::size_t i, fields::Archive& c) {
      if (cases.size() <= i) cases.resize(i + 1);
      cases[i].defaults = &defaults;
      cases[i].fields(c);
      cases[i].defaults = nullptr;
    });
    cases.resize(n);
  }
};

}  // namespace

GoldenDefaults golden_defaults(const std::string& assets_dir) {
  return [assets_dir](const std::string& ball, const std::string& cup) {
    TrialConfig c;
    const PairTable pairs = load_pair_table(assets_dir + "/contact/pairs.json");
    if (ball.empty() && cup.empty()) {
      c.world.ball = load_ball_params(assets_dir + "/ball.json");
      c.cup.shape.kind = CupKind::Urdf;
      c.cup.shape.rim = c.cup.shape.bottom + 0.1;  // the former links.json cup: its bottom and inner depth
      ContactParams& contact = c.world.contact;
      contact.step_near_floor = contact.warm_start = contact.shape_tree = contact.merge_fixed_links =
      contact.direct_motors = false;
      contact.penetration_budget = 0.0002;  // the budget and margin before the bottle
      contact.reach_margin = 0.005;
      c.actuation.arm.lag_in_motor = c.actuation.base.lag_in_motor = false;
    } else {
      c.world.ball = load_ball_params(find_named_asset(assets_dir, "balls", ball.empty() ? "tennis" : ball, "ball"));
      c.cup = load_cup(find_named_asset(assets_dir, "cups", cup.empty() ? "lined_cup" : cup, "cup"));
    }
    resolve_surfaces(pairs, c.world, c.cup);
    return c;
  };
}

std::vector<GoldenCase> load_golden_cases(const std::string& path, const GoldenDefaults& defaults, const RobotModel& model,
                                          const std::string& assets_dir) {
  GoldenCaseFile file{defaults, {}, {}};
  try {
    fields::from_json(fields::read_file(path, "golden cases"), path, file);
  } catch (const InputError& e) {
    // The defaults' own errors (a ball's name, a ball file's) do not know the file they came from.
    if (std::string_view(e.what()).compare(0, path.size(), path) == 0) throw;
    throw InputError(path + ": " + e.what());
  }
  for (std::size_t i = 0; i < file.cases.size(); ++i) {
    GoldenCase& g = file.cases[i];
    const std::string at = path + ": cases[" + std::to_string(i) + "]";
    // A case's name is its replay's file name and its ball, cup and distribution are shipped
    // names: none may lead out of the golden directory or the assets.
    fields::require_plain_name(g.name, at + ".name");
    const std::string where = at + " (" + g.name + ")";
    for (std::size_t j = 0; j < i; ++j)
      if (file.cases[j].name == g.name)
        throw InputError(where + ": the name is cases[" + std::to_string(j) + "]'s too (each case is one file)");
    if (!g.distribution.empty()) fields::require_plain_name(g.distribution, where + ": distribution");
    try {
      g.config.validate();
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    if (g.config.measured_plan_latency)
      throw InputError(where + ": measured_plan_latency: true: a golden replay must reproduce, and plans that take "
                       "over after their measured compute time do not");
    if (g.has_throw + !g.distribution.empty() + !g.recorded.empty() > 1)
      throw InputError(where + ": give one of a throw, a distribution and a recording");
    if (!g.recorded.empty()) {
      RecordedSource source;
      resolve_recordings({fields::confined_path(assets_dir, g.recorded, where + ": recorded")}, source);
      for (RecordedFlight& f : load_recorded_flights(source, nullptr))
        if (f.throw_id == g.throw_id) g.flight = std::move(f);
      if (!g.flight) throw InputError(where + ": " + g.recorded + " has no throw " + std::to_string(g.throw_id));
      g.flight->recording = g.recorded;  // the file as the assets name it, not this machine's path
      FlightPath(*g.flight, kGravity).state(0.0, g.ball_throw.p, g.ball_throw.v);
    } else if (!g.distribution.empty())
      g.ball_throw = resolve_throw(find_throw_distribution(assets_dir, g.distribution, model), g.config.seed,
                                   g.config.index)
                         .release;
    else if (!g.has_throw)
      g.ball_throw = nominal_throw(model);
  }
  return file.cases;
}

void update_golden(const std::vector<GoldenCase>& cases, const RobotModel& model, const RobotDescription& description,
                   const std::string& dir, const std::string& mesh_dir, std::ostream& out) {
  for (const GoldenCase& g : cases) {
    const std::string path = dir + "/" + g.name + ".mcap";
    // A case from before balls and cups were described carries its cup in the URDF it was
    // recorded with; the shipped URDF's cup link is a bare frame.
    std::optional<RobotDescription> own;
    if (g.ball.empty() && g.cup.empty()) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(path + ": the case '" + g.name + "' names no ball and cup, so it re-records only over its own "
                         "recording (whose URDF carries its cup); give a new case a ball and a cup");
      const replay::Replay old = replay::read(path);
      own = parse_robot_description(old.urdf, path + ": attachment robot.urdf", mesh_dir);
    }
    const RobotDescription& d = own ? *own : description;
    TrialResult r;
    {
      const RecordedFlight* flight = g.flight ? &*g.flight : nullptr;
      ReplayRecorder recorder(path, model, d, g.config, g.ball_throw, flight);
      r = flight != nullptr ? run_trial(model, d, g.config, *flight, &recorder)
                            : run_trial(model, d, g.config, g.ball_throw, &recorder);
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %-22s %-12s %s\n", g.name.c_str(), to_string(r.outcome), g.why.c_str());
    out << buf;
  }
}

}  // namespace catchsim
