catchsim_add_executable(catchsim main.cpp)
target_compile_definitions(catchsim PRIVATE CATCHSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(catchsim PRIVATE catchsim::viz CLI11::CLI11)
# bin/ beside share/ in the build tree as in an installed tree, so the program finds its data the same
# way in both (relative to itself).
set_target_properties(catchsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS catchsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
