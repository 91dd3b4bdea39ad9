#include "catchsim/record/replay_tools.hpp"

#include <nlohmann/json.hpp>

#include "catchsim/record/json_fields.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <ostream>

#include "catchsim/experiments/throws.hpp"

namespace catchsim {
namespace {

using nlohmann::json;
namespace jf = json_fields;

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

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

json outcome_of(const replay::Replay& r) {
  if (r.of(replay::Topic::Outcome).empty()) return nullptr;
  return json::parse(r.of(replay::Topic::Outcome)[0].second, nullptr, false);
}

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
                  throw_from_json(r.header.throw_json, r.path + ": catchsim.header")};
  return in;
}

VerifyReport verify_replay(const replay::Replay& r, const std::string& mesh_dir, const RobotDescription* loaded) {
  const ReplayInputs in = replay_inputs(r, mesh_dir, loaded);
  VerifyReport rep;
  rep.bitwise = r.header.fingerprint == build_fingerprint();
  rep.tolerance = rep.bitwise ? 0.0 : kCrossBuildTolerance;
  StateCollector now;
  const auto start = std::chrono::steady_clock::now();
  const TrialResult result = run_trial(in.model, in.description, in.config, in.ball_throw, &now);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rep.outcome = to_string(result.outcome);
  const json recorded = outcome_of(r);
  rep.recorded_outcome = jf::string(recorded, "outcome", "");
  rep.divergence = compare_states(r.states, now.states, rep.bitwise, rep.tolerance, rep.samples_compared, !r.complete);
  if (!rep.divergence && recorded.is_object()) {
    if (rep.recorded_outcome != rep.outcome) {
      rep.divergence = Divergence{result.end_time, "/catchsim/outcome", "outcome", rep.recorded_outcome, rep.outcome};
    } else if (jf::integer(recorded, "plans", -1) != result.plans) {
      rep.divergence = Divergence{result.end_time, "/catchsim/outcome", "plans",
                                  std::to_string(jf::integer(recorded, "plans", -1)), std::to_string(result.plans)};
    } else {
      const double ct = jf::number(recorded, "catch_time", -1.0);
      if (rep.bitwise ? !same_bits(ct, result.catch_time) : std::abs(ct - result.catch_time) > rep.tolerance)
        rep.divergence = Divergence{result.end_time, "/catchsim/outcome", "catch_time", full(ct), full(result.catch_time)};
    }
  }
  return rep;
}

void print_verify_report(const replay::Replay& r, const VerifyReport& rep, std::ostream& out) {
  out << "replay " << r.path << ": " << r.header.planner << ", seed " << r.header.seed << ", index " << r.header.index
      << "\n";
  if (!r.complete) out << "  salvaged: " << r.salvage_note << "\n";
  out << "  comparison: "
      << (rep.bitwise ? "bit for bit (the build fingerprint matches)"
                      : "within " + full(rep.tolerance) + " (the recording's build differs: " + r.header.fingerprint + ")")
      << "\n";
  char buf[160];
  std::snprintf(buf, sizeof buf, "  re-simulated in %.3f s; %zu of %zu state samples compared\n", rep.seconds,
                rep.samples_compared, r.states.size());
  out << buf;
  if (rep.ok()) {
    if (rep.recorded_outcome.empty())
      out << "  outcome " << rep.outcome << " (the recording, cut short, holds none); the recorded state stream matches\n";
    else
      out << "  outcome " << rep.outcome << " matches; the state stream matches\n";
    return;
  }
  const Divergence& d = *rep.divergence;
  std::snprintf(buf, sizeof buf, "%.3f", d.t);
  out << "  MISMATCH: first divergence at t = " << buf << " s, channel " << d.channel << ", field " << d.field
      << ": recorded " << d.recorded << ", re-simulated " << d.now << "\n";
  out << "  outcome: recorded " << (rep.recorded_outcome.empty() ? "(none)" : rep.recorded_outcome) << ", re-simulated "
      << rep.outcome << "\n";
}

void print_replay_info(const replay::Replay& r, std::ostream& out) {
  const json config = json::parse(r.header.config_json, nullptr, false);
  const json t = json::parse(r.header.throw_json, nullptr, false);
  out << "replay " << r.path << (r.complete ? "" : " (salvaged: " + r.salvage_note + ")") << "\n";
  out << "  recorded by catchsim " << r.header.catchsim_version << "; " << r.header.fingerprint << "\n";
  out << "  planner " << r.header.planner << ", seed " << r.header.seed << ", index " << r.header.index;
  if (config.is_object())
    out << ", estimator " << jf::string(jf::object(config, "estimator"), "model", "?") << ", noise "
        << jf::number(jf::object(config, "mocap"), "noise_sigma", 0.0) << " m, drag "
        << (jf::boolean(jf::object(jf::object(config, "world"), "ball"), "drag", false) ? "on" : "off")
        << ", plan latency " << jf::number(config, "plan_latency", 0.0) << " s";
  out << "\n";
  if (const json* p = jf::field(t, "p"), *v = jf::field(t, "v"); p != nullptr && v != nullptr)
    out << "  throw: p = " << p->dump() << " m, v = " << v->dump() << " m/s\n";
  int accepted = 0;
  double compute = 0.0, t_f = -1.0;
  for (const auto& [time, payload] : r.of(replay::Topic::Plan)) {
    const json p = json::parse(payload, nullptr, false);
    if (!p.is_object()) continue;
    compute += jf::number(p, "compute_ms", 0.0);
    if (jf::boolean(p, "accepted", false)) {
      ++accepted;
      t_f = time + jf::number(p, "t_f", 0.0);
    }
  }
  const std::size_t calls = r.of(replay::Topic::Plan).size();
  char buf[200];
  std::snprintf(buf, sizeof buf, "  plans: %zu planner calls, %d accepted; last planned catch at %.3f s; compute %.3f ms in all\n",
                calls, accepted, t_f, compute);
  out << buf;
  std::snprintf(buf, sizeof buf, "  recorded: %zu state samples over %.3f s, %zu observations, %zu estimates\n",
                r.states.size(), r.states.empty() ? 0.0 : r.states.back()[0], r.of(replay::Topic::Observation).size(),
                r.of(replay::Topic::Estimate).size());
  out << buf;
  const json o = outcome_of(r);
  if (o.is_object()) {
    std::snprintf(buf, sizeof buf, "  outcome: %s; closest approach %.1f mm at %.3f s; trial ended at %.3f s\n",
                  jf::string(o, "outcome", "?").c_str(), 1e3 * jf::number(o, "closest_distance", -1.0),
                  jf::number(o, "closest_time", -1.0), jf::number(o, "end_time", -1.0));
    out << buf;
  } else {
    out << "  outcome: not recorded (the file was cut short)\n";
  }
}

bool diff_replays(const replay::Replay& a, const replay::Replay& b, std::ostream& out) {
  bool same = true;
  out << "diff " << a.path << " " << b.path << "\n";
  const json ca = json::parse(a.header.config_json, nullptr, false), cb = json::parse(b.header.config_json, nullptr, false);
  const json patch = json::diff(ca, cb);
  for (const json& op : patch) {
    same = false;
    const std::string path = jf::string(op, "path", "");
    json va = nullptr;
    try {
      va = ca.at(json::json_pointer(path));
    } catch (const json::exception&) {
      // added in b: nothing in a
    }
    out << "  config " << path << ": " << va.dump() << " -> " << op.value("value", json(nullptr)).dump() << "\n";
  }
  if (a.header.throw_json != b.header.throw_json) {
    same = false;
    out << "  throw: " << a.header.throw_json << " -> " << b.header.throw_json << "\n";
  }
  if (a.header.fingerprint != b.header.fingerprint)
    out << "  build: " << a.header.fingerprint << " -> " << b.header.fingerprint << "\n";
  const json oa = outcome_of(a), ob = outcome_of(b);
  for (const char* key : {"outcome", "plans", "catch_time", "closest_distance", "end_time"}) {
    const json x = oa.is_object() ? oa.value(key, json(nullptr)) : json(nullptr);
    const json y = ob.is_object() ? ob.value(key, json(nullptr)) : json(nullptr);
    if (x != y) {
      same = false;
      out << "  outcome " << key << ": " << x.dump() << " -> " << y.dump() << "\n";
    }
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

std::vector<GoldenCase> load_golden_cases(const std::string& path, const RobotModel& model,
                                          const std::string& assets_dir) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the golden cases");
  const json root = json::parse(in, nullptr, false);
  if (root.is_discarded() || !root.is_array()) throw InputError(path + ": must be a JSON array of cases");
  std::vector<GoldenCase> cases;
  for (std::size_t i = 0; i < root.size(); ++i) {
    const json& c = root[i];
    const std::string where = path + ": case " + std::to_string(i);
    if (!c.is_object() || !c.contains("name") || !c["name"].is_string() || !c.contains("why") || !c["why"].is_string())
      throw InputError(where + ": needs \"name\" and \"why\"");
    GoldenCase g;
    g.name = c["name"].get<std::string>();
    g.why = c["why"].get<std::string>();
    if (c.contains("config") && !c["config"].is_object()) throw InputError(where + ": \"config\" must be an object");
    g.config_patch = jf::object(c, "config").dump();
    if (c.contains("throw")) {
      g.ball_throw = throw_from_json(c["throw"].dump(), where);
    } else if (c.contains("distribution")) {
      if (!c["distribution"].is_string()) throw InputError(where + ": \"distribution\" must be a string");
      const ThrowDistribution d = find_throw_distribution(assets_dir, c["distribution"].get<std::string>(), model);
      const json patch = json::parse(g.config_patch);
      g.ball_throw = resolve_throw(d, static_cast<std::uint64_t>(jf::integer(patch, "seed", 1)),
                                   static_cast<std::uint64_t>(jf::integer(patch, "index", 0)))
                         .release;
    } else {
      g.ball_throw = nominal_throw(model);
    }
    cases.push_back(g);
  }
  return cases;
}

void update_golden(const std::vector<GoldenCase>& cases, const TrialConfig& defaults, const RobotModel& model,
                   const RobotDescription& description, const std::string& dir, std::ostream& out) {
  for (const GoldenCase& g : cases) {
    json config = json::parse(trial_config_json(defaults));
    config.merge_patch(json::parse(g.config_patch));
    const TrialConfig c = trial_config_from_json(config.dump(), "golden case " + g.name);
    const std::string path = dir + "/" + g.name + ".mcap";
    TrialResult r;
    {
      ReplayRecorder recorder(path, model, description, c, g.ball_throw);
      r = run_trial(model, description, c, g.ball_throw, &recorder);
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %-22s %-12s %s\n", g.name.c_str(), to_string(r.outcome), g.why.c_str());
    out << buf;
  }
}

}  // namespace catchsim
