# A tiny downstream project: proves the installed package works with find_package(sonopath).
cmake_minimum_required(VERSION 3.22)
project(sonopath_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(sonopath REQUIRED)
add_executable(sonopath_consumer main.cpp)
target_link_libraries(sonopath_consumer PRIVATE sonopath::perception_io sonopath::control)
