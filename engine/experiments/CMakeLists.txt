catchsim_add_library(catchsim_throws throws
  src/throws.cpp
  src/stats.cpp
  src/throws_csv.cpp
  src/recording.cpp
  src/recording_ros2.cpp
  src/recorded_flight.cpp
  src/bench_planners.cpp
  src/limits.cpp)
target_link_libraries(catchsim_throws
  PUBLIC catchsim::planners
  PRIVATE catchsim::replays
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

catchsim_add_library(catchsim_experiments experiments
  src/campaign.cpp
  src/store.cpp
  src/bench_recorded.cpp
  src/sweep.cpp)
target_link_libraries(catchsim_experiments
  PUBLIC catchsim::sim catchsim::throws Threads::Threads
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
