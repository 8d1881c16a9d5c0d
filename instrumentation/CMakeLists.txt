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
