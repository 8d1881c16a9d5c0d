#include "sonopath/system/link_params.hpp"

namespace sonopath::system {

namespace {

using P = LinkParams;

const core::ConfigSection<P>& section() {
  static const auto s =
      core::ConfigSection<P>()
          .heading("link", "The two-machine link over DDS (sonopath perceive / control, docs/deployment.md).")
          .text("link.security_keystore", &P::security_keystore,
                "DDS Security: an SROS2-layout keystore (scripts/make-keystore.sh); empty: an open link")
          .text("link.camera_enclave", &P::camera_enclave, "perceive's enclave in the keystore")
          .text("link.control_enclave", &P::control_enclave, "control's enclave in the keystore");
  return s;
}

}  // namespace

core::ConfigSchema LinkParams::configSchema() {
  return section().schema();
}

LinkParams LinkParams::fromConfig(const core::ConfigTree& t) {
  return section().read(t);
}

}  // namespace sonopath::system
