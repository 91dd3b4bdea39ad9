find_package(GTest REQUIRED)

catchsim_add_executable(catchsim_tests
  kinematics_test.cpp
  fields_test.cpp
  trapezoid_test.cpp
  catch_problem_test.cpp
  planners_test.cpp
  sqp_oracle_test.cpp
  robot_model_test.cpp
  estimation_test.cpp
  assets_test.cpp
  world_test.cpp
  world_memory_test.cpp
  inverse_dynamics_test.cpp
  bounce_test.cpp
  cup_test.cpp
  urdf_validation_test.cpp
  trial_test.cpp
  explain_test.cpp
  camera_test.cpp
  actuation_test.cpp
  odometry_test.cpp
  recording_test.cpp
  recorded_trial_test.cpp
  sweep_test.cpp
  field_routes_test.cpp
  recording_ros2_test.cpp
  outcome_test.cpp
  campaign_test.cpp
  mcap_test.cpp
  plot_test.cpp
  replay_test.cpp
  render_test.cpp
  limits_test.cpp
  peer_scene_test.cpp)
target_compile_definitions(catchsim_tests PRIVATE CATCHSIM_ASSETS_DIR="${CATCHSIM_ASSETS_DIR}")
target_link_libraries(catchsim_tests PRIVATE catchsim::viz catchsim::assetgen NLopt::nlopt GTest::gtest GTest::gmock GTest::gtest_main
                      PkgConfig::BULLET)
# The direct motor solve's inverse dynamics is internal to the physics; its test checks it against Bullet.
target_include_directories(catchsim_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/sim/src)
# GoogleTest, Eigen and the test helpers parsed once for the suite's files, not in each.
target_precompile_headers(catchsim_tests PRIVATE
  <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry> <cmath> <filesystem> <fstream> <sstream> <string>
  <vector> test_support.hpp)

include(GoogleTest)
gtest_discover_tests(catchsim_tests DISCOVERY_TIMEOUT 60)

add_test(NAME cli_smoke COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:catchsim>)
add_test(NAME slurm_job_array COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:catchsim>)
set_tests_properties(slurm_job_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

add_test(NAME throws_file COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/throws_file_test.sh $<TARGET_FILE:catchsim>)
# Plug-ins: the example (examples/plugin) and five that go wrong, built here as a consumer builds
# them (a MODULE library linking catchsim::planners), loaded by the program and by Python.
add_library(catchsim_example_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/plugin/catch_plugin.cpp)
target_link_libraries(catchsim_example_plugin PRIVATE catchsim::planners catchsim::warnings)
target_link_options(catchsim_example_plugin PRIVATE -Wl,--exclude-libs,ALL)
foreach(case spoiled:1 register_throws:3 name_taken:4 wrong_abi:5)
  string(REPLACE ":" ";" _case ${case})
  list(GET _case 0 _name)
  list(GET _case 1 _number)
  add_library(catchsim_plugin_${_name} MODULE plugins/test_plugin.cpp)
  target_compile_definitions(catchsim_plugin_${_name} PRIVATE PLUGIN_CASE=${_number})
  target_link_libraries(catchsim_plugin_${_name} PRIVATE catchsim::planners catchsim::warnings)
  target_link_options(catchsim_plugin_${_name} PRIVATE -Wl,--exclude-libs,ALL)
  list(APPEND _plugin_test_files $<TARGET_FILE:catchsim_plugin_${_name}>)
endforeach()
add_library(catchsim_plugin_no_entry MODULE plugins/no_entry.cpp)
list(APPEND _plugin_test_files $<TARGET_FILE:catchsim_plugin_no_entry>)
add_test(NAME plugins COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.sh $<TARGET_FILE:catchsim>
         $<TARGET_FILE:catchsim_example_plugin>)
add_test(NAME recording_csv_from_python COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording_csv_test.sh $<TARGET_FILE:catchsim>)
add_test(NAME recorded_round_trip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recorded_round_trip_test.sh $<TARGET_FILE:catchsim>)
add_test(NAME sweep_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:catchsim>)
add_test(NAME bad_inputs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs_test.sh $<TARGET_FILE:catchsim>
         ${PROJECT_SOURCE_DIR}/replays/golden/ds_nominal_caught.mcap ${_plugin_test_files})
set_tests_properties(bad_inputs PROPERTIES TIMEOUT 900)
# The CI-sized soak (200 throws); the full one is a documented benchmark command (README).
add_test(NAME faults_and_soak COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh $<TARGET_FILE:catchsim> 200)
set_tests_properties(faults_and_soak PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)
# Only sources tracked: nothing over 1 MiB but what tests/large_files.txt allows.
add_test(NAME repo_files COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repo_files_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repo_files PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
# Every measured block of docs/results/ names its date, commit, machine and command.
add_test(NAME results_provenance COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/results_provenance_test.py ${PROJECT_SOURCE_DIR})
# Every link in README.md and docs/ resolves, to a file and a heading.
add_test(NAME docs_links COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_test.py ${PROJECT_SOURCE_DIR})
# docs/reference/ is what the code generates, and JSON Schema's own validator reads the schema.
add_test(NAME reference_docs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference_docs_test.sh $<TARGET_FILE:catchsim>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(reference_docs PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME report_in_chromium COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:catchsim>)
set_tests_properties(report_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# Golden replays: each one re-simulated and compared with its recording.
file(GLOB CATCHSIM_GOLDEN_REPLAYS ${PROJECT_SOURCE_DIR}/replays/golden/*.mcap)
foreach(replay ${CATCHSIM_GOLDEN_REPLAYS})
  get_filename_component(name ${replay} NAME_WE)
  add_test(NAME golden_${name} COMMAND catchsim replay ${replay})
endforeach()
add_test(NAME golden_all_cases_recorded COMMAND catchsim golden --dir ${PROJECT_SOURCE_DIR}/replays/golden)
# A replay recorded before the contact model (no "contact" in its configuration) re-simulates with
# the physics it was made with.
add_test(NAME replay_recorded_before_contact_model
         COMMAND catchsim replay ${PROJECT_SOURCE_DIR}/replays/legacy/ds_nominal_caught_before_contact_model.mcap)
# The convergence check at a small size (the README has it at 300 throws): the default campaign
# under both profiles, and throws aimed at the rim by a calibration error, where the contact decides every outcome (at
# the old 0.8 mm budget 82 % of these agreed with a 4x finer step).
add_test(NAME converge_fig5 COMMAND sh -c "rm -rf converge_fig5 && $<TARGET_FILE:catchsim> converge --throws 10 \
         --out converge_fig5 --progress none")
# Where the ball bounces inside the bottle or off a rim, single trials are chaotic and the rate is
# the result: these judge the rates (each within the other step's 95 % interval).
add_test(NAME converge_fig5_lab COMMAND sh -c "rm -rf converge_lab && $<TARGET_FILE:catchsim> converge --throws 20 \
         --profile lab --rates --out converge_lab --progress none")
add_test(NAME converge_rim_strikes COMMAND sh -c "rm -rf converge_rim && $<TARGET_FILE:catchsim> converge \
         --throws 20 --mocap-bias 0.05,0,0 --rates --out converge_rim --progress none")
# The official MCAP reader (@mcap/core) reads every golden replay; ours reads a file it wrote.
add_test(NAME mcap_conformance COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_conformance.sh $<TARGET_FILE:catchsim>
         ${CMAKE_BINARY_DIR} ${CATCHSIM_GOLDEN_REPLAYS})
set_tests_properties(mcap_conformance PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME ros2_bag_foreign_writers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2_bag_test.sh $<TARGET_FILE:catchsim> ${CMAKE_BINARY_DIR})
set_tests_properties(ros2_bag_foreign_writers PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
add_test(NAME viewer_conformance COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer_conformance.sh $<TARGET_FILE:catchsim> ${CMAKE_BINARY_DIR})
set_tests_properties(viewer_conformance PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# The long tests first, so that a fresh checkout (no CTest timing history) keeps both cores busy.
set_tests_properties(slurm_job_array mcap_conformance PROPERTIES COST 30)
set_tests_properties(cli_smoke report_in_chromium bad_inputs PROPERTIES COST 20)

if(NOT CATCHSIM_SANITIZE)
  catchsim_add_executable(catchsim_no_alloc_test no_alloc_test.cpp)
  target_compile_definitions(catchsim_no_alloc_test PRIVATE CATCHSIM_ASSETS_DIR="${CATCHSIM_ASSETS_DIR}")
  target_link_libraries(catchsim_no_alloc_test PRIVATE catchsim::viz GTest::gtest GTest::gtest_main)
  gtest_discover_tests(catchsim_no_alloc_test DISCOVERY_TIMEOUT 60)
endif()

# Each engine target links only what its concern needs: a campaign without the viz target, and the
# planner benchmark without the physics.
catchsim_add_executable(catchsim_campaign_without_viz links/campaign_without_viz.cpp)
target_link_libraries(catchsim_campaign_without_viz PRIVATE catchsim::experiments)
add_test(NAME campaign_links_without_viz
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/links/needed_libs.sh $<TARGET_FILE:catchsim_campaign_without_viz>
                 "libEGL|libGL|libOpenGL|libpng" ${CATCHSIM_ASSETS_DIR})
catchsim_add_executable(catchsim_planners_without_physics links/planners_without_physics.cpp)
target_link_libraries(catchsim_planners_without_physics PRIVATE catchsim::throws)
add_test(NAME planners_link_without_physics
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/links/needed_libs.sh $<TARGET_FILE:catchsim_planners_without_physics>
                 "libBullet|libLinearMath|liburdfdom|libassimp|libEGL|libGL|libpng" ${CATCHSIM_ASSETS_DIR})

# The installed package consumed by a project outside catchsim, full and core-only. Not under the
# sanitizers: a consumer of sanitized static libraries would need the sanitizer runtime itself.
if(NOT CATCHSIM_SANITIZE)
  add_test(NAME install_and_consume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 900 COST 40)
endif()

# The command-line fuzzer: hostile command lines built from every command's own flags, run against
# the program; a bounded, seeded run here (scripts/fuzz.sh runs it longer). Under the sanitizers
# each run gets no address-space limit (they reserve terabytes of it) and more time.
catchsim_add_executable(catchsim_cli_fuzz cli_fuzz.cpp)
target_include_directories(catchsim_cli_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/engine/app)
target_link_libraries(catchsim_cli_fuzz PRIVATE catchsim::app)
if(CATCHSIM_SANITIZE)
  set(_cli_fuzz_limits --cases 84 --timeout 240 --memory-mib 0)
else()
  set(_cli_fuzz_limits --cases 168 --timeout 60 --memory-mib 4096)
endif()
add_test(NAME cli_fuzz COMMAND catchsim_cli_fuzz --program $<TARGET_FILE:catchsim> ${_cli_fuzz_limits})
