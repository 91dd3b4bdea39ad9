# The published Foxglove schemas are embedded from their JSON files (replays/schemas/).
set(schema_dir ${CMAKE_CURRENT_SOURCE_DIR}/schemas)
file(READ ${schema_dir}/foxglove.FrameTransforms.json CATCHSIM_SCHEMA_FRAME_TRANSFORMS)
file(READ ${schema_dir}/foxglove.SceneUpdate.json CATCHSIM_SCHEMA_SCENE_UPDATE)
string(STRIP "${CATCHSIM_SCHEMA_FRAME_TRANSFORMS}" CATCHSIM_SCHEMA_FRAME_TRANSFORMS)
string(STRIP "${CATCHSIM_SCHEMA_SCENE_UPDATE}" CATCHSIM_SCHEMA_SCENE_UPDATE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${schema_dir}/foxglove.FrameTransforms.json ${schema_dir}/foxglove.SceneUpdate.json)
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
