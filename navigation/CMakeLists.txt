sonopath_module(navigation src/weighting_factors.cpp)
target_link_libraries(sonopath_navigation PUBLIC sonopath::core Eigen3::Eigen)
