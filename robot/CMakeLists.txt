add_library(catchsim_robot
  src/types.cpp
  src/fields.cpp
  src/robot_model.cpp
  src/links_spec.cpp
  src/kinematics.cpp
  src/ik.cpp
  src/trapezoid.cpp
  src/controller.cpp)
add_library(catchsim::robot ALIAS catchsim_robot)
target_include_directories(catchsim_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_robot
  PUBLIC Eigen3::Eigen catchsim::options
  PRIVATE nlohmann_json::nlohmann_json)
