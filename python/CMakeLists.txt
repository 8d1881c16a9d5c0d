# The Python package `sonopath`: the C++ extension `_sonopath` (pybind11) and the pure-Python rest. In the build
# tree it lives in <build>/python (PYTHONPATH=<build>/python); `cmake --install` puts it where Debian's python3
# finds it for the prefix (the default /usr/local: lib/python3.N/dist-packages).
pybind11_add_module(sonopath_python MODULE NO_EXTRAS src/bindings.cpp)  # no LTO: a quicker link
set_target_properties(sonopath_python PROPERTIES OUTPUT_NAME _sonopath
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/sonopath)
target_link_libraries(sonopath_python PRIVATE sonopath::system sonopath::perception_io opencv_imgcodecs opencv_imgproc)
# Where the module finds default.yaml, the calibration and the robot when no installed share/ sits beside it.
target_compile_definitions(sonopath_python PRIVATE SONOPATH_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
sonopath_warnings(sonopath_python)

configure_file(sonopath/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/sonopath/__init__.py COPYONLY)

# Debian's python3 reads /usr/local/lib/python3.N/dist-packages and /usr/lib/python3/dist-packages.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(python_dir "lib/python3/dist-packages")
else()
  set(python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
endif()
set(SONOPATH_PYTHON_INSTALL_DIR "${python_dir}"
  CACHE STRING "Where `cmake --install` puts the Python package, relative to the prefix")
install(TARGETS sonopath_python LIBRARY DESTINATION ${SONOPATH_PYTHON_INSTALL_DIR}/sonopath)
install(FILES sonopath/__init__.py DESTINATION ${SONOPATH_PYTHON_INSTALL_DIR}/sonopath)
