#include "sonopath/dds/endpoint.hpp"

#include <filesystem>
#include <stdexcept>

#include "sonopath/core/error.hpp"

namespace sonopath::dds {

namespace {

dds_qos_t* makeQos(Qos profile) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  switch (profile) {
    case Qos::kDefault:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
      break;
    case Qos::kSensorData:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
      break;
    case Qos::kTf:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 100);
      break;
    case Qos::kLatest:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
  }
  // Plain CDR (XCDR1), what ROS 2 Humble's rmw_cyclonedds sends and expects.
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

// The DDS Security properties of the OMG specification, as Cyclone reads them from the participant's QoS.
void setSecurity(dds_qos_t* q, const Enclave& e) {
  // Each plugin: its property prefix, its library and its entry points.
  struct Plugin {
    const char *prefix, *library, *init, *finalize;
  };
  for (const Plugin& p :
       {Plugin{"dds.sec.auth.", "dds_security_auth", "init_authentication", "finalize_authentication"},
        Plugin{"dds.sec.access.", "dds_security_ac", "init_access_control", "finalize_access_control"},
        Plugin{"dds.sec.crypto.", "dds_security_crypto", "init_crypto", "finalize_crypto"}}) {
    const std::string path =
        (std::filesystem::path(SONOPATH_DDS_SECURITY_PLUGIN_DIR) / (std::string("lib") + p.library + ".so"))
            .string();
    if (!std::filesystem::exists(path))
      throw ConfigError("dds: the DDS Security plugin " + path +
                        " is missing (Debian's libddsc0debian ships it; scripts/install-deps.sh)");
    const std::string prefix = p.prefix;
    dds_qset_prop(q, (prefix + "library.path").c_str(), path.c_str());
    dds_qset_prop(q, (prefix + "library.init").c_str(), p.init);
    dds_qset_prop(q, (prefix + "library.finalize").c_str(), p.finalize);
  }
  const auto file = [&](const char* name, const std::filesystem::path& path) {
    dds_qset_prop(q, name, ("file:" + std::filesystem::absolute(path).string()).c_str());
  };
  file("dds.sec.auth.identity_ca", e.identityCa());
  file("dds.sec.auth.identity_certificate", e.certificate());
  file("dds.sec.auth.private_key", e.privateKey());
  file("dds.sec.access.permissions_ca", e.permissionsCa());
  file("dds.sec.access.governance", e.governance());
  file("dds.sec.access.permissions", e.permissions());
}

}  // namespace

dds_entity_t check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("dds: " + what + ": " + dds_strretcode(rc));
  return rc;
}

Entity createParticipant(const Domain& domain) {
  if (domain.id < 0 || domain.id > 232)
    throw std::invalid_argument("dds: domain " + std::to_string(domain.id) + " is not 0..232");
  dds_qos_t* q = dds_create_qos();
  // What rmw_cyclonedds announces: the enclave the participant runs in.
  const std::string user_data = "enclave=" + (domain.security ? domain.security->name() : "/") + ";";
  dds_qset_userdata(q, user_data.data(), user_data.size());
  if (domain.security) setSecurity(q, *domain.security);
  const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(domain.id), q, nullptr);
  dds_delete_qos(q);
  if (p < 0 && domain.security)
    throw InputError("dds: DDS Security refused enclave " + domain.security->name() + " (" +
                     domain.security->dir().string() + "): " + dds_strretcode(p) +
                     "; check that cert.pem is signed by identity_ca.cert.pem and matches key.pem, that "
                     "both signed documents are signed by permissions_ca.cert.pem, that they grant domain " +
                     std::to_string(domain.id) + ", and their validity dates");
  return Entity(check(p, "participant on domain " + std::to_string(domain.id)));
}

dds_entity_t createTopic(dds_entity_t participant, const char* name, const dds_topic_descriptor_t* type) {
  return check(dds_create_topic(participant, type, name, nullptr, nullptr), std::string("topic ") + name);
}

dds_entity_t createWriter(dds_entity_t participant, dds_entity_t topic, Qos qos) {
  dds_qos_t* q = makeQos(qos);
  const dds_entity_t w = dds_create_writer(participant, topic, q, nullptr);
  dds_delete_qos(q);
  return check(w, "writer");
}

dds_entity_t createReader(dds_entity_t participant, dds_entity_t topic, Qos qos,
                          dds_on_data_available_fn on_data, void* arg) {
  dds_qos_t* q = makeQos(qos);
  dds_listener_t* l = dds_create_listener(arg);
  dds_lset_data_available(l, on_data);
  const dds_entity_t r = dds_create_reader(participant, topic, q, l);
  dds_delete_listener(l);
  dds_delete_qos(q);
  return check(r, "reader");
}

}  // namespace sonopath::dds
