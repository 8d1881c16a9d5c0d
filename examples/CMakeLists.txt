# sonopath's examples, built as a project of your own would be: against the installed package.
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<sonopath's install prefix> && cmake --build build-examples
cmake_minimum_required(VERSION 3.22)
project(sonopath_examples LANGUAGES C CXX)  # C too: PCL's dependencies look for a C compiler
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(sonopath REQUIRED)
find_package(Threads REQUIRED)

add_executable(01_process_recording 01_process_recording.cpp)
target_link_libraries(01_process_recording PRIVATE sonopath::perception_io)

add_executable(02_control_loop 02_control_loop.cpp)
target_link_libraries(02_control_loop PRIVATE sonopath::sim sonopath::control Threads::Threads)
