add_library(catchsim_sim
  src/mocap.cpp
  src/mesh.cpp
  src/robot_description.cpp
  src/world.cpp
  src/trial.cpp
  src/bench_trial.cpp)
add_library(catchsim::sim ALIAS catchsim_sim)
target_include_directories(catchsim_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_sim
  PUBLIC catchsim::throws
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::BULLET assimp::assimp urdfdom::urdfdom_model
          console_bridge::console_bridge)
