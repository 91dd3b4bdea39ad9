find_package(benchmark REQUIRED)
catchsim_add_executable(catchsim_bench planning_bench.cpp)
target_compile_definitions(catchsim_bench PRIVATE CATCHSIM_ASSETS_DIR="${CATCHSIM_ASSETS_DIR}")
target_link_libraries(catchsim_bench PRIVATE catchsim::throws benchmark::benchmark)
