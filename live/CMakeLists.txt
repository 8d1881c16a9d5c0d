sonopath_module(live
  src/live_controller.cpp
  src/live_report.cpp
  src/live_runner.cpp
  src/recording_source.cpp
  src/timeline_samples.cpp
)
target_link_libraries(sonopath_live
  PUBLIC sonopath::system sonopath::control sonopath::perception
  PUBLIC nlohmann_json::nlohmann_json  # live_report.hpp hands out a json value
  PRIVATE Threads::Threads)
