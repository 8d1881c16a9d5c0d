// A third process on the link's domain, for the security tests: it tries to publish trajectories (their
// frame at x = 0.4817263549 m) and read joint states for a while and prints, as one JSON line, how far it
// got. With the camera node's own enclave it is a legitimate talker.
//   dds_rogue DOMAIN SECONDS [KEYSTORE ENCLAVE]   (without a keystore: a plain, unauthenticated participant)
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "sensor_msgs.h"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/dds/endpoint.hpp"
#include "sonopath/dds/link_names.hpp"
#include "sonopath_msgs.h"

using namespace sonopath;

constexpr double kMarker_m = 0.4817263549;

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: dds_rogue DOMAIN SECONDS [KEYSTORE ENCLAVE]\n");
    return 2;
  }
  const int domain_id = std::stoi(argv[1]);
  const double seconds = std::stod(argv[2]);
  nlohmann::json out = {
      {"participant", "refused"}, {"writer", "refused"}, {"reader", "refused"}, {"writer_matched", 0},
      {"reader_matched", 0},      {"joint_states", 0},   {"written", 0}};
  try {
    dds::Domain domain(domain_id);
    if (argc == 5) domain = dds::Domain(domain_id, dds::Enclave::open(argv[3], argv[4]));
    const dds::Entity participant = dds::createParticipant(domain);
    out["participant"] = "created";
    std::unique_ptr<dds::Writer<sonopath_msgs_msg_dds__ScanTrajectory_>> writer;
    std::unique_ptr<dds::Reader<sensor_msgs_msg_dds__JointState_>> reader;
    std::atomic<long> joint_states{0};
    try {
      writer = std::make_unique<dds::Writer<sonopath_msgs_msg_dds__ScanTrajectory_>>(
          participant.get(), dds::kTrajectoryTopic, &sonopath_msgs_msg_dds__ScanTrajectory__desc,
          dds::Qos::kDefault);
      out["writer"] = "created";
    } catch (const std::exception& e) {
      out["writer_error"] = e.what();
    }
    try {
      reader = std::make_unique<dds::Reader<sensor_msgs_msg_dds__JointState_>>(
          participant.get(), dds::kJointStatesTopic, &sensor_msgs_msg_dds__JointState__desc,
          dds::Qos::kDefault,
          [&](const sensor_msgs_msg_dds__JointState_&, const dds_sample_info_t&) { ++joint_states; });
      out["reader"] = "created";
    } catch (const std::exception& e) {
      out["reader_error"] = e.what();
    }
    // A well-formed trajectory every 20 ms: were it delivered, the control node would accept it. Its frame
    // lies at x = kMarker_m, a value the encryption test looks for on the wire.
    geometry_msgs_msg_dds__Pose_ path[2] = {{{0.5, 0, 0.3}, {0, 0, 0, 1}}, {{0.51, 0, 0.3}, {0, 0, 0, 1}}};
    char base[] = "panda_link0";
    sonopath_msgs_msg_dds__ScanTrajectory_ m{};
    m.header.frame_id = base;
    m.frame_valid = m.path_valid = true;
    m.frame = {{kMarker_m, 0, 0.3}, {0, 0, 0, 1}};
    m.path._buffer = path;
    m.path._length = m.path._maximum = 2;
    long written = 0;
    std::uint32_t writer_matched = 0, reader_matched = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    for (std::uint32_t n = 0; std::chrono::steady_clock::now() < end; ++n) {
      const std::int64_t now = control::realtimeNowNs();
      m.header.stamp = {static_cast<std::int32_t>(now / 1'000'000'000),
                        static_cast<std::uint32_t>(now % 1'000'000'000)};
      m.frame_number = n;
      if (writer) {
        written += writer->write(m);
        writer_matched = std::max(writer_matched, writer->matched());
      }
      if (reader) reader_matched = std::max(reader_matched, reader->matched());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    out["written"] = written;
    out["writer_matched"] = writer_matched;
    out["reader_matched"] = reader_matched;
    out["joint_states"] = joint_states.load();
  } catch (const std::exception& e) {
    out["participant_error"] = e.what();
  }
  std::printf("%s\n", out.dump().c_str());
  return 0;
}
