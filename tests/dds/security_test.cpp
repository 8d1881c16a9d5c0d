// DDS Security's set-up on the link (docs/deployment.md, "Security"), with keystores scripts/make-keystore.sh
// makes: what is not a keystore is an error naming the file, an identity its CA did not sign is refused, and
// permissions that do not grant a topic refuse its writer and reader. Cyclone configures security per domain
// and process, so each test here runs one secured participant on a domain of its own; the nodes and the
// rogues on one domain are separate processes (tests/apps/two_node_test.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "sensor_msgs.h"
#include "sonopath/core/error.hpp"
#include "sonopath/dds/endpoint.hpp"
#include "sonopath/dds/link_names.hpp"
#include "sonopath_msgs.h"
#include "test_paths.hpp"

using namespace sonopath;
namespace fs = std::filesystem;

namespace {

const int kDomain =
    100 + (static_cast<int>(getpid()) * 7 + 4) % 100;  // link_test's scheme, a test of its own

// The keystores: ours (the two nodes and an observer) and another made by someone else with its own CAs.
class Security : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("sonopath-security-" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::string domain = " --domain " + std::to_string(kDomain);
    const auto make = [&](const fs::path& dir, const std::string& extra) {
      const std::string cmd = std::string(test::kMakeKeystore) + " " + dir.string() + domain + extra + " > " +
                              (root_ / "make.log").string() + " 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    };
    make(ours(), " --enclave /sonopath/observer=observer");
    make(theirs(), "");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path ours() { return root_ / "ours"; }
  static fs::path theirs() { return root_ / "theirs"; }
  static dds::Domain as(const fs::path& keystore, const std::string& enclave) {
    return {kDomain, dds::Enclave::open(keystore, enclave)};
  }

  static fs::path root_;
};
fs::path Security::root_;

using Trajectories = dds::Writer<sonopath_msgs_msg_dds__ScanTrajectory_>;
using JointStates = dds::Reader<sensor_msgs_msg_dds__JointState_>;

}  // namespace

// The observer's certificate is valid and its permissions let it read status, tf and probe poses: DDS
// Security refuses it a trajectory writer and a joint-state reader outright.
TEST_F(Security, PermissionsWithoutTheTopicRefuseTheWriter) {
  const dds::Entity observer = dds::createParticipant(as(ours(), "/sonopath/observer"));
  EXPECT_THROW(Trajectories(observer.get(), dds::kTrajectoryTopic,
                            &sonopath_msgs_msg_dds__ScanTrajectory__desc, dds::Qos::kDefault),
               std::runtime_error);
  EXPECT_THROW(JointStates(observer.get(), dds::kJointStatesTopic, &sensor_msgs_msg_dds__JointState__desc,
                           dds::Qos::kDefault, [](const auto&, const auto&) {}),
               std::runtime_error);
}

TEST_F(Security, AKeystoreThatIsNotOneIsAnErrorNamingTheFile) {
  EXPECT_THROW((void)dds::Enclave::open(root_ / "nowhere", "/sonopath/control"), ConfigError);
  try {
    (void)dds::Enclave::open(ours(), "/sonopath/nobody");
    ADD_FAILURE() << "opened an enclave that is not there";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("enclaves/sonopath/nobody/identity_ca.cert.pem"), std::string::npos)
        << e.what();
  }
  // A certificate its identity CA did not sign: DDS Security refuses the participant, no open link instead.
  const fs::path bad = root_ / "bad";
  fs::create_directories(bad / "enclaves/sonopath");
  fs::copy(ours() / "enclaves/sonopath/control", bad / "enclaves/sonopath/control");
  fs::copy_file(theirs() / "public/identity_ca.cert.pem",
                bad / "enclaves/sonopath/control/identity_ca.cert.pem", fs::copy_options::overwrite_existing);
  EXPECT_THROW(
      (void)dds::createParticipant(dds::Domain(kDomain + 1, dds::Enclave::open(bad, "/sonopath/control"))),
      InputError);
}
