# The installed package: libraries, headers, the catchsim program, its data (assets and golden
# replays under share/catchsim), and catchsimConfig.cmake exporting catchsim::core,
# catchsim::robot, catchsim::planners, catchsim::replays, catchsim::recordings and, unless
# CATCHSIM_CORE_ONLY, the engine targets.
include(CMakePackageConfigHelpers)

set(CATCHSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/catchsim)
set(CATCHSIM_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/catchsim)
install(TARGETS catchsim_fp EXPORT catchsimTargets)
install(EXPORT catchsimTargets NAMESPACE catchsim:: DESTINATION ${CATCHSIM_INSTALL_CMAKEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CATCHSIM_INSTALL_DATADIR}/assets)
if(NOT CATCHSIM_CORE_ONLY)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/replays/golden/ DESTINATION ${CATCHSIM_INSTALL_DATADIR}/golden)
endif()

if(CATCHSIM_CORE_ONLY)
  set(CATCHSIM_ENGINE OFF)
else()
  set(CATCHSIM_ENGINE ON)
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/catchsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/catchsimConfig.cmake
  INSTALL_DESTINATION ${CATCHSIM_INSTALL_CMAKEDIR}
  PATH_VARS CATCHSIM_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/catchsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/catchsimConfig.cmake ${PROJECT_BINARY_DIR}/catchsimConfigVersion.cmake
  DESTINATION ${CATCHSIM_INSTALL_CMAKEDIR})

# The build tree laid out as the installed one (bin/ beside share/catchsim/), so that the catchsim
# program finds its data relative to itself in both.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/catchsim)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/assets ${PROJECT_BINARY_DIR}/share/catchsim/assets SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/replays/golden ${PROJECT_BINARY_DIR}/share/catchsim/golden SYMBOLIC)
