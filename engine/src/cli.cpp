// The catchsim command-line program. This is the only translation unit that includes CLI11.

#include "catchsim/engine/bench_planners.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/robot_model.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>
#include <string>

#ifndef CATCHSIM_ASSETS_DIR
#error "CATCHSIM_ASSETS_DIR must be defined by the build"
#endif
#ifndef CATCHSIM_VERSION
#error "CATCHSIM_VERSION must be defined by the build"
#endif

namespace {

std::string assets_dir() {
  const char* env = std::getenv("CATCHSIM_ASSETS");
  return env != nullptr && *env != '\0' ? env : CATCHSIM_ASSETS_DIR;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    const catchsim::RobotModel model = catchsim::load_robot_model(robot_path);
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
      const catchsim::BenchReport report = catchsim::run_bench_planners(model, bench, &std::cerr);
      catchsim::print_bench_table(report, std::cout);
      if (!bench_json.empty()) catchsim::write_bench_json(report, bench_json);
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
