cmake_minimum_required(VERSION 3.22)
# PCL's CMake config needs the C language enabled.
project(sonopath VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SONOPATH_BUILD_TESTS "Build the unit and acceptance tests" ON)
option(SONOPATH_BUILD_APPS "Build the sonopath command-line tool" ON)
option(SONOPATH_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
# Not in a sanitizer build: python3 would have to preload the sanitizer's runtime to import the module.
if(SONOPATH_SANITIZE)
  set(python_default OFF)
else()
  set(python_default ON)
endif()
option(SONOPATH_BUILD_PYTHON "Build the Python bindings (pybind11)" ${python_default})

# A sanitizer build of the whole tree (`make tsan` builds `sonopath` with "thread" out of tree): the flags
# reach every target, so no sanitized object links against an unsanitized copy of ours.
set(SONOPATH_SANITIZE "" CACHE STRING "Build everything with -fsanitize=<this> (e.g. thread)")
if(SONOPATH_SANITIZE)
  # Line tables are all a sanitizer's report needs, at a fraction of full debug info's compile time.
  add_compile_options(-fsanitize=${SONOPATH_SANITIZE} $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SONOPATH_SANITIZE})
  if(SONOPATH_SANITIZE MATCHES "undefined")
    # Undefined behaviour fails the test that meets it instead of printing and going on.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  if(SONOPATH_SANITIZE MATCHES "address")
    # Eigen assumes malloc is 16-byte aligned except under __SANITIZE_ADDRESS__, where it over-allocates and
    # stores an offset instead. Debian's PCL was built without ASan, so an Eigen object allocated on one side
    # and freed on the other (pcl::MLSResult in MovingLeastSquares) is a bad free. glibc's malloc (and ASan's)
    # is 16-byte aligned: tell Eigen so in the sanitizer build too. Any flag that changes Eigen's alignment
    # (EIGEN_MAX_ALIGN_BYTES, -march) makes the same mismatch with Debian's PCL.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()
# libFuzzer targets (tests/fuzz): clang only, in a sanitizer build; every library gets the fuzzer's coverage.
option(SONOPATH_BUILD_FUZZERS "Build the libFuzzer targets (clang, with SONOPATH_SANITIZE)" OFF)
if(SONOPATH_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SONOPATH_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++ CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SonopathDependencies)
include(SonopathTargets)

add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(perception_io)
add_subdirectory(navigation)
add_subdirectory(control)
add_subdirectory(system)
add_subdirectory(sim)
add_subdirectory(experiment)
add_subdirectory(live)
add_subdirectory(dds)
add_subdirectory(instrumentation)
# Each module's direct links, for the test that holds docs/architecture.md's picture to them.
set(module_graph "")
foreach(module core perception perception_io navigation control system live dds sim experiment)
  string(APPEND module_graph "${module}: $<TARGET_PROPERTY:sonopath_${module},LINK_LIBRARIES>\n")
endforeach()
file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/module_graph.txt CONTENT "${module_graph}")
if(SONOPATH_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SONOPATH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SONOPATH_BUILD_PYTHON)
  # Debian's python3 (its numpy and pytest), not whichever python3 comes first on PATH; -DPython3_EXECUTABLE=…
  # chooses another. Found here: the tests run it too.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  add_subdirectory(python)
endif()
if(SONOPATH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SONOPATH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

include(SonopathInstall)
