# libFuzzer targets for every loader and parser of untrusted input (see README.md here).
# Built by the asan preset (clang; the project libraries carry -fsanitize=fuzzer-no-link for
# coverage); scripts/fuzz.sh runs them for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CATCHSIM_BUILD_FUZZERS needs clang (libFuzzer); use `cmake --preset asan`")
endif()

set(CATCHSIM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_custom_target(catchsim_fuzzers)

foreach(target fuzz_mcap fuzz_replay_tools fuzz_urdf fuzz_mesh fuzz_config fuzz_recording_csv fuzz_cdr
               fuzz_campaign_files)
  catchsim_add_executable(${target} ${target}.cpp)
  target_compile_definitions(${target} PRIVATE CATCHSIM_ASSETS_DIR="${CATCHSIM_ASSETS_DIR}")
  target_compile_options(${target} PRIVATE ${CATCHSIM_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE ${CATCHSIM_FUZZ_FLAGS})
  target_link_libraries(${target} PRIVATE catchsim::viz)
  add_dependencies(catchsim_fuzzers ${target})

  # Every seed and every past finding, run once: a regression test that needs no fuzzing time.
  file(GLOB inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}/*
       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}/*)
  list(FILTER inputs EXCLUDE REGEX "/README[^/]*$")
  if(CATCHSIM_BUILD_TESTS AND inputs)
    add_test(NAME ${target}_inputs COMMAND ${target} -timeout=10 ${inputs})
    set_tests_properties(${target}_inputs PROPERTIES
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0;TMPDIR=${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endforeach()
