#pragma once
// A point-cloud file's header (PCD or PLY), read and checked before PCL sees the file: PCL 1.13's PCD reader
// dereferences NULL on an empty or garbage file, and both readers allocate whatever a header announces (a PLY
// header with 4·10⁹ vertices asks for 48 GB). The header must be complete, name x, y and z, and announce no
// more points than the bytes after it can hold.

#include <cstdint>
#include <string>

namespace sonopath::perception::detail {

struct CloudHeader {
  std::uint64_t points = 0;      // announced
  std::uint64_t data_bytes = 0;  // after the header
};

enum class CloudFormat { kPcd, kPly };

// Throws InputError naming the file, the header field and its value.
CloudHeader readCloudHeader(const std::string& file, CloudFormat format);

}  // namespace sonopath::perception::detail
