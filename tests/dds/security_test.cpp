// DDS Security's set-up on the link (docs/deployment.md, "Security"), with keystores scripts/make-keystore.sh
// makes: what is not a keystore is an error naming the file, an identity its CA did not sign is refused, and
// permissions that do not grant a topic refuse its writer and reader. Cyclone configures security per domain
// and process, so each test here runs one secured participant on a domain of its own; the nodes and the
// rogues on one domain are separate processes (tests/apps/two_node_test.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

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

// Each way an enclave can be wrong is a ConfigError naming the file and what is wrong with it, before DDS
// Security sees it; the plugins' own refusal (here: permissions for another domain) is an InputError.
TEST_F(Security, AKeystoreThatIsNotOneIsAnErrorNamingTheFile) {
  EXPECT_THROW((void)dds::Enclave::open(root_ / "nowhere", "/sonopath/control"), ConfigError);
  // A copy of the control node's enclave with `change` applied: the error must name `file` and say `why`.
  int copies = 0;
  const auto expectRefused = [&](const char* file, const std::string& why, const auto& change) {
    const fs::path ks = root_ / ("bad" + std::to_string(++copies));
    const fs::path enclave = ks / "enclaves/sonopath/control";
    fs::create_directories(enclave.parent_path());
    fs::copy(ours() / "enclaves/sonopath/control", enclave);
    change(enclave);
    try {
      (void)dds::Enclave::open(ks, "/sonopath/control");
      ADD_FAILURE() << "opened an enclave with " << why;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find((enclave / file).string()), std::string::npos) << what;
      EXPECT_NE(what.find(why), std::string::npos) << what;
    }
  };
  const auto run = [](const std::string& cmd) {
    ASSERT_EQ(std::system((cmd + " > /dev/null 2>&1").c_str()), 0) << cmd;
  };
  expectRefused("permissions.p7s", "missing", [](const fs::path& e) { fs::remove(e / "permissions.p7s"); });
  expectRefused("cert.pem", "not signed by identity_ca.cert.pem", [&](const fs::path& e) {
    fs::copy_file(theirs() / "public/identity_ca.cert.pem", e / "identity_ca.cert.pem",
                  fs::copy_options::overwrite_existing);
  });
  expectRefused("key.pem", "not the key of cert.pem", [&](const fs::path& e) {
    fs::copy_file(ours() / "enclaves/sonopath/camera/key.pem", e / "key.pem",
                  fs::copy_options::overwrite_existing);
  });
  expectRefused("cert.pem", "expired", [&](const fs::path& e) {
    // The same key and name, certified by the same CA until yesterday.
    const std::string ca = (ours() / "public/identity_ca.cert.pem").string(),
                      ca_key = (ours() / "private/identity_ca.key.pem").string(), d = e.string();
    run("printf '[req]\\ndistinguished_name = dn\\nprompt = no\\n[dn]\\nCN = /sonopath/control\\n' > " + d +
        "/req.cnf && openssl req -new -key " + d + "/key.pem -config " + d + "/req.cnf -out " + d +
        "/cert.csr && openssl x509 -req -days -1 -in " + d + "/cert.csr -CA " + ca + " -CAkey " + ca_key +
        " -set_serial 7 -out " + d + "/cert.pem");
  });
  expectRefused("permissions.p7s", "does not verify", [](const fs::path& e) {
    // One granted topic renamed, the signature left as it was.
    std::ifstream in(e / "permissions.p7s");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("rt/joint_states");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 15, "rt/joint_statez");
    std::ofstream(e / "permissions.p7s") << text;
  });
  expectRefused("governance.p7s", "does not verify", [&](const fs::path& e) {
    fs::copy_file(theirs() / "enclaves/governance.p7s", e / "governance.p7s",
                  fs::copy_options::overwrite_existing);
  });
  // Valid files, but permissions for another domain: the plugins refuse the participant, no open link
  // instead.
  EXPECT_THROW(
      (void)dds::createParticipant(dds::Domain(kDomain + 1, dds::Enclave::open(ours(), "/sonopath/control"))),
      InputError);
}
