# The commands, one file each, as a library: the catchsim program parses its command line into them
# (cli.cpp, the one file that knows CLI11), and the Python package calls the same commands with
# keyword arguments, so that both take the same options with the same meanings and checks.
add_library(catchsim_app STATIC
  option_catalog.cpp
  scenario_flags.cpp
  recording_flags.cpp
  commands/all.cpp
  commands/run.cpp
  commands/explain.cpp
  commands/campaign.cpp
  commands/sweep.cpp
  commands/summarize.cpp
  commands/merge.cpp
  commands/report.cpp
  commands/throws.cpp
  commands/recording.cpp
  commands/bench_planners.cpp
  commands/bench_trial.cpp
  commands/bench_recorded.cpp
  commands/bench_replay.cpp
  commands/bench_render.cpp
  commands/bench_camera.cpp
  commands/bench_peers.cpp
  commands/bench_report.cpp
  commands/replay.cpp
  commands/golden.cpp
  commands/thumbnail.cpp
  commands/plot.cpp
  commands/check.cpp
  commands/mcap_dump.cpp
  commands/converge.cpp
  commands/bounce.cpp
  commands/reference.cpp)
# The engine's headers (Eigen most of all) parsed once for the commands' 24 files, not in each.
target_precompile_headers(catchsim_app PRIVATE
  <Eigen/Core> <Eigen/Geometry> <memory> <string> <vector>
  "${PROJECT_SOURCE_DIR}/engine/experiments/include/catchsim/experiments/campaign.hpp")
add_library(catchsim::app ALIAS catchsim_app)
# Internal: not installed; the package's public face is its libraries and the Python module.
target_link_libraries(catchsim_app PUBLIC catchsim::viz catchsim::fp PRIVATE catchsim::warnings)

catchsim_add_executable(catchsim main.cpp cli.cpp)
target_link_libraries(catchsim PRIVATE catchsim::app CLI11::CLI11)
# bin/ beside share/ in the build tree as in an installed tree, so the program finds its data the same
# way in both (relative to itself).
set_target_properties(catchsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS catchsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
