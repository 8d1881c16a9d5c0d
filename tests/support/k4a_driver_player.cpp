// Plays a recording as the Azure Kinect ROS 2 driver publishes a live camera: per frame, depth/camera_info,
// depth/image_raw (16UC1 mm) and body_tracking_data (a MarkerArray, id = body × 100 + joint, metres in the
// depth camera frame), all stamped with the capture (now + the frame's offset), at the recording's pace.
// usage: k4a_driver_player RECORDING DOMAIN [START_DELAY_S [SLOWDOWN]] — SLOWDOWN > 1 sends the frames that
// many times slower than they were recorded (their stamps keep the recorded spacing), so that a test's
// perception keeps up with every frame on a loaded machine.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "driver_writers.hpp"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "visualization_msgs.h"

using namespace sonopath;

int main(int argc, char** argv) {
  if (argc < 3) return 2;
  const auto recording = perception::openRecording(argv[1], std::nullopt);
  const int domain = std::stoi(argv[2]);
  const double delay_s = argc > 3 ? std::stod(argv[3]) : 1.0;
  const double slowdown = argc > 4 ? std::stod(argv[4]) : 1.0;
  test::DriverWriters driver(domain);
  auto& info = driver.info;
  auto& image = driver.image;
  auto& markers = driver.markers;
  // Discovery: every topic matched by a reader (the camera node), or the delay if none comes.
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  for (int i = 0; i < 1000 && !driver.matched(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto c = recording->depthIntrinsics();
  const auto d = c.opencvDistortion();
  char model[] = "rational_polynomial", frame_id[] = "depth_camera_link", encoding[] = "16UC1", empty[] = "";
  // The calibration once ahead (as a driver already running has sent it): no first image arrives before it.
  const auto cameraInfo = [&](const builtin_interfaces_msg_dds__Time_& stamp, std::vector<double>& dv) {
    sensor_msgs_msg_dds__CameraInfo_ ci{};
    ci.header = {stamp, frame_id};
    ci.width = static_cast<std::uint32_t>(c.width()), ci.height = static_cast<std::uint32_t>(c.height());
    ci.distortion_model = model;
    ci.d = {8, 8, dv.data(), false};
    const double k[9] = {c.fx(), 0, c.cx(), 0, c.fy(), c.cy(), 0, 0, 1};
    std::copy(k, k + 9, ci.k);
    return ci;
  };
  std::vector<double> dv(d.begin(), d.end());
  info.write(cameraInfo({0, 0}, dv));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::int64_t start_rt = control::realtimeNowNs(), start_mono = control::monotonicNowNs();
  std::int64_t first_usec = 0;
  for (int i = 0; i < recording->frameCount(); ++i) {
    const auto f = recording->frame(i);
    if (i == 0) first_usec = f.timestamp_usec;
    const std::int64_t offset_ns = (f.timestamp_usec - first_usec) * 1000;
    control::sleepUntilNs(start_mono + static_cast<std::int64_t>(slowdown * static_cast<double>(offset_ns)));
    const std::int64_t stamp_ns = start_rt + offset_ns;
    const builtin_interfaces_msg_dds__Time_ stamp{static_cast<std::int32_t>(stamp_ns / 1'000'000'000),
                                                  static_cast<std::uint32_t>(stamp_ns % 1'000'000'000)};
    info.write(cameraInfo(stamp, dv));

    sensor_msgs_msg_dds__Image_ im{};
    im.header = {stamp, frame_id};
    im.width = static_cast<std::uint32_t>(f.depth_mm.cols),
    im.height = static_cast<std::uint32_t>(f.depth_mm.rows);
    im.encoding = encoding;
    im.step = 2 * im.width;
    const auto bytes = static_cast<std::uint32_t>(f.depth_mm.total() * 2);
    im.data = {bytes, bytes, f.depth_mm.data, false};
    image.write(im);

    std::vector<visualization_msgs_msg_dds__Marker_> ms;
    for (const auto& b : f.bodies)
      for (int j = 0; j < perception::kJointCount; ++j) {
        visualization_msgs_msg_dds__Marker_ m{};
        m.header = {stamp, frame_id};
        m.ns = empty, m.text = empty, m.mesh_resource = empty;
        m.id = b.id * 100 + j;
        m.type = 2;  // SPHERE
        const auto& p = b.joints_m[static_cast<std::size_t>(j)];
        m.pose.position = {p.x(), p.y(), p.z()};
        m.pose.orientation.w = 1.0;
        m.scale = {0.05, 0.05, 0.05};
        m.color = {0, 1, 0, 1};
        m.lifetime = {0, 250'000'000};
        ms.push_back(m);
      }
    visualization_msgs_msg_dds__MarkerArray_ ma{};
    ma.markers = {static_cast<std::uint32_t>(ms.size()), static_cast<std::uint32_t>(ms.size()), ms.data(),
                  false};
    markers.write(ma);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the last samples leave
  std::printf("k4a_driver_player: %d frames\n", recording->frameCount());
  return 0;
}
