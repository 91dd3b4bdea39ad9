add_library(catchsim_throws
  src/throws.cpp
  src/stats.cpp
  src/bench_planners.cpp)
add_library(catchsim::throws ALIAS catchsim_throws)
target_include_directories(catchsim_throws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_throws
  PUBLIC catchsim::planners
  PRIVATE nlohmann_json::nlohmann_json)

add_library(catchsim_experiments
  src/campaign.cpp
  src/store.cpp)
add_library(catchsim::experiments ALIAS catchsim_experiments)
target_include_directories(catchsim_experiments PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_experiments
  PUBLIC catchsim::sim catchsim::throws Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
