add_executable(sonopath sonopath/main.cpp sonopath/figures.cpp sonopath/progress_bar.cpp)
target_link_libraries(sonopath PRIVATE sonopath::perception sonopath::sim opencv_imgproc opencv_imgcodecs
  nlohmann_json::nlohmann_json)
target_compile_definitions(sonopath PRIVATE SONOPATH_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
sonopath_warnings(sonopath)
