sonopath_module(core src/config_schema.cpp src/config_tree.cpp src/invalid_reason.cpp src/quantile.cpp src/quantile_sketch.cpp src/streamed_file.cpp)
target_link_libraries(sonopath_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
