# The vocabulary every catchsim area shares, below the robot: the errors and how messages show
# values, the field lists (JSON writing, strict reading, validation, flattening, CSV, JSON Schema),
# bounded file reading and atomic writing, UTF-8 checks, and the CSV cells of the text formats.
catchsim_add_library(catchsim_core core
  src/errors.cpp
  src/fields.cpp)
target_link_libraries(catchsim_core
  PUBLIC Eigen3::Eigen
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# The version header, generated so that the version has one source: project(VERSION).
set(_version_dir ${PROJECT_BINARY_DIR}/generated/core)
configure_file(version.hpp.in ${_version_dir}/catchsim/core/version.hpp @ONLY)
target_include_directories(catchsim_core PUBLIC $<BUILD_INTERFACE:${_version_dir}>)
install(FILES ${_version_dir}/catchsim/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/catchsim/core)
