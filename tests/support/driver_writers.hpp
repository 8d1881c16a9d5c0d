#pragma once
// The Azure Kinect ROS 2 driver's three topics as a test publishes them (a driver on `domain`).

#include "sensor_msgs.h"
#include "sonopath/dds/endpoint.hpp"
#include "visualization_msgs.h"

namespace sonopath::test {

struct DriverWriters {
  explicit DriverWriters(int domain)
      : participant(dds::createParticipant(domain)),
        info(participant.get(), "rt/depth/camera_info", &sensor_msgs_msg_dds__CameraInfo__desc,
             dds::Qos::kDefault),
        image(participant.get(), "rt/depth/image_raw", &sensor_msgs_msg_dds__Image__desc, dds::Qos::kDefault),
        markers(participant.get(), "rt/body_tracking_data", &visualization_msgs_msg_dds__MarkerArray__desc,
                dds::Qos::kDefault) {}
  bool matched() const { return info.matched() > 0 && image.matched() > 0 && markers.matched() > 0; }

  dds::Entity participant;
  dds::Writer<sensor_msgs_msg_dds__CameraInfo_> info;
  dds::Writer<sensor_msgs_msg_dds__Image_> image;
  dds::Writer<visualization_msgs_msg_dds__MarkerArray_> markers;
};

}  // namespace sonopath::test
