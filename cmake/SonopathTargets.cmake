# Warnings apply to our own code only; third-party includes are SYSTEM.
function(sonopath_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-deprecated-declarations)
endfunction()

# PCL's imported targets are plain lists of include dirs and libraries; wrap them in one SYSTEM target.
if(NOT TARGET sonopath_pcl)
  add_library(sonopath_pcl INTERFACE)
  target_include_directories(sonopath_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
  target_link_libraries(sonopath_pcl INTERFACE pcl_common pcl_io pcl_search pcl_kdtree pcl_surface pcl_features
    pcl_sample_consensus pcl_segmentation pcl_registration)
  target_compile_definitions(sonopath_pcl INTERFACE ${PCL_DEFINITIONS})
endif()

# One library per module: target sonopath::<name>, public headers under <module>/include/sonopath/<name>/.
function(sonopath_module name)
  add_library(sonopath_${name} ${ARGN})
  add_library(sonopath::${name} ALIAS sonopath_${name})
  set_target_properties(sonopath_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME sonopath_${name})
  target_include_directories(sonopath_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  sonopath_warnings(sonopath_${name})
endfunction()
