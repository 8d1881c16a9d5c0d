#pragma once
// Between sonopath's types and the generated message structs: stamps, poses, points. The structs' strings and
// sequences point into storage their owner keeps (no allocation per message once sized).

#include <Eigen/Geometry>
#include <cstdint>

#include "builtin_interfaces.h"
#include "geometry_msgs.h"

namespace sonopath::dds::wire {

inline builtin_interfaces_msg_dds__Time_ stamp(std::int64_t realtime_ns) {
  builtin_interfaces_msg_dds__Time_ t;
  const std::int64_t sec = realtime_ns / 1'000'000'000;
  t.sec = static_cast<std::int32_t>(sec);
  t.nanosec = static_cast<std::uint32_t>(realtime_ns - sec * 1'000'000'000);
  return t;
}
inline std::int64_t nanoseconds(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + t.nanosec;
}

inline geometry_msgs_msg_dds__Point_ point(const Eigen::Vector3d& p) {
  return {p.x(), p.y(), p.z()};
}
inline Eigen::Vector3d vector(const geometry_msgs_msg_dds__Point_& p) {
  return {p.x, p.y, p.z};
}
inline geometry_msgs_msg_dds__Quaternion_ quaternion(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}
inline Eigen::Quaterniond quaternion(const geometry_msgs_msg_dds__Quaternion_& q) {
  return {q.w, q.x, q.y, q.z};
}
inline geometry_msgs_msg_dds__Pose_ pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  return {point(p), quaternion(q)};
}
inline bool finite(const geometry_msgs_msg_dds__Point_& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
inline bool finite(const geometry_msgs_msg_dds__Quaternion_& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
inline bool unit(const geometry_msgs_msg_dds__Quaternion_& q) {
  return std::abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1.0) < 2e-3;
}

// A sequence over `n` elements of caller-owned storage (Cyclone must not free it).
template <typename Seq, typename T>
void view(Seq& seq, T* data, std::size_t n) {
  seq._buffer = data;
  seq._length = static_cast<std::uint32_t>(n);
  seq._maximum = static_cast<std::uint32_t>(n);
  seq._release = false;
}

}  // namespace sonopath::dds::wire
