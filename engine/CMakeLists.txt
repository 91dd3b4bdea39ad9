add_library(catchsim_engine
  src/bench_planners.cpp
  src/mocap.cpp
  src/mesh.cpp
  src/robot_description.cpp
  src/world.cpp
  src/trial.cpp
  src/bench_trial.cpp
  src/throws.cpp
  src/campaign.cpp
  src/trial_io.cpp
  src/recorder.cpp
  src/replay_tools.cpp
  src/bench_replay.cpp
  src/image.cpp
  src/plot.cpp
  src/render_egl.cpp
  src/thumbnail.cpp
  src/bench_render.cpp
  src/report.cpp)
add_library(catchsim::engine ALIAS catchsim_engine)
target_include_directories(catchsim_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
target_link_libraries(catchsim_engine
  PUBLIC catchsim::planners catchsim::replays Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::BULLET assimp::assimp urdfdom::urdfdom_model
          console_bridge::console_bridge PNG::PNG OpenGL::OpenGL OpenGL::EGL)

string(TOUPPER "${CMAKE_BUILD_TYPE}" _catchsim_config)
target_compile_definitions(catchsim_engine PRIVATE
  CATCHSIM_VERSION="${PROJECT_VERSION}"
  CATCHSIM_BUILD_INFO="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_catchsim_config}} -ffp-contract=off sanitize=${CATCHSIM_SANITIZE}")

add_executable(catchsim src/cli.cpp)
target_compile_definitions(catchsim PRIVATE
  CATCHSIM_ASSETS_DIR="${CATCHSIM_ASSETS_DIR}"
  CATCHSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(catchsim PRIVATE catchsim::engine catchsim::replays CLI11::CLI11 nlohmann_json::nlohmann_json)
