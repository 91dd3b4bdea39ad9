# The published Foxglove schemas are embedded from their JSON files (replays/schemas/).
set(schema_dir ${CMAKE_CURRENT_SOURCE_DIR}/schemas)
foreach(schema FrameTransforms SceneUpdate RawImage CameraCalibration ImageAnnotations)
  string(TOUPPER ${schema} upper)
  file(READ ${schema_dir}/foxglove.${schema}.json CATCHSIM_SCHEMA_${upper})
  string(STRIP "${CATCHSIM_SCHEMA_${upper}}" CATCHSIM_SCHEMA_${upper})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${schema_dir}/foxglove.${schema}.json)
endforeach()
configure_file(src/foxglove_schemas.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/foxglove_schemas.cpp @ONLY)

catchsim_add_library(catchsim_replays replays
  src/mcap.cpp
  src/inspect.cpp
  src/replay.cpp
  src/cdr.cpp
  src/base64.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/foxglove_schemas.cpp)
target_include_directories(catchsim_replays PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(catchsim_replays
  PUBLIC catchsim::robot
  PRIVATE PkgConfig::ZSTD $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
