// fuzz_replay_tools: what `catchsim replay` does with a replay file after reading it, short of
// re-simulating: --info (print_replay_info), --diff against a golden replay (diff_replays), and
// the inputs a re-simulation is built from (replay_inputs: the attached robot JSON and URDF, the
// header's configuration and throw). The file is read with salvage, as `replay --salvage` does.
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError.

#include "catchsim/record/replay_tools.hpp"
#include "catchsim/replays/mcap.hpp"
#include "catchsim/replays/replay.hpp"
#include "catchsim/robot/types.hpp"
#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

namespace {

namespace mcap = catchsim::mcap;
namespace replay = catchsim::replay;

const std::string& mesh_dir() {
  static const std::string dir = std::string(CATCHSIM_ASSETS_DIR) + "/robot";
  return dir;
}

/// The other side of --diff: a replay the project ships.
const replay::Replay& reference() {
  static const replay::Replay r =
      replay::read(std::string(CATCHSIM_ASSETS_DIR) + "/../replays/golden/ds_nominal_caught.mcap");
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)reference();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mcap::ReadOptions options;
  options.salvage = true;
  options.max_chunk_bytes = 16ull << 20;  // bounds what a zstd bomb can make the reader allocate
  options.max_decompressed_bytes = 64ull << 20;
  try {
    const replay::Replay r = replay::parse(mcap::read_bytes(catchsim::fuzz::as_string(data, size), "fuzz", options), "fuzz");
    std::ostringstream out;
    catchsim::print_replay_info(r, out);
    (void)catchsim::diff_replays(r, reference(), out);
    (void)catchsim::replay_inputs(r, mesh_dir());
  } catch (const catchsim::InputError&) {
  }
  return 0;
}
