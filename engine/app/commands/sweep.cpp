// catchsim sweep: the same throws under each value of configuration fields, with a table and a figure.

#include "commands.hpp"

#include "catchsim/viz/camera_render.hpp"
#include "catchsim/throws/limits.hpp"

#include "../scenario_flags.hpp"

#include "catchsim/experiments/sweep.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/planners/registry.hpp"
#include "catchsim/viz/sweep_report.hpp"


namespace catchsim::app {
namespace {

class SweepCommand final : public Command {
 public:
  explicit SweepCommand(const Context& context) : flags_(context) {}
  const char* name() const override { return "sweep"; }
  const char* summary() const override {
    return "The same throws for each value (or grid of values) of configuration fields: one campaign per point in "
           "OUT/points/, resumable and shardable, and a table of success with its 95 % interval, failure modes and "
           "plan time per point and planner (OUT/sweep.txt, .csv, sweep_summary.json) with its figure (OUT/sweep.png, "
           ".svg, .pdf; its data OUT/sweep_figure.csv).";
  }
  void define(Options& o) override {
    o.option("--param", params_, "NAME=V1,V2,... or NAME=LO:HI:N, repeat for a grid. NAME is a field of the "
                                 "scenario's trial section (mocap.latency, mocap.noise_sigma, mocap.dropout, "
                                 "world.contact.physics_dt, cup.surface.restitution, cameras[0].rate_hz, ...), planner, "
                                 "distribution.FIELD, or camera (names under assets/cameras/ or files: the trial sees by "
                                 "that camera alone)")
        .required()
        .group("Sweep");
    o.option("--throws", throws_, "throws per point: trial indices 0..N-1, the same at every point").group("Throws");
    o.option("--planner", planners_, "planner spec, repeat for several").shown_default("ds and sqp").group("Planning");
    flags_.define(o, ScenarioFlags::kSimulation | ScenarioFlags::kDistribution);
    o.option("--jobs", jobs_, "worker threads (0 = all cores); results do not depend on it")
        .range(0, kMaxJobs).group("Running");
    o.option("--out", out_, "output directory").group("Running");
    o.flag("--resume", resume_, "continue the sweep in --out: every point's campaign resumes, none is lost or rerun")
        .group("Running");
    o.option("--shard", shard_, "run only trial indices i with i % N == I of every point, as I/N")
        .shown_default("0/1")
        .group("Running");
    define_progress(o, progress_);
    o.footer(planner_spec_help() + controller_spec_help());
  }
  int run(const Context& ctx, const Options& o) override {
    ScenarioFlags::Setup setup = flags_.resolve(o);
    CampaignSettings& c = setup.scenario.campaign;
    if (o.given("--throws")) c.throws = throws_;
    if (!planners_.empty()) c.planners = planners_;
    if (o.given("--shard")) parse_shard(shard_, c.shard_index, c.shard_count);
    SweepConfig config;
    for (const std::string& p : params_) config.params.push_back(parse_sweep_param(p));
    for (const SweepParam& p : config.params)
      if (p.name == "planner" && !planners_.empty())
        throw InputError("sweep: --param planner and --planner exclude each other");
    const ThrowDistribution distribution = flags_.distribution(setup);
    flags_.hash_inputs(setup);
    config.scenario = setup.scenario;
    config.jobs = checked_jobs(ctx, jobs_);
    config.out_dir = out_;
    config.resume = resume_;
    config.on_progress = ctx.on_progress;
    config.notes = &ctx.err;
    config.cameras = [&setup](const TrialConfig& tc) { return thread_world_cameras(setup.description, tc); };
    config.camera_named = [&ctx](const std::string& name) {
      return load_camera(find_named_asset(ctx.assets, "cameras", name, "camera"));
    };
    std::ostream* progress = progress_stream(ctx, progress_, config.progress_style);
    SweepSummary summary;
    try {
      summary = run_sweep(setup.model, setup.description, distribution, config, progress);
    } catch (const CampaignStopped& e) {  // a point stopped by the callback: the sweep stops there
      ctx.err << "catchsim: " << e.what() << "\n";
      return kExitStopped;
    }
    const Figure figure = sweep_figure(summary);
    write_figure(figure, out_ + "/sweep", kPng | kSvg | kPdf);
    fields::write_file(out_ + "/sweep_figure.csv", figure.data.csv());  // sweep.csv is the table's
    print_sweep_summary(summary, ctx.out);
    ctx.out << "figure: " << out_ << "/sweep.png\n";
    return 0;
  }

 private:
  std::vector<std::string> params_, planners_;
  int throws_ = 100, jobs_ = 0;
  std::string out_ = "sweep", shard_, progress_ = "auto";
  bool resume_ = false;
  ScenarioFlags flags_;
};

}  // namespace

std::unique_ptr<Command> sweep_command(const Context& context) { return std::make_unique<SweepCommand>(context); }

}  // namespace catchsim::app
