catchsim_add_library(catchsim_replays replays
  src/mcap.cpp
  src/inspect.cpp
  src/replay.cpp
  src/cdr.cpp)
target_link_libraries(catchsim_replays
  PUBLIC catchsim::robot
  PRIVATE PkgConfig::ZSTD $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
