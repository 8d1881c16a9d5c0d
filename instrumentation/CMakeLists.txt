# Measuring tools for tests, benchmarks and the CLI's bench command; not part of the installed libraries.
# The allocation counter is an OBJECT library of its own, so that its malloc interposition always reaches the
# binary that links it, and so that binaries building their own copy of the control sources can link it.
add_library(sonopath_allocation_counter OBJECT src/allocation_counter.cpp)
target_include_directories(sonopath_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
sonopath_warnings(sonopath_allocation_counter)

add_library(sonopath_instrumentation STATIC src/scanning_cycle.cpp)
target_include_directories(sonopath_instrumentation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sonopath_instrumentation PUBLIC sonopath::system)
sonopath_warnings(sonopath_instrumentation)

# The references perception's own fits are tested and benchmarked against (PCL's RANSAC cylinder and ICP):
# they share perception's private helpers, so that both sides see the same points and checks.
add_library(sonopath_perception_reference STATIC src/head_icp.cpp src/neck_cylinder_sac.cpp)
target_include_directories(sonopath_perception_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
target_link_libraries(sonopath_perception_reference PUBLIC sonopath::perception)
sonopath_warnings(sonopath_perception_reference)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # PCL's registration headers (Eigen's Umeyama on float maps) trip its -Warray-bounds.
  set_source_files_properties(src/head_icp.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
endif()
