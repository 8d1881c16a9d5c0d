#include "sonopath/dds/endpoint.hpp"

#include <stdexcept>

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

}  // namespace

dds_entity_t check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("dds: " + what + ": " + dds_strretcode(rc));
  return rc;
}

Entity createParticipant(int domain) {
  if (domain < 0 || domain > 232)
    throw std::invalid_argument("dds: domain " + std::to_string(domain) + " is not 0..232");
  dds_qos_t* q = dds_create_qos();
  static const char kUserData[] = "enclave=/;";  // what rmw_cyclonedds announces
  dds_qset_userdata(q, kUserData, sizeof kUserData - 1);
  const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(domain), q, nullptr);
  dds_delete_qos(q);
  return Entity(check(p, "participant on domain " + std::to_string(domain)));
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
