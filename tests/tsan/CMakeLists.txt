# The wait-free buffer's and the log ring's two-thread stress tests under ThreadSanitizer: `make tsan`, part of
# `make test`. A project of its own: they need no library of ours, so they build in seconds; the whole threaded
# system runs under ThreadSanitizer in `make tsan`'s out-of-tree build (-DSONOPATH_SANITIZE=thread).
cmake_minimum_required(VERSION 3.22)
project(sonopath_tsan CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)
enable_testing()

function(tsan_test name source)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/../control/${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../control/include)
  target_compile_options(${name} PRIVATE -fsanitize=thread -g -O1)
  target_link_options(${name} PRIVATE -fsanitize=thread)
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main Threads::Threads)
  gtest_discover_tests(${name} PROPERTIES LABELS tsan ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1")
endfunction()

tsan_test(latest_value_buffer_tsan latest_value_buffer_test.cpp)
tsan_test(spsc_ring_tsan spsc_ring_test.cpp)
