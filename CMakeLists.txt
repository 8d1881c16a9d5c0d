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

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SonopathDependencies)
include(SonopathTargets)

add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(navigation)
add_subdirectory(control)
add_subdirectory(sim)
if(SONOPATH_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SONOPATH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(SonopathInstall)
