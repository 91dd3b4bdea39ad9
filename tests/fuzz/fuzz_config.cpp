// fuzz_config: the configuration parsers. The first input byte selects the parser ('0'..'8';
// every other byte value maps onto these, counted from '0' modulo 9), the rest is the input:
//   '0' catchsim::parse_robot_model            (assets/robot/*.json)
//   '1' catchsim::trial_config_from_json       (a replay header's "config")
//   '2' catchsim::throw_from_json              (a replay header's "throw")
//   '3' catchsim::load_throw_distribution      (assets/throws/*.json; from a file, for the shipped robot)
//   '4' catchsim::load_ball_params             (assets/ball.json; from a file)
//   '5' catchsim::make_planner                 (a planner spec, "ds(0.05,0.05,0.05)", "sqp:max_evals=50")
//   '6' catchsim::read_scenario                (a --config file or a campaign's manifest.json; from a file)
//   '7' a catchsim::TrialRecord                (a line of a campaign's results.jsonl)
//   '8' a sweep's --param specs, one per line  (parse_sweep_param, sweep_points, apply_sweep_point
//                                               on the defaults and fig5, make_planner for planner=)
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError. Also
// invariants: a trial configuration, throw, scenario or trial record that parses writes back to
// JSON that parses to the same JSON, as replay files, manifests and --resume rely on; a
// distribution that loads resolves and describes a throw; a sweep parameter that parses writes
// back to the same JSON (a sweep's manifest holds them), and a point that applies validates.

#include "catchsim/experiments/store.hpp"
#include "catchsim/experiments/sweep.hpp"
#include "catchsim/throws/throws.hpp"
#include "catchsim/sim/trial.hpp"
#include "catchsim/planners/planner.hpp"
#include "catchsim/robot/robot_model.hpp"
#include "catchsim/robot/types.hpp"
#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace {

using catchsim::InputError;

constexpr const char* kTarget = "fuzz_config";

const catchsim::RobotModel& robot() {
  static const catchsim::RobotModel model =
      catchsim::load_robot_model(std::string(CATCHSIM_ASSETS_DIR) + "/robot/ur10_ridgeback.json");
  return model;
}

const catchsim::ThrowDistribution& fig5() {
  static const catchsim::ThrowDistribution d =
      catchsim::load_throw_distribution(std::string(CATCHSIM_ASSETS_DIR) + "/throws/fig5.json", robot());
  return d;
}

/// Re-reads what a writer produced from a parsed value; it must parse and write the same again.
template <typename Parse, typename Write>
void round_trip(const char* what, const std::string& written, Parse parse, Write write) {
  std::string again;
  try {
    again = write(parse(written, "round trip"));
  } catch (const InputError& e) {
    catchsim::fuzz::invariant_failed(kTarget, std::string(what) + " written from a parsed value does not parse: " +
                                                  e.what() + "\nwritten: " + written);
  }
  if (again != written)
    catchsim::fuzz::invariant_failed(kTarget, std::string(what) + " does not round-trip:\nfirst:  " + written +
                                                  "\nsecond: " + again);
}

/// Any struct with a field list, read strictly from JSON text.
template <typename T>
T parse_as(const std::string& text, const std::string& where) {
  T v;
  catchsim::fields::from_json(text, where, v);
  return v;
}

void run(unsigned which, const std::uint8_t* data, std::size_t size) {
  const std::string text = catchsim::fuzz::as_string(data, size);
  switch (which) {
    case 0:
      (void)catchsim::parse_robot_model(text, "fuzz.json");
      break;
    case 1: {
      const catchsim::TrialConfig c = catchsim::trial_config_from_json(text, "fuzz");
      round_trip("trial config", catchsim::trial_config_json(c), catchsim::trial_config_from_json,
                 [](const catchsim::TrialConfig& x) { return catchsim::trial_config_json(x); });
      break;
    }
    case 2: {
      const catchsim::Throw t = catchsim::throw_from_json(text, "fuzz");
      round_trip("throw", catchsim::throw_json(t), catchsim::throw_from_json,
                 [](const catchsim::Throw& x) { return catchsim::throw_json(x); });
      break;
    }
    case 3: {
      const std::string path = catchsim::fuzz::write_scratch("distribution.json", data, size);
      const catchsim::ThrowDistribution d = catchsim::load_throw_distribution(path, robot());
      (void)catchsim::resolve_throw(d, 1, 0);
      (void)catchsim::describe(d);
      break;
    }
    case 4: {
      const std::string path = catchsim::fuzz::write_scratch("ball.json", data, size);
      (void)catchsim::load_ball_params(path);
      break;
    }
    case 5:
      (void)catchsim::make_planner(text, robot());
      break;
    case 6: {
      catchsim::Scenario s;
      catchsim::read_scenario(catchsim::fuzz::write_scratch("scenario.json", data, size), s);
      round_trip("scenario", catchsim::fields::to_json(s), parse_as<catchsim::Scenario>,
                 [](const catchsim::Scenario& x) { return catchsim::fields::to_json(x); });
      break;
    }
    case 7: {
      const catchsim::TrialRecord r = parse_as<catchsim::TrialRecord>(text, "fuzz");
      round_trip("trial record", catchsim::fields::to_json(r), parse_as<catchsim::TrialRecord>,
                 [](const catchsim::TrialRecord& x) { return catchsim::fields::to_json(x); });
      break;
    }
    default: {
      // As `catchsim sweep` reads its flags: at most a few parameters, each a line.
      std::vector<catchsim::SweepParam> params;
      std::istringstream lines(text);
      for (std::string line; params.size() < 4 && std::getline(lines, line);) {
        params.push_back(catchsim::parse_sweep_param(line));
        round_trip("sweep parameter", catchsim::fields::to_json(params.back()), parse_as<catchsim::SweepParam>,
                   [](const catchsim::SweepParam& x) { return catchsim::fields::to_json(x); });
      }
      const std::vector<std::vector<std::string>> points = catchsim::sweep_points(params);
      // The first points are enough to reach every value's parser; a grid may hold 10,000.
      for (std::size_t k = 0; k < points.size() && k < 16; ++k) {
        catchsim::Scenario s;
        catchsim::ThrowDistribution d = fig5();
        catchsim::apply_sweep_point(params, points[k], s, d);
        for (const std::string& spec : s.campaign.planners) (void)catchsim::make_planner(spec, robot());
        (void)catchsim::resolve_throw(d, 1, 0);
      }
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)robot();  // once, outside the measured runs
  (void)fig5();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  try {
    run(catchsim::fuzz::selector(data[0], 9), data + 1, size - 1);
  } catch (const InputError&) {
  }
  return 0;
}
