# Throws and what they are made of, with no physics: distributions and the seeded RNG, the throws
# CSV, motion-capture recordings (CSV and ROS 2 bags) cut into throws, recorded flights, summary
# statistics, and the planner benchmark (bench-planners).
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
