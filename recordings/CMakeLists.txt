# A lab's motion-capture recordings as files, with no physics: the CSV reader and writer, ROS 2
# bags (MCAP with CDR messages) both ways, and the frame placing them in catchsim's world. Cutting
# them into throws is the throws target's (segmentation.hpp).
catchsim_add_library(catchsim_recordings recordings
  src/recording_csv.cpp
  src/recording_ros2.cpp)
target_link_libraries(catchsim_recordings
  PUBLIC catchsim::core Eigen3::Eigen
  PRIVATE catchsim::robot catchsim::replays $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
