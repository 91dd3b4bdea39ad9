# A catchsim plug-in built against the installed package:
#   cmake -S examples/plugin -B build/plugin -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/plugin
#   catchsim campaign --plugin build/plugin/libcatch_plugin.so --planner wrapped --planner ds
cmake_minimum_required(VERSION 3.22)
project(catch_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(catchsim 0.1 REQUIRED)
add_library(catch_plugin MODULE catch_plugin.cpp)
target_link_libraries(catch_plugin PRIVATE catchsim::planners)
# The plug-in's own copy of catchsim stays inside it: only its entry point is exported.
target_link_options(catch_plugin PRIVATE -Wl,--exclude-libs,ALL)
