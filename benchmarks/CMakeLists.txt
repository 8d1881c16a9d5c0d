find_package(benchmark REQUIRED)
# Speed is measured here, never asserted in unit tests (shared, noisy machines).
add_executable(perception_benchmark perception_benchmark.cpp)
target_link_libraries(perception_benchmark PRIVATE sonopath::perception_io sonopath::sim sonopath_perception_reference
  benchmark::benchmark)
target_compile_definitions(perception_benchmark PRIVATE
  SONOPATH_CALIBRATION_FILE="${PROJECT_SOURCE_DIR}/data/calibration/azure-kinect-calibration-001514394512.json")
# Stage by stage: the stages behind NeckPipeline are private to perception.
target_include_directories(perception_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
sonopath_warnings(perception_benchmark)

add_executable(control_benchmark control_benchmark.cpp)
target_link_libraries(control_benchmark PRIVATE sonopath::control sonopath_instrumentation benchmark::benchmark)
target_compile_definitions(control_benchmark PRIVATE SONOPATH_ROBOT_URDF="${PROJECT_SOURCE_DIR}/data/robots/panda.urdf")
sonopath_warnings(control_benchmark)
