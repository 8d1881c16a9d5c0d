# The wait-free buffer's two-thread stress test under ThreadSanitizer: `make tsan`, part of `make test`.
# A project of its own, because -fsanitize=thread must not reach the rest of the build.
cmake_minimum_required(VERSION 3.22)
project(sonopath_tsan CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)
enable_testing()

add_executable(latest_value_buffer_tsan ${CMAKE_CURRENT_SOURCE_DIR}/../control/latest_value_buffer_test.cpp)
target_include_directories(latest_value_buffer_tsan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../control/include)
target_compile_options(latest_value_buffer_tsan PRIVATE -fsanitize=thread -g -O1)
target_link_options(latest_value_buffer_tsan PRIVATE -fsanitize=thread)
target_link_libraries(latest_value_buffer_tsan PRIVATE GTest::gtest GTest::gtest_main Threads::Threads)
gtest_discover_tests(latest_value_buffer_tsan PROPERTIES LABELS tsan ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1")
