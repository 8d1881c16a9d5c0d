#include "scan_frame_anchor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonopath::perception {

namespace {

// Less of the line than this says too little: a few abscissae at the edge of the probe's shadow, or fits on
// the arm beside it, moved the origin by centimetres in the simulator before this rule.
constexpr double kMinMeasuredShare = 0.5;
// The median needs this share of the line compared with its averages; otherwise the correction holds while
// the newly seen abscissae start their averages.
constexpr double kMinComparedShare = 0.25;

}  // namespace

ScanFrameAnchor::ScanFrameAnchor(double time_constant_s, double reset_s)
    : time_constant_s_(time_constant_s), reset_s_(reset_s) {
  if (!(time_constant_s >= 0.0) || !(reset_s > 0.0))
    throw std::invalid_argument("ScanFrameAnchor: the time constant must be ≥ 0 and the reset gap > 0");
}

void ScanFrameAnchor::reset() {
  started_ = false;
  correction_m_ = 0.0;
  depth_m_.clear();
  seen_usec_.clear();
}

void ScanFrameAnchor::reserve(std::size_t abscissae) {
  depth_m_.reserve(abscissae);
  seen_usec_.reserve(abscissae);
  departures_m_.reserve(abscissae);
}

core::ScanFrame ScanFrameAnchor::update(const core::ScanFrame& frame,
                                        const std::vector<Eigen::Vector3d>& skin,
                                        std::int64_t timestamp_usec) {
  const double dt = 1e-6 * static_cast<double>(timestamp_usec - last_usec_);
  if (!started_ || !(dt >= 0.0) || dt > reset_s_) reset();
  const double fade = started_ && time_constant_s_ > 0.0 ? std::exp(-dt / time_constant_s_) : 0.0;
  started_ = true;
  last_usec_ = timestamp_usec;

  const auto measured =
      std::count_if(skin.begin(), skin.end(), [](const Eigen::Vector3d& p) { return p.allFinite(); });
  const double line = static_cast<double>(skin.size());
  if (measured > 0 && static_cast<double>(measured) >= kMinMeasuredShare * line) {
    if (skin.size() != depth_m_.size()) {  // another trajectory layout: nothing to compare with
      depth_m_.assign(skin.size(), 0.0);
      seen_usec_.assign(skin.size(), -1);
    }
    const Eigen::Vector3d y = frame.rotation.col(1);
    // An abscissa unseen for longer than reset_s starts its average again: meanwhile the head may have turned
    // the scan line to a part of the neck at another depth, which is no motion of the origin.
    const auto remembered = [&](std::size_t i) {
      return seen_usec_[i] >= 0 && 1e-6 * static_cast<double>(timestamp_usec - seen_usec_[i]) <= reset_s_;
    };
    // The skeleton's origin moved along y by however much the skin came nearer than its average depth.
    departures_m_.clear();
    for (std::size_t i = 0; i < skin.size(); ++i)
      if (skin[i].allFinite() && remembered(i))
        departures_m_.push_back(y.dot(skin[i] - frame.origin_m) - depth_m_[i]);
    if (static_cast<double>(departures_m_.size()) >= kMinComparedShare * line) {
      const auto mid = departures_m_.begin() + static_cast<std::ptrdiff_t>(departures_m_.size() / 2);
      std::nth_element(departures_m_.begin(), mid, departures_m_.end());
      correction_m_ = fade * *mid;
    }
    for (std::size_t i = 0; i < skin.size(); ++i) {
      if (!skin[i].allFinite()) continue;
      const double depth = y.dot(skin[i] - frame.origin_m);
      // A new abscissa joins at the depth the correction implies, so it does not pull on it.
      depth_m_[i] = remembered(i) ? depth + fade * (depth_m_[i] - depth) : depth - correction_m_;
      seen_usec_[i] = timestamp_usec;
    }
  } else {
    correction_m_ *= fade;  // blind: the skeleton's error it made up for is not the one of this frame
  }
  core::ScanFrame out = frame;
  out.origin_m += correction_m_ * frame.rotation.col(1);
  return out;
}

}  // namespace sonopath::perception
