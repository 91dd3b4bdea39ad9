# libFuzzer targets for every loader and parser of untrusted input (see README.md here).
# Configure with the fuzz preset (clang, the project libraries built with
# -fsanitize=fuzzer-no-link,address,undefined for coverage); run with scripts/fuzz.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CATCHSIM_BUILD_FUZZERS needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

set(CATCHSIM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_custom_target(catchsim_fuzzers)

foreach(target fuzz_mcap fuzz_replay_tools fuzz_urdf fuzz_mesh fuzz_config)
  add_executable(${target} ${target}.cpp)
  target_compile_definitions(${target} PRIVATE CATCHSIM_ASSETS_DIR="${CATCHSIM_ASSETS_DIR}")
  target_compile_options(${target} PRIVATE ${CATCHSIM_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE ${CATCHSIM_FUZZ_FLAGS})
  target_link_libraries(${target} PRIVATE catchsim::engine catchsim::replays)
  add_dependencies(catchsim_fuzzers ${target})
endforeach()
