// catchsim run: one closed-loop catch.

#include "commands.hpp"

#include "../recording_flags.hpp"
#include "../scenario_flags.hpp"

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/planners/ball.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/registry.hpp"
#include "catchsim/record/recorder.hpp"
#include "catchsim/viz/camera_render.hpp"
#include "catchsim/viz/thumbnail.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>

namespace catchsim::app {
namespace {

Throw parse_throw(const std::string& text) {
  const std::vector<double> v = parse_numbers("--throw", text, 6, "px,py,pz,vx,vy,vz");
  const Throw t{Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])};
  check_ball_envelope(t.p, t.v, "--throw");
  return t;
}

}  // namespace

RunFlags::RunFlags(const Context& context) : scenario_(context) {}

void RunFlags::define(Options& o) {
  o.option("--planner", planner_, "planner spec (see below); oracle:SPEC is --oracle with SPEC")
      .shown_default("the configuration's first planner, else ds")
      .group("Planning");
  o.flag("--oracle", oracle_, "plan from the true ball state: no sensing or estimation error").group("Planning");
  o.option("--throw", throw_text_, "release state px,py,pz,vx,vy,vz in the world (default: the nominal "
                                   "fig5-like throw, or throw --index of --distribution)")
      .group("Throws");
  o.option("--index", index_, "trial index: with --seed, selects the sensor noise and the throw of "
                              "--distribution or the row of --throws-file (or of a campaign manifest given as "
                              "--config)")
      .group("Throws");
  scenario_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution | ScenarioFlags::kThrowsFile);
  o.option("--recorded", recorded_, "a recorded throw instead: the recording (CSV or ROS 2 bag) it is cut from")
      .excludes("--throw")
      .group("Throws");
  o.option("--throw-id", throw_id_, "which throw of --recorded (its throw_id, or its number in the file from 0)")
      .shown_default("the first")
      .needs("--recorded")
      .group("Throws");
  recording_.define(o);
}

RunFlags::Resolved RunFlags::resolve(const Options& o) const {
  Resolved r{scenario_.resolve(o), {}, {}, std::nullopt};
  const Scenario& s = r.setup.scenario;
  if (planner_.size() > 1) throw InputError("run: one --planner at a time, got " + std::to_string(planner_.size()));
  r.trial = s.trial;
  const CampaignPlanner planner =
      parse_campaign_planner(!planner_.empty() ? planner_.front()
                             : s.has_campaign && !s.campaign.planners.empty() ? s.campaign.planners.front()
                                                                               : std::string("ds"));
  r.trial.planner = planner.spec;
  r.trial.oracle = planner.oracle || oracle_;
  r.trial.seed = s.campaign.seed;
  r.trial.index = index_;
  const bool drawn = o.given("--distribution") || (s.has_campaign && !o.given("--throw"));
  if (!throw_text_.empty() && o.given("--distribution"))
    throw InputError("run: --throw and --distribution exclude each other");
  r.ball_throw = nominal_throw(r.setup.model);
  if (!throw_text_.empty()) r.ball_throw = parse_throw(throw_text_);
  if (!s.throws_file.path.empty()) {
    if (!throw_text_.empty() || !recorded_.empty())
      throw InputError(std::string("run: ") + (recorded_.empty() ? "--throw" : "--recorded") +
                       " and --throws-file exclude each other");
    const std::vector<ResolvedThrow> listed = scenario_.listed_throws(r.setup);
    if (index_ >= listed.size())
      throw InputError("--index: " + std::to_string(index_) + ", but --throws-file " + s.throws_file.path + " lists " +
                       std::to_string(listed.size()) + " throws (rows 0.." + std::to_string(listed.size() - 1) + ")");
    r.ball_throw = listed[static_cast<std::size_t>(index_)].release;
  } else if (drawn) {
    r.ball_throw = resolve_throw(scenario_.distribution(r.setup), r.trial.seed, r.trial.index).release;
  }
  if (s.has_campaign) scenario_.hash_inputs(r.setup);
  if (!recorded_.empty()) {
    if (o.given("--distribution")) throw InputError("run: --recorded and --distribution exclude each other");
    r.flight = recorded_throw(o);
    FlightPath(*r.flight, kGravity).state(0.0, r.ball_throw.p, r.ball_throw.v);
  } else if (!recording_.any_given(o).empty()) {
    throw InputError("run: " + recording_.any_given(o) + " applies to a recorded throw (--recorded)");
  }
  return r;
}

RecordedFlight RunFlags::recorded_throw(const Options& o) const {
  RecordedSource source = recording_.apply(o, RecordedSource{});
  resolve_recordings({recorded_}, source);
  std::vector<RecordedFlight> flights = load_recorded_flights(source, nullptr);
  if (throw_id_.empty()) return flights.front();
  std::string ids;
  for (RecordedFlight& f : flights) {
    if (std::to_string(f.throw_id) == throw_id_) return f;
    ids += (ids.empty() ? "" : ", ") + std::to_string(f.throw_id);
  }
  throw InputError("--throw-id: " + recorded_ + " has no throw " + throw_id_ + " (it has " + ids + ")");
}

namespace {

/// Keeps the first camera's frame nearest to a time, for --camera-view.
struct CameraViewPicker final : TrialObserver {
  double want = 0.0;
  std::optional<CameraFrame> frame;
  std::optional<BallDetection> detection;
  double t = 0.0;
  Eigen::Vector3d truth_C = Eigen::Vector3d::Zero();
  /// The ball at each step so far: an exposed frame is stamped at its middle, steps ago.
  std::vector<std::pair<double, Eigen::Vector3d>> ball;
  void step(long /*step*/, const StepRecord& s, const World& /*world*/) override { ball.emplace_back(s.t, s.ball_p); }
  void camera_frame(std::size_t camera, double at, const Eigen::Isometry3d& X_WC, const CameraFrame& f,
                    const BallDetection* d, const World& world) override {
    if (camera != 0 || (frame && std::abs(at - want) >= std::abs(t - want))) return;
    frame = f;
    detection = d != nullptr ? std::optional<BallDetection>(*d) : std::nullopt;
    t = at;
    Eigen::Vector3d p = world.ball_position();
    for (std::size_t i = ball.size(); i-- > 0 && ball[i].first + 1e-9 >= at;) {  // between the steps around it
      const auto& [t1, p1] = ball[i];
      const auto& [t0, p0] = i > 0 ? ball[i - 1] : ball[i];
      p = t1 - t0 > 0.0 && at > t0 ? p0 + (p1 - p0) * ((at - t0) / (t1 - t0)) : p1;
    }
    truth_C = X_WC.inverse() * p;
  }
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
    flags_.define(o);
    o.option("--record", record_, "write the trial's replay file (MCAP) here").group("Output");
    o.option("--record-camera-frames", camera_frames_every_,
             "with --record and cameras: the replay also carries what they saw, each camera's image and depth every "
             "N-th frame (1: all) for Foxglove's Image panel, with every frame's detection; 0: none")
        .range(0, 1000000)
        .group("Output");
    o.option("--camera-frame-budget", camera_frame_budget_mb_,
             "the most the replay's camera images may take, MB; frames past it are left out (and counted)")
        .range(0.0, 1e5)
        .group("Output");
    o.option("--thumbnail", thumbnail_, "write a 320x240 PNG of the moment that explains the outcome here")
        .group("Output");
    o.option("--camera-view", camera_view_,
             "write a PNG of what the first camera saw nearest --camera-view-time, with the detection over it")
        .group("Output");
    o.option("--camera-view-time", camera_view_time_, "s since release").range(0.0, 60.0).group("Output");
    o.flag("--json", json_, "print the result as one JSON object").group("Output");
    o.footer(planner_spec_help() + controller_spec_help());
  }
  int run(const Context& ctx, const Options& o) override {
    const RunFlags::Resolved r = flags_.resolve(o);
    const RecordedFlight* flight = r.flight ? &*r.flight : nullptr;
    std::optional<ReplayRecorder> recorder;
    if (camera_frames_every_ > 0 && (record_.empty() || r.trial.sensing != "cameras"))
      throw InputError("--record-camera-frames: needs --record and a trial that sees by camera (--camera)");
    if (!record_.empty()) recorder.emplace(record_, r.setup.model, r.setup.description, r.trial, r.ball_throw, flight);
    if (recorder && camera_frames_every_ > 0)
      recorder->record_camera_frames(camera_frames_every_, static_cast<std::uint64_t>(camera_frame_budget_mb_ * 1e6));
    TraceObserver trace(r.trial);
    std::vector<TrialObserver*> observers;
    if (recorder) observers.push_back(&*recorder);
    if (!thumbnail_.empty()) observers.push_back(&trace);
    CameraViewPicker view;
    view.want = camera_view_time_;
    if (!camera_view_.empty()) {
      if (r.trial.sensing != "cameras")
        throw InputError("--camera-view: the trial sees the ball by motion capture; give it a camera (--camera)");
      observers.push_back(&view);
    }
    TrialObservers all(observers);
    const std::unique_ptr<CameraRenderer> cameras =
        r.trial.sensing == "cameras" ? thread_world_cameras(r.setup.description, r.trial) : nullptr;
    const TrialResult result =
        flight ? run_trial(r.setup.model, r.setup.description, r.trial, *flight, &all, cameras.get())
               : run_trial(r.setup.model, r.setup.description, r.trial, r.ball_throw, &all, cameras.get());
    print_trial(ctx.out, result, r.ball_throw, r.trial, json_, flight);
    if (recorder) {
      ctx.err << "catchsim: recorded " << record_ << " (" << recorder->bytes_written() << " bytes";
      if (camera_frames_every_ > 0) {
        ctx.err << "; " << recorder->camera_frames_written() << " camera frames";
        if (recorder->camera_frames_over_budget() > 0)
          ctx.err << ", " << recorder->camera_frames_over_budget() << " more left out past the " << camera_frame_budget_mb_
                  << " MB budget";
      }
      ctx.err << ")\n";
    }
    if (!thumbnail_.empty()) {
      const auto renderer = make_renderer();
      write_png(thumbnail(*renderer, trace.trace, r.setup.model, r.setup.description,
                          explaining_moment(trace.trace, r.setup.model, r.setup.description)),
                thumbnail_);
      ctx.err << "catchsim: thumbnail " << thumbnail_ << "\n";
    }
    if (!camera_view_.empty()) write_camera_view(ctx, r.trial, view);
    return 0;
  }

 private:
  void write_camera_view(const Context& ctx, const TrialConfig& trial, const CameraViewPicker& view) const {
    if (!view.frame)
      throw InputError("--camera-view: the camera took no frame before the trial ended at that time");
    const CameraParams& camera = trial.cameras.front();
    char caption[200];
    if (view.detection)
      std::snprintf(caption, sizeof caption, "%s at t = %.3f s, ball %.2f m away: %.0f px, %.1f cm from its centre (reports %.1f cm)",
                    camera.name.c_str(), view.t, view.truth_C.norm(), view.detection->pixels,
                    1e2 * (view.detection->p_C - view.truth_C).norm(), 1e2 * view.detection->sigma);
    else {
      Eigen::Vector2d px;
      const bool framed = project(camera, view.truth_C, px) && px.x() >= 0.0 && px.y() >= 0.0 && px.x() < camera.width &&
                          px.y() < camera.height;
      std::snprintf(caption, sizeof caption, "%s at t = %.3f s, ball %.2f m away: not detected%s", camera.name.c_str(),
                    view.t, view.truth_C.norm(), framed ? "" : " (outside the frame)");
    }
    write_png(camera_view(camera, *view.frame, view.detection ? &*view.detection : nullptr, &view.truth_C,
                          trial.world.ball.radius, caption),
              camera_view_);
    ctx.err << "catchsim: camera view " << camera_view_ << " (" << caption << ")\n";
  }

  RunFlags flags_;
  std::string record_, thumbnail_, camera_view_;
  double camera_view_time_ = 0.5;
  int camera_frames_every_ = 0;
  double camera_frame_budget_mb_ = 100.0;
  bool json_ = false;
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
                                   static_cast<const TrialSummary&>(r)})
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
  if (r.planned_catch_time >= 0.0) {
    std::snprintf(buf, sizeof buf, "planned catch time: %.3f s after release\n", r.planned_catch_time);
    out << buf;
  }
  std::snprintf(buf, sizeof buf, "closest approach of ball and catch point: %.1f mm at %.3f s\n",
                1e3 * r.closest_distance, r.closest_time);
  out << buf;
  std::snprintf(buf, sizeof buf, "plans: %d (%d re-plans found nothing and kept the previous plan)\n", r.plans,
                r.plan_failures);
  out << buf;
  std::snprintf(buf, sizeof buf, "planner compute: mean %.3f ms, max %.3f ms (measured; the loop %s %.1f ms)\n",
                r.mean_plan_ms, r.max_plan_ms,
                c.measured_plan_latency ? "followed it, at least" : "models", 1e3 * c.plan_latency);
  out << buf;
  std::snprintf(buf, sizeof buf, "arm tracking error: max %.4f rad; trial ended at %.3f s\n", r.max_tracking_error,
                r.end_time);
  out << buf;
}

}  // namespace catchsim::app
