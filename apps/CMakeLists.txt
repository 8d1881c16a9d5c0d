find_package(PkgConfig REQUIRED)
# PLplot's C++ binding has no CMake config; its cairo PNG driver is the package plplot-driver-cairo.
pkg_check_modules(plplot REQUIRED IMPORTED_TARGET plplot-c++)
add_executable(sonopath sonopath/main.cpp sonopath/cli.cpp sonopath/export_command.cpp sonopath/figures.cpp
  sonopath/live_command.cpp sonopath/model_command.cpp sonopath/progress_bar.cpp sonopath/simulate_command.cpp
  sonopath/snapshot_montage.cpp sonopath/timeline_plot.cpp)
target_link_libraries(sonopath PRIVATE sonopath::perception sonopath::sim sonopath::control sonopath::live
  opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
target_link_libraries(sonopath PRIVATE PkgConfig::plplot)
target_compile_definitions(sonopath PRIVATE SONOPATH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
sonopath_warnings(sonopath)

# `sonopath bench …` runs this one: it interposes malloc (the allocation counter), which no other command may.
# Not in a sanitizer build, whose runtime owns malloc.
if(NOT SONOPATH_SANITIZE)
  add_executable(sonopath-bench sonopath/bench_main.cpp sonopath/cli.cpp)
  target_link_libraries(sonopath-bench PRIVATE sonopath::perception sonopath::sim sonopath::control sonopath_instrumentation
    sonopath_allocation_counter nlohmann_json::nlohmann_json)
  target_compile_definitions(sonopath-bench PRIVATE SONOPATH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  sonopath_warnings(sonopath-bench)
  add_dependencies(sonopath sonopath-bench)
endif()
