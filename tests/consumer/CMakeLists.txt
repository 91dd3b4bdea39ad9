# A project outside catchsim that uses its installed package (tests/install_test.sh builds it).
cmake_minimum_required(VERSION 3.22)
project(catchsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(catchsim 0.1 REQUIRED)
add_executable(plan_one_catch plan_one_catch.cpp)
target_link_libraries(plan_one_catch PRIVATE catchsim::planners catchsim::recordings)
target_compile_definitions(plan_one_catch PRIVATE CATCHSIM_ROBOT="${catchsim_ASSETS_DIR}/robot/ur10_ridgeback.json"
                                                   CATCHSIM_RECORDING="${catchsim_ASSETS_DIR}/recordings/synthetic_fig5_10throws.csv")
