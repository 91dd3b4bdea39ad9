catchsim_add_library(catchsim_robot robot
  src/robot_model.cpp
  src/links_spec.cpp
  src/cup.cpp
  src/kinematics.cpp
  src/ik.cpp
  src/trapezoid.cpp
  src/controller.cpp
  src/actuation.cpp)
target_link_libraries(catchsim_robot
  PUBLIC catchsim::core Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
