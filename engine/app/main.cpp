// The catchsim program: its commands, and where it finds its data.

#include "cli.hpp"
#include "commands/commands.hpp"

#include "catchsim/core/version.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace {

/// share/catchsim beside the program's bin/: the installed tree, and the build tree laid out alike.
std::string data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (exe.parent_path().parent_path() / "share" / "catchsim").string();
}

}  // namespace

int main(int argc, char** argv) {
  // Mesa's llvmpipe rasterizes in the drawing thread unless the user says otherwise: catchsim draws
  // small pictures from as many threads as there are cores, and llvmpipe's own rasterizer threads
  // then only contend (a 200-throw campaign with thumbnails: +22-29 % with them, +0-6 % without).
  // Set before any thread starts and before EGL reads it.
  setenv("LP_NUM_THREADS", "0", 0);
  namespace app = catchsim::app;
  const std::string data = data_dir();
  const char* assets = std::getenv("CATCHSIM_ASSETS");
  const app::Context context{assets != nullptr && *assets != '\0' ? assets : data + "/assets", data, std::cout,
                             std::cerr, isatty(STDERR_FILENO) == 1, {}};
  const int code = app::dispatch(argc, argv, app::all_commands(context), context, catchsim::kVersion);
  // A result that never reached its reader (stdout on a full disk, `> /dev/full`) is a failure,
  // not a success with nothing to show.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0) {
    std::cerr << "catchsim: error: cannot write the output to standard output\n";
    return code == 0 ? 1 : code;
  }
  return code;
}
