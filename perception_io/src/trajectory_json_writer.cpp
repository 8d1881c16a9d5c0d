#include "sonopath/perception_io/trajectory_json_writer.hpp"

#include <nlohmann/json.hpp>

#include "sonopath/perception_io/trajectory_json.hpp"

namespace sonopath::perception {

// The document's keys in nlohmann's (sorted) order, as writeTrajectoryJson dumps them.
TrajectoryJsonWriter::TrajectoryJsonWriter(const std::string& path) : file_(path) {
  std::fputs("{\"frame\":\"depth_camera\",\"frames\":[", file_.get());
}

void TrajectoryJsonWriter::write(const core::ScanTrajectory& frame) {
  if (!first_) std::fputc(',', file_.get());
  first_ = false;
  std::fputs(trajectoryFrameToJson(frame).dump().c_str(), file_.get());
}

void TrajectoryJsonWriter::close() {
  if (!closed_) std::fputs("],\"units\":\"m\"}\n", file_.get());
  closed_ = true;
  file_.close();
}

}  // namespace sonopath::perception
