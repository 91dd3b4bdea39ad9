catchsim_add_library(catchsim_experiments experiments
  src/campaign.cpp
  src/store.cpp
  src/bench_recorded.cpp
  src/sweep.cpp
  src/explain.cpp)
target_link_libraries(catchsim_experiments
  PUBLIC catchsim::sim catchsim::throws Threads::Threads
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
