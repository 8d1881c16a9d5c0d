#include "sonopath/dds/link_counters.hpp"

namespace sonopath::dds {

const char* dropReasonName(DropReason r) noexcept {
  switch (r) {
    case DropReason::kNonFinite:
      return "non_finite";
    case DropReason::kNotUnit:
      return "not_unit_quaternion";
    case DropReason::kWrongFrame:
      return "wrong_frame";
    case DropReason::kStampInFuture:
      return "stamp_in_future";
    case DropReason::kOutOfOrder:
      return "out_of_order";
    case DropReason::kBadSize:
      return "bad_size";
  }
  return "unknown";
}

std::uint64_t LinkCounters::droppedTotal() const noexcept {
  std::uint64_t n = 0;
  for (const auto& d : dropped) n += d.load();
  return n;
}

nlohmann::json LinkCounters::json() const {
  nlohmann::json by_reason = nlohmann::json::object();
  for (int i = 0; i < kDropReasons; ++i)
    by_reason[dropReasonName(static_cast<DropReason>(i))] = dropped[static_cast<std::size_t>(i)].load();
  return {{"published", published.load()}, {"publish_failed", publish_failed.load()},
          {"received", received.load()},   {"accepted", accepted.load()},
          {"lost", lost.load()},           {"dropped", droppedTotal()},
          {"dropped_by_reason", by_reason}};
}

}  // namespace sonopath::dds
