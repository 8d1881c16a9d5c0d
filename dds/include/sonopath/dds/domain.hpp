#pragma once
// The DDS domain a node joins, and how: open, or under DDS Security (the OMG specification SROS2 is) with
// one enclave of an SROS2-layout keystore (docs/deployment.md, "Security").

#include <filesystem>
#include <optional>
#include <string>

namespace sonopath::dds {

// A node's identity and permissions: the enclave `name` (e.g. /sonopath/control) of a keystore made by
// scripts/make-keystore.sh or `ros2 security create_enclave`.
class Enclave {
 public:
  // Every file the node needs, checked present and readable; throws ConfigError naming the first that is not
  // (a node given a keystore never falls back to an open link).
  static Enclave open(const std::filesystem::path& keystore, const std::string& name);

  const std::string& name() const noexcept { return name_; }
  const std::filesystem::path& dir() const noexcept { return dir_; }
  std::filesystem::path identityCa() const { return dir_ / "identity_ca.cert.pem"; }
  std::filesystem::path certificate() const { return dir_ / "cert.pem"; }
  std::filesystem::path privateKey() const { return dir_ / "key.pem"; }
  std::filesystem::path permissionsCa() const { return dir_ / "permissions_ca.cert.pem"; }
  std::filesystem::path governance() const { return dir_ / "governance.p7s"; }
  std::filesystem::path permissions() const { return dir_ / "permissions.p7s"; }

 private:
  std::string name_;
  std::filesystem::path dir_;
};

struct Domain {
  Domain(int id_ = 0) : id(id_) {}  // NOLINT: an open domain is just its number
  Domain(int id_, std::optional<Enclave> security_) : id(id_), security(std::move(security_)) {}

  int id = 0;                       // 0..232 (ROS_DOMAIN_ID)
  std::optional<Enclave> security;  // none: plain DDS, unauthenticated and unencrypted
};

}  // namespace sonopath::dds
