#pragma once
// trajectory.json (trajectory_json.hpp's format) a frame at a time, for a run that streams its results to
// disk as they come: the bytes are those of writeTrajectoryJson on the same frames. Throws InputError naming
// the path when the file cannot be opened or a write failed (from close() at the latest).

#include <string>

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/core/streamed_file.hpp"

namespace sonopath::perception {

class TrajectoryJsonWriter {
 public:
  explicit TrajectoryJsonWriter(const std::string& path);
  void write(const core::ScanTrajectory& frame);
  void checkWrites() const { file_.checkWrites(); }
  void close();  // writes the document's end

 private:
  core::StreamedFile file_;
  bool first_ = true, closed_ = false;
};

}  // namespace sonopath::perception
