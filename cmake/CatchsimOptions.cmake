# Compile settings shared by every catchsim target, applied through an interface library so that
# nothing is set directory-wide.
add_library(catchsim_options INTERFACE)
add_library(catchsim::options ALIAS catchsim_options)

target_compile_options(catchsim_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # Golden replays and bit-for-bit determinism need the same rounding on every build.
  -ffp-contract=off)
if(CATCHSIM_WARNINGS_AS_ERRORS)
  target_compile_options(catchsim_options INTERFACE -Werror)
endif()

if(CATCHSIM_SANITIZE)
  target_compile_options(catchsim_options INTERFACE
    -fsanitize=${CATCHSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(catchsim_options INTERFACE -fsanitize=${CATCHSIM_SANITIZE})
endif()
if(CATCHSIM_BUILD_FUZZERS)
  # Coverage counters in every project library, so libFuzzer can steer into them; the tests built
  # alongside link no libFuzzer and run as usual.
  target_compile_options(catchsim_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

# The data directory that tools fall back to when no --robot/--assets path is given.
set(CATCHSIM_ASSETS_DIR "${PROJECT_SOURCE_DIR}/assets" CACHE PATH "Default assets directory")
