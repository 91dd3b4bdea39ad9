find_package(PNG REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
add_library(catchsim_viz
  src/image.cpp
  src/plot.cpp
  src/render_egl.cpp
  src/thumbnail.cpp
  src/report.cpp
  src/bench_render.cpp)
add_library(catchsim::viz ALIAS catchsim_viz)
target_include_directories(catchsim_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_viz
  PUBLIC catchsim::record
  PRIVATE nlohmann_json::nlohmann_json PNG::PNG OpenGL::OpenGL OpenGL::EGL)
