// catchsim run: one closed-loop catch.

#include "commands.hpp"

#include "../recording_flags.hpp"
#include "../scenario_flags.hpp"

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/record/recorder.hpp"
#include "catchsim/viz/thumbnail.hpp"

#include <cstdio>
#include <optional>
#include <ostream>

namespace catchsim::app {
namespace {

Throw parse_throw(const std::string& text) {
  const std::vector<double> v = parse_numbers("--throw", text, 6, "px,py,pz,vx,vy,vz");
  return {Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])};
}

struct RunOptions {
  std::vector<std::string> planner;
  bool oracle = false;
  std::string throw_text;
  std::uint64_t index = 0;
  std::string record, thumbnail;
  bool json = false;
  std::string recorded;
  std::string throw_id;
};

class RunCommand final : public Command {
 public:
  explicit RunCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "run"; }
  const char* summary() const override {
    return "One closed-loop catch in the Bullet world: motion capture, Kalman filter and parabola fit, re-planning "
           "on every estimate, PD through the joint motors; prints the outcome.";
  }
  void define(Options& o) override {
    o.option("--planner", opt_.planner, "planner spec (see below); oracle:SPEC is --oracle with SPEC")
        .shown_default("the configuration's first planner, else ds")
        .group("Planning");
    o.flag("--oracle", opt_.oracle, "plan from the true ball state: no sensing or estimation error").group("Planning");
    o.option("--throw", opt_.throw_text, "release state px,py,pz,vx,vy,vz in the world (default: the nominal "
                                         "fig5-like throw, or throw --index of --distribution)")
        .group("Throws");
    o.option("--index", opt_.index, "trial index: with --seed, selects the sensor noise and the throw of "
                                    "--distribution (or of a campaign manifest given as --config)")
        .group("Throws");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
    o.option("--recorded", opt_.recorded, "a recorded throw instead: the recording (CSV or ROS 2 bag) it is cut from")
        .excludes("--throw")
        .group("Throws");
    o.option("--throw-id", opt_.throw_id, "which throw of --recorded (its throw_id, or its number in the file from 0)")
        .shown_default("the first")
        .needs("--recorded")
        .group("Throws");
    recording_.define(o);
    o.option("--record", opt_.record, "write the trial's replay file (MCAP) here").group("Output");
    o.option("--thumbnail", opt_.thumbnail, "write a 320x240 PNG of the moment that explains the outcome here")
        .group("Output");
    o.flag("--json", opt_.json, "print the result as one JSON object").group("Output");
    o.footer(planner_spec_help());
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    const Scenario& s = setup.scenario;
    if (opt_.planner.size() > 1) throw InputError("run: one --planner at a time, got " + std::to_string(opt_.planner.size()));
    TrialConfig trial = s.trial;
    const CampaignPlanner planner =
        parse_campaign_planner(!opt_.planner.empty() ? opt_.planner.front()
                               : s.has_campaign && !s.campaign.planners.empty() ? s.campaign.planners.front()
                                                                                 : std::string("ds"));
    trial.planner = planner.spec;
    trial.oracle = planner.oracle || opt_.oracle;
    trial.seed = s.campaign.seed;
    trial.index = opt_.index;
    const bool drawn = o.given("--distribution") || (s.has_campaign && !o.given("--throw"));
    if (!opt_.throw_text.empty() && o.given("--distribution"))
      throw InputError("run: --throw and --distribution exclude each other");
    Throw t = nominal_throw(setup.model);
    if (!opt_.throw_text.empty()) t = parse_throw(opt_.throw_text);
    if (drawn) t = resolve_throw(flags_.distribution(setup), trial.seed, trial.index).release;
    if (s.has_campaign) flags_.hash_inputs(setup);
    std::optional<RecordedFlight> flight;
    if (!opt_.recorded.empty()) {
      if (o.given("--distribution")) throw InputError("run: --recorded and --distribution exclude each other");
      flight = recorded_throw(o);
      FlightPath(*flight, kGravity).state(0.0, t.p, t.v);
    } else if (!recording_.any_given(o).empty()) {
      throw InputError("run: " + recording_.any_given(o) + " applies to a recorded throw (--recorded)");
    }

    std::optional<ReplayRecorder> recorder;
    if (!opt_.record.empty())
      recorder.emplace(opt_.record, setup.model, setup.description, trial, t, flight ? &*flight : nullptr);
    TraceObserver trace(trial);
    std::vector<TrialObserver*> observers;
    if (recorder) observers.push_back(&*recorder);
    if (!opt_.thumbnail.empty()) observers.push_back(&trace);
    TrialObservers all(observers);
    const TrialResult r = flight ? run_trial(setup.model, setup.description, trial, *flight, &all)
                                 : run_trial(setup.model, setup.description, trial, t, &all);
    print_trial(ctx.out, r, t, trial, opt_.json, flight ? &*flight : nullptr);
    if (recorder) ctx.err << "catchsim: recorded " << opt_.record << " (" << recorder->bytes_written() << " bytes)\n";
    if (!opt_.thumbnail.empty()) {
      const auto renderer = make_renderer();
      write_png(thumbnail(*renderer, trace.trace, setup.model, setup.description,
                          explaining_moment(trace.trace, setup.model, setup.description)),
                opt_.thumbnail);
      ctx.err << "catchsim: thumbnail " << opt_.thumbnail << "\n";
    }
    return 0;
  }

 private:
  /// The throw of --recorded that --throw-id names, or its first.
  RecordedFlight recorded_throw(const Options& o) const {
    RecordedSource source = recording_.apply(o, RecordedSource{});
    resolve_recordings({opt_.recorded}, source);
    std::vector<RecordedFlight> flights = load_recorded_flights(source, nullptr);
    if (opt_.throw_id.empty()) return flights.front();
    std::string ids;
    for (RecordedFlight& f : flights) {
      if (std::to_string(f.throw_id) == opt_.throw_id) return f;
      ids += (ids.empty() ? "" : ", ") + std::to_string(f.throw_id);
    }
    throw InputError("--throw-id: " + opt_.recorded + " has no throw " + opt_.throw_id + " (it has " + ids + ")");
  }

  RunOptions opt_;
  ScenarioFlags flags_;
  RecordingFlags recording_;
};

/// `run --json`: which trial, its throw, and what it came to, in one JSON object.
struct RunLine {
  std::string planner;
  bool oracle;
  std::string estimator;
  std::uint64_t seed, index;
  Throw ball_throw;
  const RecordedFlight* recorded;
  TrialSummary summary;
  void fields(fields::Archive& a) {
    a.text("planner", planner);
    a.boolean("oracle", oracle);
    a.text("estimator", estimator);
    a.unsigned64("seed", seed);
    a.unsigned64("index", index);
    a.object("throw", ball_throw);
    bool has_recorded = recorded != nullptr;
    std::string file = recorded != nullptr ? recorded->recording : "", hash = recorded != nullptr ? recorded->hash : "";
    std::int64_t id = recorded != nullptr ? recorded->throw_id : -1;
    a.nested("recorded", [&](fields::Archive& r) {
      r.text("file", file);
      r.text("hash", hash);
      r.integer("throw_id", id, -(1LL << 62), 1LL << 62);
    }, fields::Need::Optional, &has_recorded);
    summary.fields(a);
  }
};

}  // namespace

std::unique_ptr<Command> run_command(const Context& context) { return std::make_unique<RunCommand>(context); }

void print_trial(std::ostream& out, const TrialResult& r, const Throw& t, const TrialConfig& c, bool as_json,
                 const RecordedFlight* recorded) {
  if (as_json) {
    out << fields::to_json(RunLine{c.planner, c.oracle, to_string(c.estimator.model), c.seed, c.index, t, recorded,
                                   TrialSummary::of(r)})
        << "\n";
    return;
  }
  if (recorded != nullptr)
    out << "recorded throw " << recorded->throw_id << " of " << recorded->recording << " (" << recorded->hash << "), "
        << recorded->t.size() << " samples over " << format_value(recorded->duration()) << " s\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "outcome: %s (planner %s%s, estimator %s, seed %llu, index %llu)\n",
                to_string(r.outcome), c.planner.c_str(), c.oracle ? " from the true ball state" : "",
                to_string(c.estimator.model), static_cast<unsigned long long>(c.seed),
                static_cast<unsigned long long>(c.index));
  out << buf;
  std::snprintf(buf, sizeof buf, "throw: p = (%.3f, %.3f, %.3f) m, v = (%.3f, %.3f, %.3f) m/s\n", t.p.x(), t.p.y(),
                t.p.z(), t.v.x(), t.v.y(), t.v.z());
  out << buf;
  if (r.catch_time >= 0.0) {
    std::snprintf(buf, sizeof buf, "planned catch time: %.3f s after release\n", r.catch_time);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "closest approach of ball and catch point: %.1f mm at %.3f s\n",
                1e3 * r.closest_distance, r.closest_time);
  out << buf;
  std::snprintf(buf, sizeof buf, "plans: %d (%d re-plans found nothing and kept the previous plan)\n", r.plans,
                r.plan_failures);
  out << buf;
  std::snprintf(buf, sizeof buf, "planner compute: mean %.3f ms, max %.3f ms (measured; the loop models %.1f ms)\n",
                r.mean_plan_ms, r.max_plan_ms, 1e3 * c.plan_latency);
  out << buf;
  std::snprintf(buf, sizeof buf, "arm tracking error: max %.4f rad; trial ended at %.3f s\n", r.max_tracking_error,
                r.end_time);
  out << buf;
}

}  // namespace catchsim::app
