#pragma once
// Cyclone DDS's C API in RAII: a participant, typed writers and readers of the generated message types
// (dds/idl, ROS 2's mapping), the QoS profiles ROS 2 uses.

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "sonopath/dds/domain.hpp"

namespace sonopath::dds {

// An entity, deleted with its owner (dds_delete also deletes its children).
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& o) noexcept : e_(o.e_) { o.e_ = 0; }
  Entity& operator=(Entity&& o) noexcept {
    std::swap(e_, o.e_);
    return *this;
  }
  ~Entity() {
    if (e_ > 0) dds_delete(e_);
  }
  dds_entity_t get() const noexcept { return e_; }

 private:
  dds_entity_t e_ = 0;
};

// rmw's profiles (rmw/qos_profiles.h): the default one (reliable, volatile, keep last 10), sensor data
// (best effort, keep last 5), tf's (reliable, keep last 100); `latest` keeps one sample of a state.
enum class Qos { kDefault, kSensorData, kTf, kLatest };

// Throws std::runtime_error with Cyclone's message when `rc` is an error.
dds_entity_t check(dds_entity_t rc, const std::string& what);

// The topic `name` (ROS 2's rt/ prefix included by the caller) of a generated type on `participant`.
dds_entity_t createTopic(dds_entity_t participant, const char* name, const dds_topic_descriptor_t* type);
dds_entity_t createWriter(dds_entity_t participant, dds_entity_t topic, Qos qos);
// `on_data` runs on Cyclone's listener thread whenever samples arrive.
dds_entity_t createReader(dds_entity_t participant, dds_entity_t topic, Qos qos,
                          dds_on_data_available_fn on_data, void* arg);

// A participant on `domain` with ROS 2's participant user data (its enclave: "/" when open). Under DDS
// Security, Cyclone's three plugins (authentication, access control, cryptography) with the enclave's files;
// throws InputError naming the enclave when they refuse its identity or permissions.
Entity createParticipant(const Domain& domain);

template <typename Msg>
class Writer {
 public:
  Writer(dds_entity_t participant, const char* topic, const dds_topic_descriptor_t* type, Qos qos)
      : topic_(createTopic(participant, topic, type)),
        writer_(createWriter(participant, topic_.get(), qos)) {}
  // False when Cyclone refused the sample (counted by the caller).
  bool write(const Msg& m) noexcept { return dds_write(writer_.get(), &m) == DDS_RETCODE_OK; }
  std::uint32_t matched() const noexcept {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(writer_.get(), &s) == DDS_RETCODE_OK ? s.current_count : 0;
  }

 private:
  Entity topic_, writer_;
};

// Every sample that arrives is handed to `on_sample` on Cyclone's listener thread (loaned, valid only then).
template <typename Msg>
class Reader {
 public:
  using Callback = std::function<void(const Msg&, const dds_sample_info_t&)>;
  Reader(dds_entity_t participant, const char* topic, const dds_topic_descriptor_t* type, Qos qos,
         Callback cb)
      : callback_(std::move(cb)),
        topic_(createTopic(participant, topic, type)),
        reader_(createReader(participant, topic_.get(), qos, &Reader::onData, this)) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  std::uint32_t matched() const noexcept {
    dds_subscription_matched_status_t s{};
    return dds_get_subscription_matched_status(reader_.get(), &s) == DDS_RETCODE_OK ? s.current_count : 0;
  }

 private:
  static void onData(dds_entity_t reader, void* arg) {
    auto* self = static_cast<Reader*>(arg);
    constexpr int kBatch = 16;
    for (;;) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const int n = dds_take(reader, samples, infos, kBatch, kBatch);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) self->callback_(*static_cast<const Msg*>(samples[i]), infos[i]);
      dds_return_loan(reader, samples, n);
    }
  }

  Callback callback_;
  Entity topic_, reader_;
};

}  // namespace sonopath::dds
