# The files perception reads and writes, apart from its algorithms: recordings on disk (directory and
# k4arecorder MKV), the calibration, body-tracking and trajectory JSON, recording.yaml, checked whole-file I/O.
sonopath_module(perception_io
  src/body_tracking_json.cpp
  src/calibration_json.cpp
  src/cloud_header.cpp
  src/directory_recording.cpp
  src/input_file.cpp
  src/json_value.cpp
  src/mkv_recording.cpp
  src/open_recording.cpp
  src/output_file.cpp
  src/recording_yaml.cpp
  src/trajectory_json.cpp
  src/trajectory_json_writer.cpp
)
target_link_libraries(sonopath_perception_io
  PUBLIC sonopath::perception
  PUBLIC nlohmann_json::nlohmann_json  # trajectory_json.hpp hands out json values
  PRIVATE opencv_imgcodecs opencv_imgproc ${SONOPATH_FFMPEG_LINK_LIBRARIES})
target_include_directories(sonopath_perception_io SYSTEM PRIVATE ${SONOPATH_FFMPEG_INCLUDE_DIRS})
