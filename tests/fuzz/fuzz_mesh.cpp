// fuzz_mesh: catchsim::load_mesh (assimp behind the project's format and size checks) with the
// default MeshLimits. load_mesh takes a path: the input after its first byte is written to a file
// of this process's own, whose extension the first byte selects ('0' .obj, '1' .stl, '2' .dae;
// every other byte value maps onto these, counted from '0' modulo 3).
//
// Findings: any crash, sanitizer report, leak, hang, or exception other than InputError.

#include "catchsim/sim/mesh.hpp"
#include "catchsim/robot/types.hpp"
#include "fuzz_support.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"input.obj", "input.stl", "input.dae"};
  const std::string path = catchsim::fuzz::write_scratch(kNames[catchsim::fuzz::selector(data[0], 3)], data + 1, size - 1);
  try {
    (void)catchsim::load_mesh(path);
  } catch (const catchsim::InputError&) {
  }
  return 0;
}
