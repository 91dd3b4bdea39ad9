# The asset generator: writes assets/robot/ur10_ridgeback.urdf and assets/robot/meshes/*.obj from
# assets/robot/ur10_ridgeback.json and assets/robot/links.json.
#   cmake --build build/release --target catchsim_gen_assets
#   build/release/tools/catchsim_gen_assets --assets assets

# The generator's logic, also linked by the tests (which regenerate and compare byte for byte);
# urdfdom comes along for parsing the URDF.
add_library(catchsim_assetgen STATIC gen_assets.cpp)
add_library(catchsim::assetgen ALIAS catchsim_assetgen)
target_include_directories(catchsim_assetgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(catchsim_assetgen
  PUBLIC catchsim::robot urdfdom::urdfdom_model
  PRIVATE catchsim::warnings)

catchsim_add_executable(catchsim_gen_assets gen_assets_main.cpp)
target_link_libraries(catchsim_gen_assets PRIVATE catchsim::assetgen)
