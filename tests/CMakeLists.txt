find_package(GTest REQUIRED)
include(GoogleTest)
find_package(OpenCV 4 REQUIRED COMPONENTS calib3d)

# Paths the tests read, configured rather than hard-coded.
configure_file(support/test_paths.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/test_paths.hpp @ONLY)

function(sonopath_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  # The real-time tests count allocations by replacing malloc, which a sanitizer's runtime owns: plain build
  # only (the sanitizer build runs every other unit test).
  if(SONOPATH_SANITIZE AND "realtime" IN_LIST T_LABELS)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  sonopath_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

sonopath_test(core_tests SOURCES core/config_schema_test.cpp core/config_tree_test.cpp core/so3_test.cpp core/quantile_sketch_test.cpp LIBS sonopath::core
  LABELS unit)

# The docs and comments stand alone: cited paper labels are in docs/paper.md, named files exist.
add_executable(docs_tests docs/docs_test.cpp)
target_link_libraries(docs_tests PRIVATE GTest::gtest)
sonopath_warnings(docs_tests)
gtest_discover_tests(docs_tests EXTRA_ARGS ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# docs/architecture.md's module picture against the links CMake builds.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME ModuleGraph COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/module_graph_check.py
  ${PROJECT_SOURCE_DIR}/docs/architecture.md ${PROJECT_BINARY_DIR}/module_graph.txt)
set_tests_properties(ModuleGraph PROPERTIES LABELS unit)

sonopath_test(perception_tests
  SOURCES
    perception/camera_intrinsics_test.cpp
    perception/colour_registration_test.cpp
    perception/cylinder_crop_test.cpp
    perception/head_tracker_test.cpp
    perception/mls_smoother_test.cpp
    perception/neck_cylinder_test.cpp
    perception/patient_selector_test.cpp
    perception/perception_config_test.cpp
    perception/rigid_segment_test.cpp
    perception/scan_frame_anchor_test.cpp
    perception/scan_frame_estimator_test.cpp
    perception/scan_line_fit_test.cpp
    perception/surface_slicer_test.cpp
    support/recording_fixture.cpp
  LIBS sonopath::perception sonopath::perception_io sonopath_perception_reference opencv_imgcodecs opencv_calib3d
  LABELS unit)
# The stages behind NeckPipeline are private to perception; their unit tests reach them here.
target_include_directories(perception_tests PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
# The readers and writers: every container and file format, and what each does with a corrupted input.
sonopath_test(perception_io_tests
  SOURCES
    perception_io/body_tracking_json_test.cpp
    perception_io/corrupted_input_test.cpp
    perception_io/device_calibration_test.cpp
    perception_io/directory_recording_test.cpp
    perception_io/json_value_test.cpp
    perception_io/mkv_recording_test.cpp
    perception_io/output_file_test.cpp
    perception_io/trajectory_json_test.cpp
    perception_io/trajectory_json_writer_test.cpp
    support/k4a_mkv_writer.cpp
    support/recording_fixture.cpp
  LIBS sonopath::perception_io opencv_imgcodecs ${SONOPATH_FFMPEG_LINK_LIBRARIES}
  LABELS unit)
target_include_directories(perception_io_tests SYSTEM PRIVATE ${SONOPATH_FFMPEG_INCLUDE_DIRS})
# The fast path's real-time rule: malloc interposed, so a binary of its own.
sonopath_test(perception_realtime_tests
  SOURCES perception/neck_pipeline_realtime_test.cpp
  LIBS sonopath::perception sonopath::perception_io sonopath::sim sonopath_allocation_counter
  LABELS unit realtime)

sonopath_test(sim_tests
  SOURCES sim/arm_mjcf_test.cpp sim/clinic_scene_test.cpp sim/closed_loop_scenario_test.cpp sim/scan_world_test.cpp
    sim/tissue_model_test.cpp sim/virtual_kinect_test.cpp
  LIBS sonopath::sim sonopath::control mujoco::mujoco
  LABELS unit)
sonopath_test(experiment_tests
  SOURCES experiment/campaign_episode_test.cpp experiment/campaign_report_test.cpp
    experiment/closed_loop_report_test.cpp experiment/trajectory_evaluation_test.cpp
  LIBS sonopath::experiment
  LABELS unit)

# The slowest tests: COST makes CTest start them first so that -j keeps both cores busy.
add_executable(acceptance_tests acceptance/synthetic_accuracy_test.cpp)
target_include_directories(acceptance_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(acceptance_tests PRIVATE sonopath::experiment GTest::gtest GTest::gtest_main)
sonopath_warnings(acceptance_tests)
gtest_discover_tests(acceptance_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS acceptance COST 1000 TIMEOUT 900)

# The CLI as a user runs it: exit codes, messages, outputs. The binary reaches the test as an argument.
add_executable(cli_tests apps/cli_test.cpp support/recording_fixture.cpp support/run_command.cpp)
target_include_directories(cli_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(cli_tests PRIVATE sonopath::perception_io opencv_imgcodecs nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(cli_tests PRIVATE SONOPATH_VERSION="${PROJECT_VERSION}")
sonopath_warnings(cli_tests)
# The closed loop under ASan (≈ 170 s) is the longest CLI test: registered on its own with a high COST, so that
# `ctest -j` starts it first rather than last (a clean clone has no timing data to order by).
set(slowest_cli_test Cli.SimulateShortScenarioIsSafe)
gtest_discover_tests(cli_tests EXTRA_ARGS $<TARGET_FILE:sonopath> DISCOVERY_TIMEOUT 60
  TEST_FILTER -${slowest_cli_test} PROPERTIES LABELS cli)
gtest_discover_tests(cli_tests EXTRA_ARGS $<TARGET_FILE:sonopath> DISCOVERY_TIMEOUT 60
  TEST_FILTER ${slowest_cli_test} PROPERTIES LABELS cli COST 10000)
if(SONOPATH_SANITIZE)  # no sonopath-bench there (apps/CMakeLists.txt): its tests skip
  target_compile_definitions(cli_tests PRIVATE SONOPATH_SANITIZED)
endif()

# Every family of bad input, one case each: exit 2, the culprit named, nothing written; docs/bad-inputs.md is
# generated from it.
find_package(ZLIB REQUIRED)
add_executable(bad_input_tests apps/bad_input_test.cpp support/k4a_mkv_writer.cpp support/recording_fixture.cpp
  support/run_command.cpp)
target_include_directories(bad_input_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_include_directories(bad_input_tests SYSTEM PRIVATE ${SONOPATH_FFMPEG_INCLUDE_DIRS})
target_link_libraries(bad_input_tests PRIVATE sonopath::perception_io opencv_imgcodecs ZLIB::ZLIB nlohmann_json::nlohmann_json
  ${SONOPATH_FFMPEG_LINK_LIBRARIES} GTest::gtest)
sonopath_warnings(bad_input_tests)
gtest_discover_tests(bad_input_tests EXTRA_ARGS $<TARGET_FILE:sonopath> DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# `sonopath live`: runs in wall-clock time with three busy threads, so each has the machine to itself
# (PROCESSORS 2 of `make test`'s -j 2). The fault tests share one run, so they are one CTest test.
add_executable(live_cli_tests apps/live_test.cpp support/recording_fixture.cpp support/run_command.cpp)
target_include_directories(live_cli_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(live_cli_tests PRIVATE sonopath::perception_io nlohmann_json::nlohmann_json opencv_imgcodecs GTest::gtest)
sonopath_warnings(live_cli_tests)
add_test(NAME LiveCli COMMAND live_cli_tests $<TARGET_FILE:sonopath> --gtest_filter=Live.*:Live/*)
add_test(NAME LiveFaults COMMAND live_cli_tests $<TARGET_FILE:sonopath> --gtest_filter=LiveFaults.*)
set_tests_properties(LiveCli LiveFaults PROPERTIES LABELS live PROCESSORS 2 TIMEOUT 600)

# The link's two ends in one process over loopback DDS: conversions, clocks, every bad message dropped.
sonopath_test(dds_tests SOURCES dds/link_test.cpp dds/security_test.cpp LIBS sonopath::dds LABELS unit)

# The two-machine deployment as two processes over loopback DDS (docs/deployment.md): wall-clock runs with five
# busy threads between them, so each test has the machine to itself.
add_executable(two_node_tests apps/two_node_test.cpp support/recording_fixture.cpp support/run_command.cpp)
target_include_directories(two_node_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(two_node_tests PRIVATE sonopath::perception_io nlohmann_json::nlohmann_json opencv_imgcodecs GTest::gtest)
sonopath_warnings(two_node_tests)
# A recording played as the Azure Kinect ROS 2 driver's topics, for `perceive --source ros2`.
add_executable(k4a_driver_player support/k4a_driver_player.cpp)
target_link_libraries(k4a_driver_player PRIVATE sonopath::dds sonopath::perception_io)
target_include_directories(k4a_driver_player PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
sonopath_warnings(k4a_driver_player)
# A third process on the link's domain that tries to steer the arm and read its joint states.
add_executable(dds_rogue support/dds_rogue.cpp)
target_link_libraries(dds_rogue PRIVATE sonopath::dds nlohmann_json::nlohmann_json)
sonopath_warnings(dds_rogue)
# What a packet capture on the loopback sees (the encryption test; needs CAP_NET_RAW).
add_executable(loopback_sniffer support/loopback_sniffer.cpp)
sonopath_warnings(loopback_sniffer)
add_test(NAME TwoNodes COMMAND two_node_tests $<TARGET_FILE:sonopath> $<TARGET_FILE:k4a_driver_player>
  ${CMAKE_CURRENT_SOURCE_DIR}/apps/netns_link.sh $<TARGET_FILE:dds_rogue> $<TARGET_FILE:loopback_sniffer>)
set_tests_properties(TwoNodes PROPERTIES LABELS live PROCESSORS 2 TIMEOUT 600)

# The paper's experiment in the closed loop, once (≈ 4–6 min): the four tests share one run, so CTest runs them
# as one test (all of the executable) that starts first.
add_executable(carotid_scenario_tests apps/carotid_scenario_test.cpp support/recording_fixture.cpp
  support/run_command.cpp)
target_include_directories(carotid_scenario_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(carotid_scenario_tests PRIVATE sonopath::perception_io sonopath::control sonopath::navigation
  nlohmann_json::nlohmann_json opencv_imgcodecs GTest::gtest)
sonopath_warnings(carotid_scenario_tests)
add_test(NAME CarotidRestless COMMAND carotid_scenario_tests $<TARGET_FILE:sonopath>
  ${CMAKE_BINARY_DIR}/carotid_restless)
set_tests_properties(CarotidRestless PROPERTIES LABELS scenario COST 5000 TIMEOUT 2400)

# The campaign's fixed failures replayed (≈ 1.5 min): scenario label, as the closed loop is too slow for ASan.
add_executable(fault_replay_tests apps/fault_replay_test.cpp support/recording_fixture.cpp support/run_command.cpp)
target_include_directories(fault_replay_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(fault_replay_tests PRIVATE sonopath::perception_io nlohmann_json::nlohmann_json opencv_imgcodecs
  GTest::gtest)
sonopath_warnings(fault_replay_tests)
add_test(NAME FaultReplay COMMAND fault_replay_tests $<TARGET_FILE:sonopath> ${CMAKE_BINARY_DIR}/fault_replay)
set_tests_properties(FaultReplay PROPERTIES LABELS scenario COST 3000 TIMEOUT 1200)

# The fault campaign, in one process and on two MPI ranks (docs/campaign.md, "In CI"): ≈ 2 min.
find_package(MPI REQUIRED COMPONENTS C)
add_executable(campaign_tests apps/campaign_test.cpp support/recording_fixture.cpp support/run_command.cpp)
target_include_directories(campaign_tests PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(campaign_tests PRIVATE sonopath::perception_io nlohmann_json::nlohmann_json opencv_imgcodecs
  GTest::gtest)
sonopath_warnings(campaign_tests)
add_test(NAME CampaignMpi COMMAND campaign_tests $<TARGET_FILE:sonopath> ${MPIEXEC_EXECUTABLE}
  ${CMAKE_BINARY_DIR}/campaign)
set_tests_properties(CampaignMpi PROPERTIES LABELS campaign PROCESSORS 2 COST 2000 TIMEOUT 1200)

sonopath_test(navigation_tests
  SOURCES
    navigation/clinic_world.cpp
    navigation/minimum_jerk_test.cpp
    navigation/navigation_params_test.cpp
    navigation/navigator_narrative_test.cpp
    navigation/navigator_test.cpp
    navigation/offset_blend_test.cpp
    navigation/path_spline_test.cpp
    navigation/scan_frame_track_test.cpp
    navigation/trajectory_update_test.cpp
    navigation/weighting_factors_test.cpp
  LIBS sonopath::navigation
  LABELS unit)
# Real-time rules: the allocation counter interposes malloc, so it gets a binary of its own.
sonopath_test(navigation_realtime_tests
  SOURCES navigation/navigator_realtime_test.cpp navigation/clinic_world.cpp
  LIBS sonopath::navigation sonopath_allocation_counter
  LABELS unit realtime)
sonopath_test(control_tests
  SOURCES
    control/arm_simulation.cpp
    control/controller_params_test.cpp
    control/energy_tank_test.cpp
    control/impedance_controller_test.cpp
    control/inverse_kinematics_test.cpp
    control/latest_value_buffer_test.cpp
    control/passivity_monitor_test.cpp
    control/periodic_clock_test.cpp
    control/pseudo_inverse_test.cpp
    control/robot_model_test.cpp
    control/spsc_ring_test.cpp
    control/wrench_bias_observer_test.cpp
    control/wrench_guard_test.cpp
  LIBS sonopath::control urdfdom::urdfdom_model Threads::Threads
  LABELS unit)
sonopath_test(system_tests
  SOURCES control/arm_simulation.cpp system/control_cycle_test.cpp system/kinematic_backend_test.cpp
    system/sensor_faults_test.cpp system/system_config_test.cpp
  LIBS sonopath::system urdfdom::urdfdom_model
  LABELS unit)
target_include_directories(system_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/control)
# Real-time rules for the whole 1 kHz cycle: malloc interposed, and Eigen's own allocation check armed in a copy
# of the control and navigation sources and of ControlCycle built with EIGEN_RUNTIME_NO_MALLOC.
get_target_property(control_sources sonopath_control SOURCES)
get_target_property(navigation_sources sonopath_navigation SOURCES)
list(TRANSFORM control_sources PREPEND ${PROJECT_SOURCE_DIR}/control/)
list(TRANSFORM navigation_sources PREPEND ${PROJECT_SOURCE_DIR}/navigation/)
sonopath_test(control_realtime_tests
  SOURCES control/control_realtime_test.cpp control/arm_simulation.cpp
    ${control_sources} ${navigation_sources} ${PROJECT_SOURCE_DIR}/system/src/control_cycle.cpp
  LIBS sonopath::core ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model sonopath_allocation_counter
  LABELS unit realtime)
if(TARGET control_realtime_tests)
  target_include_directories(control_realtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/control/include
    ${PROJECT_SOURCE_DIR}/navigation/include ${PROJECT_SOURCE_DIR}/system/include)
  target_compile_definitions(control_realtime_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(control_realtime_tests PRIVATE -UNDEBUG)  # Eigen's check is an eigen_assert
endif()

sonopath_test(live_tests
  SOURCES live/live_controller_test.cpp live/live_cycle_fixture.cpp
    live/live_report_test.cpp
  LIBS sonopath::live sonopath_instrumentation
  LABELS unit)
# The live callback's real-time rule: malloc interposed, so a binary of its own.
sonopath_test(live_realtime_tests
  SOURCES live/live_controller_realtime_test.cpp live/live_cycle_fixture.cpp
  LIBS sonopath::live sonopath_instrumentation sonopath_allocation_counter
  LABELS unit realtime)

# The Python bindings (python/), with Debian's pytest: against the CLI's own output and against bad input.
if(SONOPATH_BUILD_PYTHON)
  add_test(NAME Python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SONOPATH_CLI=$<TARGET_FILE:sonopath>;SONOPATH_SAMPLE=${PROJECT_SOURCE_DIR}/data/samples/restless")
endif()
