// fuzz_urdf: catchsim::parse_robot_description on arbitrary XML. Relative mesh paths resolve in
// the shipped assets' robot directory, so "meshes/cup.obj" and the like load the real meshes.
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError.

#include "catchsim/sim/robot_description.hpp"
#include "catchsim/robot/types.hpp"
#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string mesh_dir = std::string(CATCHSIM_ASSETS_DIR) + "/robot";
  try {
    (void)catchsim::parse_robot_description(catchsim::fuzz::as_string(data, size), "fuzz.urdf", mesh_dir);
  } catch (const catchsim::InputError&) {
  }
  return 0;
}
