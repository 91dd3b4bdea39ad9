catchsim_add_library(catchsim_sim sim
  src/mocap.cpp
  src/camera.cpp
  src/synthetic_recording.cpp
  src/odometry.cpp
  src/mesh.cpp
  src/robot_description.cpp
  src/surfaces.cpp
  src/cup.cpp
  src/world.cpp
  src/inverse_dynamics.cpp
  src/trial.cpp
  src/bench_trial.cpp
  src/peer_scene.cpp
  src/bounce.cpp)
target_link_libraries(catchsim_sim
  PUBLIC catchsim::throws
  PRIVATE PkgConfig::BULLET assimp::assimp urdfdom::urdfdom_model console_bridge::console_bridge)
