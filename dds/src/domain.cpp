#include "sonopath/dds/domain.hpp"

#include <fstream>

#include "sonopath/core/error.hpp"

namespace sonopath::dds {

Enclave Enclave::open(const std::filesystem::path& keystore, const std::string& name) {
  const auto where = "security keystore " + keystore.string();
  if (name.empty() || name.front() != '/' || name.find("..") != std::string::npos)
    throw ConfigError(where + ": enclave '" + name +
                      "': expected an absolute name such as /sonopath/control");
  if (!std::filesystem::is_directory(keystore))
    throw ConfigError(where + ": not a directory (scripts/make-keystore.sh makes one)");
  Enclave e;
  e.name_ = name;
  e.dir_ = keystore / "enclaves" / name.substr(1);
  for (const auto& file : {e.identityCa(), e.certificate(), e.privateKey(), e.permissionsCa(), e.governance(),
                           e.permissions()}) {
    std::ifstream in(file);
    if (!in || in.peek() == std::ifstream::traits_type::eof())
      throw ConfigError(where + ": enclave " + name + ": " + file.string() +
                        " is missing, unreadable or empty");
  }
  return e;
}

}  // namespace sonopath::dds
