add_library(catchsim_replays
  src/mcap.cpp
  src/inspect.cpp
  src/replay.cpp)
add_library(catchsim::replays ALIAS catchsim_replays)
target_include_directories(catchsim_replays PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_replays
  PUBLIC catchsim::robot
  PRIVATE PkgConfig::ZSTD nlohmann_json::nlohmann_json)
