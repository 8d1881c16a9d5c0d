find_package(PkgConfig REQUIRED)
# PLplot's C++ binding has no CMake config; its cairo PNG driver is the package plplot-driver-cairo.
pkg_check_modules(plplot REQUIRED IMPORTED_TARGET plplot-c++)
# The campaign's ranks (mpi_session.hpp): Open MPI, C API.
find_package(MPI REQUIRED COMPONENTS C)
add_executable(sonopath sonopath/main.cpp sonopath/campaign_command.cpp sonopath/campaign_plot.cpp
  sonopath/cli.cpp sonopath/config_command.cpp sonopath/export_command.cpp sonopath/figures.cpp sonopath/live_command.cpp
  sonopath/live_recorder.cpp sonopath/live_setup.cpp sonopath/model_command.cpp sonopath/mpi_session.cpp sonopath/node_commands.cpp sonopath/world_link.cpp sonopath/progress_bar.cpp sonopath/simulate_command.cpp
  sonopath/snapshot_montage.cpp sonopath/timeline_plot.cpp)
target_link_libraries(sonopath PRIVATE sonopath::perception_io sonopath::sim sonopath::experiment sonopath::control sonopath::live sonopath::dds
  opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json MPI::MPI_C)
target_link_libraries(sonopath PRIVATE PkgConfig::plplot)
# The C API only: mpi.h would otherwise pull in the deprecated C++ bindings, which MPI::MPI_C does not link.
target_compile_definitions(sonopath PRIVATE SONOPATH_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SONOPATH_VERSION="${PROJECT_VERSION}" OMPI_SKIP_MPICXX
  MPICH_SKIP_MPICXX)
sonopath_warnings(sonopath)

# `sonopath bench …` runs this one: it interposes malloc (the allocation counter), which no other command may.
# Not in a sanitizer build, whose runtime owns malloc.
if(NOT SONOPATH_SANITIZE)
  add_executable(sonopath-bench sonopath/bench_main.cpp sonopath/cli.cpp)
  target_link_libraries(sonopath-bench PRIVATE sonopath::perception_io sonopath::sim sonopath::experiment sonopath::control sonopath_instrumentation
    sonopath_allocation_counter nlohmann_json::nlohmann_json)
  target_compile_definitions(sonopath-bench PRIVATE SONOPATH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  sonopath_warnings(sonopath-bench)
  add_dependencies(sonopath sonopath-bench)
endif()
