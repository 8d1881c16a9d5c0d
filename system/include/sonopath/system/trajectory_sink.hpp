#pragma once
// Where perception's result for a frame goes: in one process the control cycle's wait-free buffer
// (BufferSink); across machines a publisher (sonopath::dds). Called on the perception thread.

#include <Eigen/Geometry>

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "sonopath/system/frame_source.hpp"

namespace sonopath::system {

class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  virtual void publish(const core::ScanTrajectory& trajectory, const CapturedFrame& frame,
                       const Eigen::Isometry3d& base_from_camera) = 0;
};

// Into the cycle's buffer: the message as navigation reads it, on the controller's clock.
class BufferSink : public TrajectorySink {
 public:
  explicit BufferSink(TrajectoryBuffer& buffer) : buffer_(buffer) {}
  void publish(const core::ScanTrajectory& trajectory, const CapturedFrame& frame,
               const Eigen::Isometry3d& base_from_camera) override;

 private:
  TrajectoryBuffer& buffer_;
};

}  // namespace sonopath::system
