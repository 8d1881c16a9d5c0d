# A downstream project that links only control and navigation, as a robot PC's controller would: its
# find_package asks for those components, so sonopath's config never looks for PCL, OpenCV, CGAL or MuJoCo
# (`make consumer` configures it with those packages disabled: a find of any of them fails the build).
cmake_minimum_required(VERSION 3.22)
project(sonopath_control_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(sonopath REQUIRED COMPONENTS control navigation)
foreach(component perception system live sim)
  if(TARGET sonopath::${component})
    message(FATAL_ERROR "sonopath::${component} was imported, but only control and navigation were asked for")
  endif()
endforeach()
add_executable(sonopath_control_consumer main.cpp)
target_link_libraries(sonopath_control_consumer PRIVATE sonopath::control sonopath::navigation)
