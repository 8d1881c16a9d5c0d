# The two-machine link over DDS (docs/deployment.md): ROS 2's wire types generated from dds/idl by Cyclone's
# idlc (one library, sonopath_dds_messages, so each descriptor is defined once), typed endpoints, and the two
# ends: the camera PC's CameraLink and the robot PC's RobotLink. No simulator.
idlc_generate(TARGET sonopath_dds_idl
  FILES idl/builtin_interfaces.idl idl/std_msgs.idl idl/geometry_msgs.idl idl/sensor_msgs.idl idl/tf2_msgs.idl
    idl/visualization_msgs.idl idl/sonopath_msgs.idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
  DEFAULT_EXTENSIBILITY final)
get_target_property(generated sonopath_dds_idl INTERFACE_SOURCES)
add_library(sonopath_dds_messages STATIC ${generated})
add_library(sonopath::dds_messages ALIAS sonopath_dds_messages)
add_dependencies(sonopath_dds_messages sonopath_dds_idl_generate)
set_target_properties(sonopath_dds_messages PROPERTIES EXPORT_NAME dds_messages LINKER_LANGUAGE C)
target_include_directories(sonopath_dds_messages PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:include/sonopath/dds/msg>)
target_link_libraries(sonopath_dds_messages PUBLIC CycloneDDS::ddsc)
list(FILTER generated INCLUDE REGEX "\\.h$")
set(SONOPATH_DDS_MESSAGE_HEADERS ${generated} PARENT_SCOPE)

sonopath_module(dds src/camera_link.cpp src/domain.cpp src/driver_source.cpp src/endpoint.cpp src/link_counters.cpp
  src/robot_link.cpp)
# DDS Security's three plugins (libdds_security_{auth,ac,crypto}.so): Debian keeps them out of the loader's
# path, so the participant names them by their full path.
find_path(SONOPATH_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
  DOC "where Cyclone DDS's security plugins are")
if(NOT SONOPATH_DDS_SECURITY_PLUGIN_DIR)
  message(FATAL_ERROR "Cyclone DDS's security plugins (libdds_security_auth.so) not found: scripts/install-deps.sh")
endif()
target_compile_definitions(sonopath_dds PRIVATE SONOPATH_DDS_SECURITY_PLUGIN_DIR="${SONOPATH_DDS_SECURITY_PLUGIN_DIR}")
# The keystore's files are checked with OpenSSL before the plugins see them, so that an error names its file.
find_package(OpenSSL REQUIRED)
target_link_libraries(sonopath_dds PRIVATE OpenSSL::Crypto)
target_link_libraries(sonopath_dds PUBLIC sonopath::system sonopath::dds_messages CycloneDDS::ddsc
  nlohmann_json::nlohmann_json)
