#pragma once
// The scan frame's origin held to the skin along y (docs/conventions.md, "Frame anchor"). The skeleton puts
// the origin at NECK, which still wanders by millimetres after the joint filter (the Kinect's joints jitter
// by about a centimetre); navigation carries the trajectory with the frame, so that wander moves x_d along
// the skin normal (−y on the scan line) and with it the probe force. The skin measured on the scan line moves
// far less. A complementary filter therefore sets the origin's y: the skeleton decides where it is over
// `time_constant_s`, the skin how it moves faster than that. Each trajectory abscissa keeps the skin's depth
// (its y in the skeleton's frame) averaged over the time constant; a frame's correction is the median
// departure of the measured depths from those averages, so it holds while the probe hides part of the line
// and a few bad fits beside it do not decide it. A frame that measures less than half the line counts as
// blind. x, z, the axes and α_head stay the skeleton's: the scan plane and the trajectory cut from it do not
// move. A blind frame lets the correction fade at the time constant: it made up for the skeleton's error of
// the moment, which the rigid segments keep to about a millimetre and the joint filter forgets within a
// second, so held through seconds of blindness it becomes an error of its own (in the simulator, 6 mm along
// the normal as the neck came back into view after a head turn the arm had hidden).

#include <cstdint>
#include <vector>

#include "sonopath/core/scan_frame.hpp"

namespace sonopath::perception {

class ScanFrameAnchor {
 public:
  // time_constant_s = 0 leaves the skeleton's frame unchanged; reset_s: a gap between frames this long
  // restarts the filter (as the joint filter does), and an abscissa unseen this long rejoins afresh.
  ScanFrameAnchor(double time_constant_s, double reset_s);

  // skeleton_frame: this instant's frame from the joints. skin: the skin at each trajectory abscissa, in the
  // same parent frame, non-finite where it was not measured; empty when nothing was. Returns the anchored
  // frame.
  core::ScanFrame update(const core::ScanFrame& skeleton_frame, const std::vector<Eigen::Vector3d>& skin,
                         std::int64_t timestamp_usec);
  void reset();
  // Room for a line of this many abscissae, so that update() allocates nothing.
  void reserve(std::size_t abscissae);

  // The origin's shift along y in the last update (m).
  double correctionM() const { return correction_m_; }

 private:
  double time_constant_s_, reset_s_;
  bool started_ = false;
  std::int64_t last_usec_ = 0;
  double correction_m_ = 0;
  // Per abscissa: the depth averaged over the time constant, and when it was last measured.
  std::vector<double> depth_m_;
  std::vector<std::int64_t> seen_usec_;
  std::vector<double> departures_m_;  // scratch
};

}  // namespace sonopath::perception
