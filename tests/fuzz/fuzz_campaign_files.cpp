// fuzz_campaign_files: the files a campaign directory and the golden replays hold beside the
// replays, each read as its command reads it. The first input byte selects the reader ('0'..'2',
// counted from '0' modulo 3), the rest is the file:
//   '0' a results.jsonl, through read_results and read_campaign_results against a 4-throw campaign
//       of ds and sqp (summarize, check, report, --resume)
//   '1' a golden cases.json, through load_golden_cases over the shipped assets (catchsim golden,
//       check): its names, ball/cup/distribution names and recordings confined to the assets
//   '2' a scenario or manifest, through read_scenario and then load_recorded_flights of its
//       recorded files (campaign --config M --resume); "@ASSETS@" in the input stands for the
//       shipped assets directory, so that seeds name the shipped recordings wherever they are built
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError. Also
// invariants: every record read_campaign_results keeps is one of the campaign's (planner, index)
// pairs, at most once; every golden case loaded is named plainly; no recording is read whose
// bytes do not hash to the manifest's hash.

#include "catchsim/experiments/campaign.hpp"
#include "catchsim/experiments/store.hpp"
#include "catchsim/record/replay_tools.hpp"
#include "catchsim/core/fields.hpp"
#include "catchsim/robot/robot_model.hpp"
#include "catchsim/robot/types.hpp"
#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

namespace {

using catchsim::InputError;

constexpr const char* kTarget = "fuzz_campaign_files";
const std::string kAssets = CATCHSIM_ASSETS_DIR;

const catchsim::RobotModel& robot() {
  static const catchsim::RobotModel model = catchsim::load_robot_model(kAssets + "/robot/ur10_ridgeback.json");
  return model;
}

catchsim::Scenario campaign() {
  catchsim::Scenario s;
  s.campaign.throws = 4;
  s.campaign.planners = {"ds", "sqp"};
  return s;
}

void results(const std::string& text) {
  const std::filesystem::path dir = catchsim::fuzz::scratch_dir() / "campaign";
  std::filesystem::create_directories(dir);
  catchsim::fields::write_file((dir / "results.jsonl").string(), text);
  (void)catchsim::read_results((dir / "results.jsonl").string());
  const catchsim::Scenario s = campaign();
  std::set<std::pair<int, std::string>> seen;
  for (const catchsim::TrialRecord& r : catchsim::read_campaign_results(dir.string(), s)) {
    if (r.index < 0 || r.index >= s.campaign.throws || (r.planner != "ds" && r.planner != "sqp"))
      catchsim::fuzz::invariant_failed(kTarget, "a record outside the campaign was kept: trial " +
                                                    std::to_string(r.index) + " of " + r.planner);
    if (!seen.insert({r.index, r.planner}).second)
      catchsim::fuzz::invariant_failed(kTarget, "a record was kept twice: trial " + std::to_string(r.index));
  }
}

void golden_cases(const std::uint8_t* data, std::size_t size) {
  const std::string path = catchsim::fuzz::write_scratch("cases.json", data, size);
  for (const catchsim::GoldenCase& g :
       catchsim::load_golden_cases(path, catchsim::golden_defaults(kAssets), robot(), kAssets)) {
    try {
      catchsim::fields::require_plain_name(g.name, "name");
    } catch (const InputError& e) {
      catchsim::fuzz::invariant_failed(kTarget, std::string("a golden case was loaded under a name that is a path: ") +
                                                    e.what());
    }
  }
}

void manifest(std::string text) {
  for (std::size_t at; (at = text.find("@ASSETS@")) != std::string::npos;) text.replace(at, 8, kAssets);
  const std::string path = (catchsim::fuzz::scratch_dir() / "manifest.json").string();
  catchsim::fields::write_file(path, text);
  catchsim::Scenario s;
  catchsim::read_scenario(path, s);
  if (s.recorded.files.empty()) return;
  (void)catchsim::load_recorded_flights(s.recorded, nullptr);
  // It loaded, so every file must hold the bytes the manifest names: a recording read whatever
  // its hash could be any file on the machine, its content shown in a message.
  for (const catchsim::InputFile& f : s.recorded.files)
    if (catchsim::content_hash(catchsim::fields::read_file(f.path, "recording", 1ull << 30)) != f.hash)
      catchsim::fuzz::invariant_failed(kTarget, "a recording was read though its hash is not the manifest's: " + f.path);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)robot();  // once, outside the measured runs
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  try {
    switch (catchsim::fuzz::selector(data[0], 3)) {
      case 0: results(catchsim::fuzz::as_string(data + 1, size - 1)); break;
      case 1: golden_cases(data + 1, size - 1); break;
      default: manifest(catchsim::fuzz::as_string(data + 1, size - 1)); break;
    }
  } catch (const InputError&) {
  }
  return 0;
}
