# Compile settings of catchsim's own targets, through two interface libraries so that nothing is
# set directory-wide and consumers get only what the ABI and the results need:
#   catchsim::fp        -ffp-contract=off, PUBLIC and exported: golden replays and bit-for-bit
#                       determinism need the same rounding in every translation unit.
#   catchsim::warnings  warnings, -Werror, sanitizers and fuzzing coverage: PRIVATE to the
#                       project's targets, never exported.
add_library(catchsim_fp INTERFACE)
add_library(catchsim::fp ALIAS catchsim_fp)
set_target_properties(catchsim_fp PROPERTIES EXPORT_NAME fp)
target_compile_options(catchsim_fp INTERFACE -ffp-contract=off)

add_library(catchsim_warnings INTERFACE)
add_library(catchsim::warnings ALIAS catchsim_warnings)
target_compile_options(catchsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CATCHSIM_WARNINGS_AS_ERRORS)
  target_compile_options(catchsim_warnings INTERFACE -Werror)
endif()
if(CATCHSIM_SANITIZE)
  target_compile_options(catchsim_warnings INTERFACE
    -fsanitize=${CATCHSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(catchsim_warnings INTERFACE -fsanitize=${CATCHSIM_SANITIZE})
endif()
if(CATCHSIM_BUILD_FUZZERS)
  # Coverage counters in every project library, so libFuzzer can steer into them; the tests built
  # alongside link no libFuzzer and run as usual.
  target_compile_options(catchsim_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

# catchsim_add_library(TARGET EXPORT_NAME SOURCES...): the library catchsim::EXPORT_NAME with its
# include/ folder as its public face (in the build and in the installed tree), the private build
# settings, the public floating-point contract, and its install rules.
function(catchsim_add_library target export_name)
  add_library(${target} ${ARGN})
  add_library(catchsim::${export_name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC catchsim::fp PRIVATE $<BUILD_INTERFACE:catchsim::warnings>)
  install(TARGETS ${target} EXPORT catchsimTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# catchsim_add_executable(TARGET SOURCES...): a program or test built with the project's settings.
function(catchsim_add_executable target)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE catchsim::fp catchsim::warnings)
endfunction()

# Where tests find the source tree's assets (programs find theirs relative to themselves).
set(CATCHSIM_ASSETS_DIR "${PROJECT_SOURCE_DIR}/assets")
