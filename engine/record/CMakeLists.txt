catchsim_add_library(catchsim_record record
  src/recorder.cpp
  src/messages.cpp
  src/replay_tools.cpp
  src/bench_replay.cpp)
target_link_libraries(catchsim_record PUBLIC catchsim::experiments catchsim::replays)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _catchsim_config)
# The build fingerprint of a replay: what decides whether two builds reproduce bit for bit.
target_compile_definitions(catchsim_record PRIVATE
  CATCHSIM_BUILD_INFO="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_catchsim_config}} -ffp-contract=off sanitize=${CATCHSIM_SANITIZE}")
