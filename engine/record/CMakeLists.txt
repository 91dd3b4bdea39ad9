add_library(catchsim_record
  src/recorder.cpp
  src/messages.cpp
  src/replay_tools.cpp
  src/bench_replay.cpp)
add_library(catchsim::record ALIAS catchsim_record)
target_include_directories(catchsim_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_record
  PUBLIC catchsim::experiments catchsim::replays
  PRIVATE nlohmann_json::nlohmann_json)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _catchsim_config)
# The build fingerprint of a replay: what decides whether two builds reproduce bit for bit.
target_compile_definitions(catchsim_record PRIVATE
  CATCHSIM_VERSION="${PROJECT_VERSION}"
  CATCHSIM_BUILD_INFO="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_catchsim_config}} -ffp-contract=off sanitize=${CATCHSIM_SANITIZE}")
