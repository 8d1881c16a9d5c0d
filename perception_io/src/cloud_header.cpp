#include "cloud_header.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "sonopath/core/error.hpp"

namespace sonopath::perception::detail {

namespace {

// A header longer than this is not one (PCL's own files have a few hundred bytes).
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;

struct Text {
  std::string file;
  std::string head;  // the file's first kMaxHeaderBytes
  std::uint64_t size = 0;
};

Text readHead(const std::string& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError(file + ": cannot read point cloud (" + ec.message() + ")");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open point cloud");
  Text t{file, std::string(std::min<std::uint64_t>(size, kMaxHeaderBytes), '\0'), size};
  in.read(t.head.data(), static_cast<std::streamsize>(t.head.size()));
  if (in.gcount() != static_cast<std::streamsize>(t.head.size()))
    throw InputError(file + ": cannot read point cloud (short read)");
  return t;
}

[[noreturn]] void fail(const Text& t, const std::string& what) {
  throw InputError(t.file + ": " + what);
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::uint64_t count(const Text& t, const std::string& field, const std::string& value) {
  std::uint64_t n = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc() || end != value.data() + value.size())
    fail(t, "header field " + field + " is '" + value + "'; it must be a count (a non-negative integer)");
  return n;
}

// The header's lines up to and including the one that ends it; `end` is the offset of the data.
template <typename IsLast>
std::vector<std::vector<std::string>> headerLines(const Text& t, const char* format, IsLast is_last,
                                                  std::uint64_t* end) {
  std::vector<std::vector<std::string>> lines;
  std::size_t pos = 0;
  while (pos < t.head.size()) {
    const std::size_t nl = t.head.find('\n', pos);
    if (nl == std::string::npos) break;
    std::string line = t.head.substr(pos, nl - pos);
    pos = nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find('\0') != std::string::npos)
      fail(t, std::string("not a ") + format + " point cloud (binary bytes in its header)");
    auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    lines.push_back(std::move(w));
    if (is_last(lines.back())) {
      *end = pos;
      return lines;
    }
  }
  if (t.size == 0) fail(t, std::string("empty file (a ") + format + " point cloud was expected)");
  fail(t, std::string("not a ") + format + " point cloud: its header does not end within the first " +
              std::to_string(std::min<std::uint64_t>(t.size, kMaxHeaderBytes)) + " bytes");
}

// Whether `points` of at least `bytes_per_point` fit in `data_bytes` (divided, so no product overflows).
void checkFits(const Text& t, const char* format, std::uint64_t points, std::uint64_t bytes_per_point,
               std::uint64_t data_bytes, const std::string& encoding) {
  if (bytes_per_point == 0) return;
  if (points > data_bytes / bytes_per_point)
    fail(t, std::string(format) + " header announces " + std::to_string(points) + " points but only " +
                std::to_string(data_bytes) + " bytes of data follow (" + encoding + ", at least " +
                std::to_string(bytes_per_point) + " bytes a point)");
}

CloudHeader readPcd(const Text& t) {
  std::uint64_t end = 0;
  const auto lines = headerLines(
      t, "PCD", [](const auto& w) { return w[0] == "DATA"; }, &end);
  std::vector<std::string> fields, sizes, types, counts;
  std::uint64_t width = 0, height = 0, points = 0;
  bool has_width = false, has_height = false, has_points = false;
  std::string data;
  for (const auto& w : lines) {
    const std::vector<std::string> rest(w.begin() + 1, w.end());
    if (w[0] == "FIELDS")
      fields = rest;
    else if (w[0] == "SIZE")
      sizes = rest;
    else if (w[0] == "TYPE")
      types = rest;
    else if (w[0] == "COUNT")
      counts = rest;
    else if (w[0] == "WIDTH" || w[0] == "HEIGHT" || w[0] == "POINTS") {
      if (rest.size() != 1) fail(t, "PCD header field " + w[0] + " needs one value");
      const std::uint64_t n = count(t, w[0], rest[0]);
      if (w[0] == "WIDTH") width = n, has_width = true;
      if (w[0] == "HEIGHT") height = n, has_height = true;
      if (w[0] == "POINTS") points = n, has_points = true;
    } else if (w[0] == "DATA") {
      data = rest.empty() ? "" : rest[0];
    } else if (w[0] != "VERSION" && w[0] != "VIEWPOINT") {
      fail(t, "not a PCD point cloud: unknown header field '" + w[0] + "'");
    }
  }
  if (fields.empty()) fail(t, "PCD header has no FIELDS");
  for (const char* axis : {"x", "y", "z"})
    if (std::find(fields.begin(), fields.end(), axis) == fields.end())
      fail(t, std::string("PCD header FIELDS has no '") + axis + "'");
  if (counts.empty()) counts.assign(fields.size(), "1");
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    fail(t, "PCD header: FIELDS, SIZE, TYPE and COUNT name " + std::to_string(fields.size()) + ", " +
                std::to_string(sizes.size()) + ", " + std::to_string(types.size()) + " and " +
                std::to_string(counts.size()) + " fields");
  std::uint64_t point_bytes = 0, values = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::uint64_t size = count(t, "SIZE", sizes[i]), n = count(t, "COUNT", counts[i]);
    if (size != 1 && size != 2 && size != 4 && size != 8)
      fail(t, "PCD header SIZE of " + fields[i] + " is " + sizes[i] + "; it must be 1, 2, 4 or 8");
    if (types[i] != "F" && types[i] != "I" && types[i] != "U")
      fail(t, "PCD header TYPE of " + fields[i] + " is '" + types[i] + "'; it must be F, I or U");
    if (n == 0 || n > 1'000'000) fail(t, "PCD header COUNT of " + fields[i] + " is " + counts[i]);
    point_bytes += size * n;
    values += n;
  }
  if (!has_width || !has_height) fail(t, "PCD header needs WIDTH and HEIGHT");
  if (height != 0 && width > std::numeric_limits<std::uint64_t>::max() / height)
    fail(t, "PCD header WIDTH × HEIGHT overflows");
  if (!has_points) points = width * height;
  if (points != width * height)
    fail(t, "PCD header POINTS is " + std::to_string(points) + " but WIDTH × HEIGHT is " +
                std::to_string(width * height));
  const std::uint64_t data_bytes = t.size - end;
  if (data == "ascii") {
    checkFits(t, "PCD", points, values, data_bytes, "ascii");  // a digit or a separator a value
  } else if (data == "binary") {
    checkFits(t, "PCD", points, point_bytes, data_bytes, "binary");
  } else if (data == "binary_compressed") {
    if (points > 0) {
      if (data_bytes < 8) fail(t, "PCD binary_compressed data has no sizes");
      std::array<unsigned char, 8> sizes_le{};
      std::ifstream in(t.file, std::ios::binary);
      in.seekg(static_cast<std::streamoff>(end));
      in.read(reinterpret_cast<char*>(sizes_le.data()), 8);
      const auto le = [&](int at) {
        return static_cast<std::uint64_t>(sizes_le[at]) | static_cast<std::uint64_t>(sizes_le[at + 1]) << 8 |
               static_cast<std::uint64_t>(sizes_le[at + 2]) << 16 |
               static_cast<std::uint64_t>(sizes_le[at + 3]) << 24;
      };
      const std::uint64_t packed = le(0), unpacked = le(4);
      if (!in || packed > data_bytes - 8)
        fail(t, "PCD binary_compressed data announces " + std::to_string(packed) + " bytes but " +
                    std::to_string(data_bytes - 8) + " follow");
      if (points > std::numeric_limits<std::uint64_t>::max() / point_bytes ||
          unpacked != points * point_bytes)
        fail(t, "PCD binary_compressed data unpacks to " + std::to_string(unpacked) + " bytes, not the " +
                    std::to_string(points) + " points × " + std::to_string(point_bytes) + " bytes announced");
    }
  } else {
    fail(t, "PCD header DATA is '" + data + "'; it must be ascii, binary or binary_compressed");
  }
  return {points, data_bytes};
}

std::uint64_t plyTypeBytes(const Text& t, const std::string& type) {
  static const std::array<std::pair<const char*, std::uint64_t>, 16> kTypes{{{"char", 1},
                                                                             {"int8", 1},
                                                                             {"uchar", 1},
                                                                             {"uint8", 1},
                                                                             {"short", 2},
                                                                             {"int16", 2},
                                                                             {"ushort", 2},
                                                                             {"uint16", 2},
                                                                             {"int", 4},
                                                                             {"int32", 4},
                                                                             {"uint", 4},
                                                                             {"uint32", 4},
                                                                             {"float", 4},
                                                                             {"float32", 4},
                                                                             {"double", 8},
                                                                             {"float64", 8}}};
  for (const auto& [name, bytes] : kTypes)
    if (type == name) return bytes;
  fail(t, "PLY header property type '" + type + "' is unknown");
}

CloudHeader readPly(const Text& t) {
  if (t.head.rfind("ply", 0) != 0) {
    if (t.size == 0) fail(t, "empty file (a PLY point cloud was expected)");
    fail(t, "not a PLY point cloud (it does not start with 'ply')");
  }
  std::uint64_t end = 0;
  const auto lines = headerLines(
      t, "PLY", [](const auto& w) { return w[0] == "end_header"; }, &end);
  struct Element {
    std::string name;
    std::uint64_t count = 0, min_bytes = 0, properties = 0;
    std::vector<std::string> names;
  };
  std::vector<Element> elements;
  std::string format;
  for (const auto& w : lines) {
    if (w[0] == "ply" || w[0] == "comment" || w[0] == "obj_info" || w[0] == "end_header") continue;
    if (w[0] == "format") {
      format = w.size() > 1 ? w[1] : "";
    } else if (w[0] == "element") {
      if (w.size() != 3) fail(t, "PLY header: an element line needs a name and a count");
      elements.push_back({w[1], count(t, "element " + w[1], w[2]), 0, 0, {}});
    } else if (w[0] == "property") {
      if (elements.empty()) fail(t, "PLY header: a property before any element");
      auto& e = elements.back();
      if (w.size() == 5 && w[1] == "list") {
        e.min_bytes += plyTypeBytes(t, w[2]);  // the count; the items may be none
        plyTypeBytes(t, w[3]);
        e.names.push_back(w[4]);
      } else if (w.size() == 3) {
        e.min_bytes += plyTypeBytes(t, w[1]);
        e.names.push_back(w[2]);
      } else {
        fail(t, "PLY header: a property line needs a type and a name");
      }
      ++e.properties;
    } else {
      fail(t, "not a PLY point cloud: unknown header line '" + w[0] + "'");
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    fail(t, "PLY header format is '" + format +
                "'; it must be ascii, binary_little_endian or binary_big_endian");
  const auto vertex =
      std::find_if(elements.begin(), elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) fail(t, "PLY header has no vertex element");
  for (const char* axis : {"x", "y", "z"})
    if (std::find(vertex->names.begin(), vertex->names.end(), axis) == vertex->names.end())
      fail(t, std::string("PLY header: the vertex element has no property '") + axis + "'");
  const std::uint64_t data_bytes = t.size - end;
  std::uint64_t need = 0;
  for (const auto& e : elements) {
    // ascii: a digit or a separator a property; binary: the fixed sizes.
    const std::uint64_t per = format == "ascii" ? e.properties : e.min_bytes;
    checkFits(t, "PLY", e.count, per, data_bytes - std::min(need, data_bytes), format + " " + e.name);
    need += e.count * per;
  }
  return {vertex->count, data_bytes};
}

}  // namespace

CloudHeader readCloudHeader(const std::string& file, CloudFormat format) {
  const Text t = readHead(file);
  return format == CloudFormat::kPcd ? readPcd(t) : readPly(t);
}

}  // namespace sonopath::perception::detail
