// The catchsim command-line program. This is the only translation unit that includes CLI11.

#include "catchsim/experiments/bench_planners.hpp"
#include "catchsim/viz/bench_render.hpp"
#include "catchsim/record/bench_replay.hpp"
#include "catchsim/sim/bench_trial.hpp"
#include "catchsim/experiments/campaign.hpp"
#include "catchsim/sim/mesh.hpp"
#include "catchsim/record/recorder.hpp"
#include "catchsim/record/replay_tools.hpp"
#include "catchsim/viz/report.hpp"
#include "catchsim/viz/thumbnail.hpp"
#include "catchsim/experiments/throws.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/replays/inspect.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include <unistd.h>

#ifndef CATCHSIM_VERSION
#error "CATCHSIM_VERSION must be defined by the build"
#endif

namespace {

/// share/catchsim beside the program's bin/: the installed tree, and the build tree laid out alike.
std::string data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "share" / "catchsim").string();
}

std::string assets_dir() {
  const char* env = std::getenv("CATCHSIM_ASSETS");
  return env != nullptr && *env != '\0' ? env : data_dir() + "/assets";
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// Parses exactly n comma-separated finite numbers given to `flag`, `layout` naming them.
std::vector<double> parse_numbers(const char* flag, const std::string& text, int n, const char* layout) {
  std::vector<double> v;
  std::size_t start = 0;
  for (int i = 0; i < n; ++i) {
    const std::size_t comma = text.find(',', start);
    const std::string cell = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    v.push_back(std::strtod(cell.c_str(), &end));
    if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(v.back()))
      throw catchsim::InputError(std::string(flag) + ": value " + std::to_string(i + 1) + " '" + cell +
                                 "' is not a finite number (expected " + layout + ")");
    if ((comma == std::string::npos) != (i == n - 1))
      throw catchsim::InputError(std::string(flag) + ": expected " + std::to_string(n) +
                                 " comma-separated values, got '" + text + "'");
    start = comma + 1;
  }
  return v;
}

catchsim::Throw parse_throw(const std::string& text) {
  const std::vector<double> v = parse_numbers("--throw", text, 6, "px,py,pz,vx,vy,vz");
  catchsim::Throw t;
  t.p = Eigen::Vector3d(v[0], v[1], v[2]);
  t.v = Eigen::Vector3d(v[3], v[4], v[5]);
  return t;
}

Eigen::Vector3d parse_vector3(const char* flag, const std::string& text) {
  const std::vector<double> v = parse_numbers(flag, text, 3, "x,y,z");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

void print_trial(const catchsim::TrialResult& r, const catchsim::Throw& t, const catchsim::TrialConfig& c,
                 bool as_json) {
  if (as_json) {
    nlohmann::json j;
    j["outcome"] = catchsim::to_string(r.outcome);
    j["planner"] = c.planner;
    j["estimator"] = catchsim::to_string(c.estimator.model);
    j["seed"] = c.seed;
    j["index"] = c.index;
    j["throw"] = {{"p", {t.p.x(), t.p.y(), t.p.z()}}, {"v", {t.v.x(), t.v.y(), t.v.z()}}};
    j["catch_time"] = r.catch_time;
    j["closest_distance"] = r.closest_distance;
    j["closest_time"] = r.closest_time;
    j["end_time"] = r.end_time;
    j["plans"] = r.plans;
    j["plan_failures"] = r.plan_failures;
    j["mean_plan_ms"] = r.mean_plan_ms;
    j["max_plan_ms"] = r.max_plan_ms;
    j["max_tracking_error"] = r.max_tracking_error;
    std::cout << j.dump() << "\n";
    return;
  }
  std::printf("outcome: %s (planner %s, estimator %s, seed %llu, index %llu)\n", catchsim::to_string(r.outcome),
              c.planner.c_str(), catchsim::to_string(c.estimator.model), static_cast<unsigned long long>(c.seed),
              static_cast<unsigned long long>(c.index));
  std::printf("throw: p = (%.3f, %.3f, %.3f) m, v = (%.3f, %.3f, %.3f) m/s\n", t.p.x(), t.p.y(), t.p.z(), t.v.x(),
              t.v.y(), t.v.z());
  if (r.catch_time >= 0.0) std::printf("planned catch time: %.3f s after release\n", r.catch_time);
  std::printf("closest approach of ball and catch point: %.1f mm at %.3f s\n", 1e3 * r.closest_distance, r.closest_time);
  std::printf("plans: %d (%d re-plans found nothing and kept the previous plan)\n", r.plans, r.plan_failures);
  std::printf("planner compute: mean %.3f ms, max %.3f ms (measured; the loop models %.1f ms)\n", r.mean_plan_ms,
              r.max_plan_ms, 1e3 * c.plan_latency);
  std::printf("arm tracking error: max %.4f rad; trial ended at %.3f s\n", r.max_tracking_error, r.end_time);
}

/// Validates one input file by its kind (extension, and for JSON the fields it has); returns the
/// kind, or throws InputError naming the file and the problem.
std::string check_file(const std::string& path, const catchsim::RobotModel& model) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".urdf") {
    const catchsim::RobotDescription d = catchsim::load_robot_description(path);
    return "URDF, " + std::to_string(d.links.size()) + " links, " + std::to_string(d.joints.size()) + " joints";
  }
  if (ext == ".mcap") {
    const catchsim::replay::Replay r = catchsim::replay::read(path);
    (void)catchsim::trial_config_from_json(r.header.config_json, path + ": catchsim.header config");
    return "replay, " + std::to_string(r.states.size()) + " state samples";
  }
  if (ext == ".json") {
    std::ifstream in(path);
    if (!in) throw catchsim::InputError(path + ": cannot open");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw catchsim::InputError(path + ": malformed JSON: " + e.what());
    }
    if (!j.is_object()) throw catchsim::InputError(path + ": must be a JSON object");
    if (j.contains("ur10_dh")) return (void)catchsim::load_robot_model(path), "robot model";
    if (j.contains("release") || j.contains("kind"))
      return (void)catchsim::load_throw_distribution(path, model), "throw distribution";
    if (j.contains("radius") && j.contains("mass")) return (void)catchsim::load_ball_params(path), "ball";
    throw catchsim::InputError(path + ": not a config catchsim knows (robot model, throw distribution or ball)");
  }
  const catchsim::Mesh m = catchsim::load_mesh(path);
  return "mesh, " + std::to_string(m.indices.size() / 3) + " triangles";
}

/// The estimator assumes the sensor's noise; the floor keeps its filter well posed for a
/// noise-free sensor.
void set_estimator(catchsim::TrialConfig& trial, const std::string& model) {
  trial.estimator.model = catchsim::parse_ball_model(model);
  trial.estimator.noise_sigma = std::max(trial.mocap.noise_sigma, 1e-4);
}

}  // namespace

int main(int argc, char** argv) {
  // Mesa's llvmpipe rasterizes in the drawing thread unless the user says otherwise: catchsim draws
  // small pictures from as many threads as there are cores, and llvmpipe's own rasterizer threads
  // then only contend (a 200-throw campaign with thumbnails: +22-29 % with them, +0-6 % without).
  // Set before any thread starts and before EGL reads it.
  setenv("LP_NUM_THREADS", "0", 0);
  CLI::App app{"catchsim: robot ball catching with a UR10 on an omnidirectional base.\n"
               "Simulation, planners (discrete search, SQP) and benchmarks."};
  app.set_version_flag("--version", std::string(CATCHSIM_VERSION));
  app.require_subcommand(1);
  app.footer("Run 'catchsim SUBCOMMAND --help' for the flags of each subcommand.");
  std::string robot_path = assets_dir() + "/robot/ur10_ridgeback.json";
  app.add_option("--robot", robot_path, "robot description (JSON); CATCHSIM_ASSETS moves the default")
      ->capture_default_str();

  catchsim::BenchConfig bench;
  std::string bench_json;
  std::string bench_planners = join(bench.planners, ";");
  auto* cmd_bench = app.add_subcommand(
      "bench-planners",
      "The paper's Table I: every planner on the same throws from the robot's start state, one "
      "thread; success, computation time and cost beside the paper's numbers.");
  cmd_bench->add_option("--throws", bench.throws, "number of generated throws")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd_bench->add_option("--seed", bench.seed, "seed of the generated throws")->capture_default_str();
  std::string bench_distribution = "table1";
  cmd_bench->add_option("--distribution", bench_distribution,
                        "throw distribution (name under assets/throws/ or a file); a thrower's release is the planning instant")
      ->capture_default_str();
  cmd_bench->add_option("--throws-file", bench.throws_file,
                        "CSV of throws instead (header px,py,pz,vx,vy,vz; world frame, t = 0)")
      ->check(CLI::ExistingFile);
  cmd_bench->add_option("--threshold-ms", bench.threshold_ms,
                        "computation threshold: a plan slower than this is a failure")
      ->capture_default_str();
  cmd_bench->add_option("--planners", bench_planners,
                        "planner specs separated by ; (see below)")
      ->capture_default_str();
  cmd_bench->add_option("--json", bench_json, "also write the table as JSON to this file");
  cmd_bench->footer(catchsim::planner_spec_help());

  catchsim::TrialConfig trial;
  std::string run_throw;
  std::string ball_path = assets_dir() + "/ball.json";
  std::string urdf_path = assets_dir() + "/robot/ur10_ridgeback.urdf";
  std::string links_path = assets_dir() + "/robot/links.json";
  bool run_json = false, run_drag = false;
  auto* cmd_run = app.add_subcommand(
      "run", "One closed-loop catch in the Bullet world: motion capture, Kalman filter and parabola fit, "
             "re-planning on every estimate, PD through the joint motors; prints the outcome.");
  cmd_run->add_option("--planner", trial.planner, "planner spec (see below)")->capture_default_str();
  cmd_run->add_option("--throw", run_throw,
                      "release state px,py,pz,vx,vy,vz in the world (default: the nominal fig5-like throw)");
  cmd_run->add_option("--seed", trial.seed, "seed of the sensor noise")->capture_default_str();
  cmd_run->add_option("--index", trial.index, "trial index (with the seed, selects the noise)")->capture_default_str();
  cmd_run->add_option("--noise", trial.mocap.noise_sigma, "motion-capture noise sigma, m")->capture_default_str();
  cmd_run->add_option("--rate", trial.mocap.rate_hz, "motion-capture rate, Hz")->capture_default_str();
  cmd_run->add_option("--latency", trial.mocap.latency, "motion-capture latency, s")->capture_default_str();
  cmd_run->add_option("--dropout", trial.mocap.dropout, "probability that a sample is lost")->capture_default_str();
  std::string run_bias;
  cmd_run->add_option("--mocap-bias", run_bias, "calibration error bx,by,bz added to every sample, m");
  cmd_run->add_flag("--drag", run_drag, "quadratic air drag on the ball (overrides the ball file)");
  std::string run_estimator = "parabola";
  cmd_run->add_option("--estimator", run_estimator,
                      "ball model: parabola (the paper's fit over the last 30 states) or drag (EKF with "
                      "air drag, parabola fitted to the predicted flight)")->capture_default_str();
  cmd_run->add_option("--ball", ball_path, "ball description (JSON)")->capture_default_str();
  cmd_run->add_option("--urdf", urdf_path, "robot URDF for the physics")->capture_default_str();
  cmd_run->add_option("--plan-latency", trial.plan_latency,
                      "modelled planning time before a plan drives the robot, s")->capture_default_str();
  cmd_run->add_option("--max-time", trial.max_time, "simulated time limit after release, s")->capture_default_str();
  cmd_run->add_flag("--json", run_json, "print the result as one JSON object");
  std::string run_record, run_thumbnail;
  cmd_run->add_option("--record", run_record, "write the trial's replay file (MCAP) here");
  cmd_run->add_option("--thumbnail", run_thumbnail, "write a 320x240 PNG of the catch moment here");
  cmd_run->footer(catchsim::planner_spec_help());

  std::string run_distribution;
  cmd_run->add_option("--distribution", run_distribution,
                      "draw the throw from this distribution (name under assets/throws/ or a file), with --seed and --index");

  std::string throws_distribution = "fig5", throws_out;
  int throws_count = 1000;
  std::uint64_t throws_seed = 1;
  auto* cmd_throws = app.add_subcommand(
      "throws", "Sample a throw distribution and print its statistics (speed, flight time, release and "
                "arrival spread); optionally write the throws as CSV.");
  cmd_throws->add_option("--distribution", throws_distribution, "name under assets/throws/ or a file")->capture_default_str();
  cmd_throws->add_option("--count", throws_count, "throws to sample")->capture_default_str();
  cmd_throws->add_option("--seed", throws_seed, "campaign seed")->capture_default_str();
  cmd_throws->add_option("--out", throws_out, "write index,px,py,pz,vx,vy,vz,aim_x,aim_y,aim_z,flight_time");

  catchsim::CampaignConfig campaign;
  std::vector<std::string> campaign_planners;
  bool campaign_drag = false;
  auto* cmd_campaign = app.add_subcommand(
      "campaign", "Many throws of a distribution, every planner on the same throws, on all cores. One JSON "
                  "line per trial in OUT/results.jsonl, a manifest, and a summary at the end.");
  cmd_campaign->add_option("--throws", campaign.scenario.campaign.throws, "throws (trial indices 0..N-1)")->capture_default_str();
  cmd_campaign->add_option("--distribution", campaign.scenario.campaign.distribution, "name under assets/throws/ or a file")->capture_default_str();
  cmd_campaign->add_option("--planner", campaign_planners, "planner spec; repeat for several (default: ds and sqp)");
  cmd_campaign->add_option("--seed", campaign.scenario.campaign.seed, "campaign seed (throws and sensor noise)")->capture_default_str();
  cmd_campaign->add_option("--jobs", campaign.jobs, "worker threads (0 = all cores)")->capture_default_str();
  cmd_campaign->add_option("--out", campaign.out_dir, "output directory")->capture_default_str();
  cmd_campaign->add_flag("--resume", campaign.resume, "continue the campaign in --out: no trial lost, none run twice");
  cmd_campaign->add_option("--noise", campaign.scenario.trial.mocap.noise_sigma, "motion-capture noise sigma, m")->capture_default_str();
  cmd_campaign->add_flag("--drag", campaign_drag, "quadratic air drag on the ball");
  std::string campaign_estimator = "parabola";
  cmd_campaign->add_option("--estimator", campaign_estimator, "ball model: parabola or drag (see run)")
      ->capture_default_str();
  std::string campaign_record = "none";
  cmd_campaign->add_option("--record", campaign_record,
                           "write replay files to OUT/replays/: all trials, only the failed ones, or none")
      ->capture_default_str();
  bool campaign_thumbnails = false;
  cmd_campaign->add_flag("--thumbnails", campaign_thumbnails,
                         "a PNG of every trial's catch moment in OUT/thumbnails/, and OUT/failures.png");
  std::string campaign_progress = "auto";
  cmd_campaign->add_option("--progress", campaign_progress,
                           "progress on stderr: bar (live, for a terminal), lines (periodic), none, or auto (bar on a "
                           "terminal, lines otherwise)")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}))
      ->capture_default_str();
  std::string campaign_shard;
  cmd_campaign->add_option("--shard", campaign_shard,
                           "run only trial indices i with i % N == I, as I/N; auto/N takes I from "
                           "SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX (default: 0/1)");

  std::vector<std::string> merge_inputs;
  std::string merge_out;
  auto* cmd_merge = app.add_subcommand(
      "merge", "Join the output directories of a campaign's shards, checking that every trial index is "
               "present exactly once for every planner.");
  cmd_merge->add_option("--out", merge_out, "merged output directory")->required();
  cmd_merge->add_option("SHARD_DIR", merge_inputs, "shard output directories")->required();

  std::string summarize_dir;
  auto* cmd_summarize = app.add_subcommand("summarize", "Summarise a campaign directory's results.jsonl.");
  cmd_summarize->add_option("DIR", summarize_dir, "campaign output directory")->required();

  std::string dump_path;
  bool dump_salvage = false;
  auto* cmd_dump = app.add_subcommand(
      "mcap-dump", "Print any MCAP file's structure (schemas, channels, message counts, attachments, metadata, "
                   "statistics) as JSON, after checking every record and CRC.");
  cmd_dump->add_option("FILE", dump_path, "MCAP file")->required();
  cmd_dump->add_flag("--salvage", dump_salvage, "read what is intact of a damaged file");

  std::string replay_path, replay_diff, replay_planner, replay_record;
  bool replay_info = false, replay_salvage = false;
  auto* cmd_replay = app.add_subcommand(
      "replay", "Re-simulate a recorded trial and compare it with the recording (exit 3 on a mismatch, with the "
                "first divergence); or --info, --diff, or rerun its throw with another --planner.");
  cmd_replay->add_option("FILE", replay_path, "replay file (MCAP)")->required();
  cmd_replay->add_flag("--info", replay_info, "print a summary without simulating");
  cmd_replay->add_option("--diff", replay_diff, "compare with another replay file (exit 3 when they differ)");
  cmd_replay->add_option("--planner", replay_planner, "rerun the recorded throw with this planner spec instead");
  cmd_replay->add_option("--record", replay_record, "with --planner: record the new run here");
  cmd_replay->add_flag("--salvage", replay_salvage, "read what is intact of a damaged or cut-short file");

  std::string golden_dir = data_dir() + "/golden";
  bool golden_update = false;
  auto* cmd_golden = app.add_subcommand(
      "golden", "Check that every golden replay (replays/golden/cases.json) reproduces; --update re-records them.");
  cmd_golden->add_flag("--update", golden_update, "re-record every case (after an intended behaviour change)");
  cmd_golden->add_option("--dir", golden_dir, "golden directory")->capture_default_str();

  std::string thumbnail_replay, thumbnail_out, thumbnail_at = "catch";
  int thumbnail_width = 320, thumbnail_height = 240;
  auto* cmd_thumbnail = app.add_subcommand(
      "thumbnail", "Render a PNG of a recorded trial at the catch moment (or --at TIME): robot, cup, ball, observed, "
                   "true and predicted trajectories, planned catch point. Headless, through EGL.");
  cmd_thumbnail->add_option("REPLAY", thumbnail_replay, "replay file")->required();
  cmd_thumbnail->add_option("--out", thumbnail_out, "PNG to write (default: the replay's name with .png)");
  cmd_thumbnail->add_option("--at", thumbnail_at, "'catch' or a time in seconds after release")->capture_default_str();
  cmd_thumbnail->add_option("--width", thumbnail_width, "pixels")->check(CLI::Range(16, 4096))->capture_default_str();
  cmd_thumbnail->add_option("--height", thumbnail_height, "pixels")->check(CLI::Range(16, 4096))->capture_default_str();

  std::vector<std::string> check_files;
  auto* cmd_check = app.add_subcommand(
      "check", "Validate input files without running anything: URDFs (with their meshes), meshes (.obj .stl), "
               "robot models, throw distributions and ball files (.json), replays (.mcap). Exit 2 at the first bad one.");
  cmd_check->add_option("FILE", check_files, "files to check")->required();

  std::string report_dir;
  auto* cmd_report = app.add_subcommand(
      "report", "Write DIR/report.html for a campaign: summary table, the throws in 3D, success against speed and "
                "arrival point, compute time per planner, the failures' thumbnails; one self-contained page.");
  cmd_report->add_option("DIR", report_dir, "campaign output directory")->required();

  std::string plot_replay, plot_out;
  auto* cmd_plot = app.add_subcommand(
      "plot", "Plot a recorded trial's desired against actual joint positions (the paper's Fig. 6 and 7) as PNG.");
  cmd_plot->add_option("REPLAY", plot_replay, "replay file")->required();
  cmd_plot->add_option("--out", plot_out, "PNG to write (default: the replay's name with -joints.png)");

  int bench_render_renders = 50, bench_render_trials = 30;
  std::string bench_render_dir = "bench-render";
  auto* cmd_bench_render = app.add_subcommand(
      "bench-render", "EGL start-up, the cost of a 320x240 thumbnail, and what a thumbnail adds to a trial.");
  cmd_bench_render->add_option("--renders", bench_render_renders, "thumbnails to time")->capture_default_str();
  cmd_bench_render->add_option("--trials", bench_render_trials, "fig5 throws, alone and with a thumbnail")->capture_default_str();
  cmd_bench_render->add_option("--dir", bench_render_dir, "scratch directory")->capture_default_str();

  int bench_replay_trials = 50;
  std::string bench_replay_dir = "bench-replay";
  auto* cmd_bench_replay = app.add_subcommand(
      "bench-replay", "What recording adds to a trial, replay file sizes, and verification speed, over fig5 throws "
                      "with DS.");
  cmd_bench_replay->add_option("--trials", bench_replay_trials, "throws")->capture_default_str();
  cmd_bench_replay->add_option("--dir", bench_replay_dir, "scratch directory for the replay files")->capture_default_str();

  int bench_trials = 50;
  std::string bench_trial_planner = "ds";
  auto* cmd_bench_trial = app.add_subcommand(
      "bench-trial", "Cost of a closed-loop trial against its bare physics steps, with the breakdown "
                     "(physics, estimation, planning, control) and the real-time factor.");
  cmd_bench_trial->add_option("--trials", bench_trials, "nominal throws to run")->capture_default_str();
  cmd_bench_trial->add_option("--planner", bench_trial_planner, "planner spec")->capture_default_str();

  // CLI11 would only say that a subcommand is required.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->get_name() == argv[1];
    if (!known) {
      std::cerr << "catchsim: error: unknown command '" << argv[1] << "' (catchsim --help lists them)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // A trial configuration with the ball and cup of the chosen asset files, the rest at defaults.
  try {
    const catchsim::RobotModel model = catchsim::load_robot_model(robot_path);
    auto asset_trial_config = [&] {
      catchsim::TrialConfig c;
      c.world.ball = catchsim::load_ball_params(ball_path);
      c.cup = catchsim::load_cup_geometry(links_path, model);
      return c;
    };
    if (cmd_bench->parsed()) {
      // Specs contain commas (ds(0.1,0.1,0.05)), so the list separator is ';'.
      bench.planners.clear();
      std::string cur;
      for (char c : bench_planners + ";") {
        if (c == ';') {
          if (!cur.empty()) bench.planners.push_back(cur);
          cur.clear();
        } else {
          cur += c;
        }
      }
      if (bench.planners.empty()) throw catchsim::InputError("bench-planners: --planners is empty");
      if (bench.throws_file.empty())
        bench.distribution = catchsim::find_throw_distribution(assets_dir(), bench_distribution, model);
      const catchsim::BenchReport report = catchsim::run_bench_planners(model, bench, &std::cerr);
      catchsim::print_bench_table(report, std::cout);
      if (!bench_json.empty()) catchsim::write_bench_json(report, bench_json);
    }
    if (cmd_bench_trial->parsed()) {
      catchsim::TrialConfig c = asset_trial_config();
      c.planner = bench_trial_planner;
      const catchsim::RobotDescription description = catchsim::load_robot_description(urdf_path);
      catchsim::print_bench_trial(catchsim::run_bench_trial(model, description, c, bench_trials), c, std::cout);
    }
    if (cmd_check->parsed()) {
      for (const std::string& f : check_files) {
        const std::string kind = check_file(f, model);
        std::cout << "ok: " << f << " (" << kind << ")\n";
      }
    }
    if (cmd_report->parsed()) {
      const catchsim::ReportSummary rep = catchsim::write_campaign_report(report_dir, "", assets_dir());
      std::cout << "report " << rep.path << ": " << rep.images << " images, " << rep.failure_thumbnails
                << " failure thumbnails" << (rep.rendered_3d ? "" : "; no 3D picture: " + rep.note) << "\n";
    }
    if (cmd_plot->parsed()) {
      const catchsim::replay::Replay rec = catchsim::replay::read(plot_replay);
      if (plot_out.empty())
        plot_out = (std::filesystem::path(plot_replay).parent_path() /
                    (std::filesystem::path(plot_replay).stem().string() + "-joints.png"))
                       .string();
      catchsim::write_png(catchsim::joint_tracking_plot(rec), plot_out);
      std::cout << "plot " << plot_out << "\n";
    }
    if (cmd_bench_render->parsed()) {
      const catchsim::TrialConfig c = asset_trial_config();
      const catchsim::RobotDescription description = catchsim::load_robot_description(urdf_path);
      catchsim::print_bench_render(
          catchsim::run_bench_render(model, description, catchsim::find_throw_distribution(assets_dir(), "fig5", model), c,
                                     bench_render_renders, bench_render_trials, bench_render_dir),
          std::cout);
    }
    if (cmd_bench_replay->parsed()) {
      const catchsim::TrialConfig c = asset_trial_config();
      const catchsim::RobotDescription description = catchsim::load_robot_description(urdf_path);
      catchsim::print_bench_replay(
          catchsim::run_bench_replay(model, description, catchsim::find_throw_distribution(assets_dir(), "fig5", model), c,
                                     bench_replay_trials, bench_replay_dir, assets_dir() + "/robot"),
          std::cout);
    }
    if (cmd_throws->parsed()) {
      const catchsim::ThrowDistribution d = catchsim::find_throw_distribution(assets_dir(), throws_distribution, model);
      catchsim::print_throw_statistics(d, catchsim::throw_statistics(d, throws_seed, throws_count), throws_seed, std::cout);
      if (!throws_out.empty()) {
        std::ofstream csv(throws_out);
        if (!csv) throw catchsim::InputError(throws_out + ": cannot write");
        csv << "index,px,py,pz,vx,vy,vz,aim_x,aim_y,aim_z,flight_time\n";
        csv.precision(17);
        for (int i = 0; i < throws_count; ++i) {
          const catchsim::ResolvedThrow t = catchsim::resolve_throw(d, throws_seed, static_cast<std::uint64_t>(i));
          csv << i << "," << t.release.p.x() << "," << t.release.p.y() << "," << t.release.p.z() << ","
              << t.release.v.x() << "," << t.release.v.y() << "," << t.release.v.z() << "," << t.aim.x() << ","
              << t.aim.y() << "," << t.aim.z() << "," << t.flight_time << "\n";
        }
        if (!csv.flush()) throw catchsim::InputError(throws_out + ": write failed");
      }
    }
    if (cmd_campaign->parsed()) {
      if (!campaign_planners.empty()) campaign.scenario.campaign.planners = campaign_planners;
      if (!campaign_shard.empty()) catchsim::parse_shard(campaign_shard, campaign.scenario.campaign.shard_index, campaign.scenario.campaign.shard_count);
      campaign.scenario.trial.world.ball = catchsim::load_ball_params(ball_path);
      if (campaign_drag) campaign.scenario.trial.world.ball.drag = true;
      set_estimator(campaign.scenario.trial, campaign_estimator);
      campaign.scenario.trial.cup = catchsim::load_cup_geometry(links_path, model);
      const catchsim::ThrowDistribution d = catchsim::find_throw_distribution(assets_dir(), campaign.scenario.campaign.distribution, model);
      const catchsim::RobotDescription description = catchsim::load_robot_description(urdf_path);
      campaign.scenario.inputs = catchsim::hash_inputs(robot_path, urdf_path, links_path, ball_path, d.source, description);
      const catchsim::RecordMode record = catchsim::parse_record_mode(campaign_record);
      const bool bar = campaign_progress == "bar" || (campaign_progress == "auto" && isatty(STDERR_FILENO) == 1);
      campaign.progress_style = bar ? catchsim::ProgressStyle::Bar : catchsim::ProgressStyle::Lines;
      std::ostream* progress = campaign_progress == "none" ? nullptr : &std::cerr;
      std::vector<catchsim::ObserverFactory> observers;
      if (record != catchsim::RecordMode::None)
        observers.push_back(catchsim::campaign_recorders(record, campaign.out_dir, model, description));
      if (campaign_thumbnails)
        observers.push_back(catchsim::campaign_thumbnails(campaign.out_dir, model, description, progress));
      const catchsim::CampaignSummary s = catchsim::run_campaign(model, description, d, campaign, progress, observers);
      if (campaign_thumbnails)
        catchsim::write_contact_sheet(catchsim::read_results(campaign.out_dir + "/results.jsonl"), campaign.out_dir);
      catchsim::print_campaign_summary(s, std::cout);
    }
    if (cmd_summarize->parsed()) {
      const catchsim::CampaignSummary s = catchsim::summarize_campaign(summarize_dir);
      catchsim::print_campaign_summary(s, std::cout);
      catchsim::write_campaign_summary(s, summarize_dir);
    }
    if (cmd_dump->parsed()) {
      catchsim::mcap::ReadOptions options;
      options.salvage = dump_salvage;
      const catchsim::mcap::File f = catchsim::mcap::read_file(dump_path, options);
      std::cout << catchsim::mcap::structure_json(f) << "\n";
      if (!f.complete) std::cerr << "catchsim: salvaged: " << f.salvage_note << "\n";
    }
    if (cmd_merge->parsed()) catchsim::print_campaign_summary(catchsim::merge_campaigns(merge_inputs, merge_out), std::cout);
    if (cmd_run->parsed()) {
      trial.world.ball = catchsim::load_ball_params(ball_path);
      if (run_drag) trial.world.ball.drag = true;
      set_estimator(trial, run_estimator);
      if (!run_bias.empty()) trial.mocap.bias_W = parse_vector3("--mocap-bias", run_bias);
      trial.cup = catchsim::load_cup_geometry(links_path, model);
      const catchsim::RobotDescription description = catchsim::load_robot_description(urdf_path);
      catchsim::Throw t = catchsim::nominal_throw(model);
      if (!run_throw.empty() && !run_distribution.empty())
        throw catchsim::InputError("run: --throw and --distribution exclude each other");
      if (!run_throw.empty()) t = parse_throw(run_throw);
      if (!run_distribution.empty())
        t = catchsim::resolve_throw(catchsim::find_throw_distribution(assets_dir(), run_distribution, model), trial.seed, trial.index).release;
      std::optional<catchsim::ReplayRecorder> recorder;
      if (!run_record.empty()) recorder.emplace(run_record, model, description, trial, t);
      catchsim::TraceObserver trace(trial.world.ball.radius);
      std::vector<catchsim::TrialObserver*> observers;
      if (recorder) observers.push_back(&*recorder);
      if (!run_thumbnail.empty()) observers.push_back(&trace);
      catchsim::TrialObservers all(observers);
      const catchsim::TrialResult r = catchsim::run_trial(model, description, trial, t, &all);
      print_trial(r, t, trial, run_json);
      if (recorder) std::cerr << "catchsim: recorded " << run_record << " (" << recorder->bytes_written() << " bytes)\n";
      if (!run_thumbnail.empty()) {
        const auto renderer = catchsim::make_renderer();
        catchsim::write_png(
            catchsim::thumbnail(*renderer, trace.trace, model, description, catchsim::catch_moment(trace.trace)),
            run_thumbnail);
        std::cerr << "catchsim: thumbnail " << run_thumbnail << "\n";
      }
    }
    if (cmd_thumbnail->parsed()) {
      const catchsim::replay::Replay rec = catchsim::replay::read(thumbnail_replay);
      const catchsim::ReplayInputs in = catchsim::replay_inputs(rec, assets_dir() + "/robot");
      const catchsim::TrialTrace trace = catchsim::trace_of(rec, in.config);
      const double at = catchsim::parse_moment(trace, thumbnail_at);
      const auto renderer = catchsim::make_renderer();
      if (thumbnail_out.empty())
        thumbnail_out = std::filesystem::path(thumbnail_replay).replace_extension(".png").string();
      catchsim::write_png(
          catchsim::thumbnail(*renderer, trace, in.model, in.description, at, thumbnail_width, thumbnail_height),
          thumbnail_out);
      std::cout << "thumbnail " << thumbnail_out << " (" << renderer->description() << ")\n";
    }
    if (cmd_replay->parsed()) {
      catchsim::mcap::ReadOptions options;
      options.salvage = replay_salvage;
      const catchsim::replay::Replay r = catchsim::replay::read(replay_path, options);
      const std::string mesh_dir = assets_dir() + "/robot";
      if (replay_info) {
        catchsim::print_replay_info(r, std::cout);
      } else if (!replay_diff.empty()) {
        if (!catchsim::diff_replays(r, catchsim::replay::read(replay_diff, options), std::cout)) return 3;
      } else if (!replay_planner.empty()) {
        // What if another planner had caught the recorded throw, with everything else as recorded?
        catchsim::ReplayInputs in = catchsim::replay_inputs(r, mesh_dir);
        in.config.planner = replay_planner;
        std::optional<catchsim::ReplayRecorder> recorder;
        if (!replay_record.empty()) recorder.emplace(replay_record, in.model, in.description, in.config, in.ball_throw);
        const catchsim::TrialResult res =
            catchsim::run_trial(in.model, in.description, in.config, in.ball_throw, recorder ? &*recorder : nullptr);
        const nlohmann::json recorded = r.of(catchsim::replay::Topic::Outcome).empty()
                                            ? nlohmann::json(nullptr)
                                            : nlohmann::json::parse(r.of(catchsim::replay::Topic::Outcome)[0].second);
        std::cout << "recorded: " << r.header.planner << " -> "
                  << (recorded.is_object() ? recorded.value("outcome", "?") : std::string("(no outcome)")) << "\n";
        print_trial(res, in.ball_throw, in.config, false);
      } else {
        const catchsim::VerifyReport report = catchsim::verify_replay(r, mesh_dir);
        catchsim::print_verify_report(r, report, std::cout);
        if (!report.ok()) return 3;
      }
    }
    if (cmd_golden->parsed()) {
      if (golden_update) {
        const catchsim::TrialConfig defaults = asset_trial_config();
        const catchsim::RobotDescription description = catchsim::load_robot_description(urdf_path);
        std::filesystem::create_directories(golden_dir);
        std::cout << "golden replays in " << golden_dir << ":\n";
        catchsim::update_golden(catchsim::load_golden_cases(golden_dir + "/cases.json", defaults, model, assets_dir()),
                                model, description, golden_dir, std::cout);
      } else {
        int failed = 0, n = 0;
        const catchsim::RobotDescription description = catchsim::load_robot_description(urdf_path);
        for (const auto& g : catchsim::load_golden_cases(golden_dir + "/cases.json", asset_trial_config(), model,
                                                         assets_dir())) {
          const catchsim::replay::Replay r = catchsim::replay::read(golden_dir + "/" + g.name + ".mcap");
          const catchsim::VerifyReport report = catchsim::verify_replay(r, assets_dir() + "/robot", &description);
          ++n;
          failed += !report.ok();
          catchsim::print_verify_report(r, report, std::cout);
        }
        std::cout << "golden: " << n - failed << " of " << n << " replays reproduce\n";
        if (failed > 0) return 3;
      }
    }
  } catch (const catchsim::InputError& e) {
    std::cerr << "catchsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "catchsim: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
