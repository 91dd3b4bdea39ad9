# Throws and what they are made of, with no physics: distributions and the seeded RNG, the throws
# CSV, motion-capture recordings (the recordings target reads them) cut into throws, recorded
# flights, summary statistics, and the planner benchmark (bench-planners).
catchsim_add_library(catchsim_throws throws
  src/throws.cpp
  src/stats.cpp
  src/throws_csv.cpp
  src/segmentation.cpp
  src/recorded_flight.cpp
  src/bench_planners.cpp
  src/limits.cpp)
target_link_libraries(catchsim_throws
  PUBLIC catchsim::planners catchsim::recordings
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
