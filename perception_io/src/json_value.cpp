#include "sonopath/perception_io/json_value.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "sonopath/core/error.hpp"

namespace sonopath::perception {

namespace {

[[noreturn]] void wrongType(const nlohmann::json& value, const std::string& source, const std::string& where,
                            const std::string& wanted) {
  std::string shown = value.dump();
  if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
  throw InputError(source + ": " + where + " must be " + wanted + ", is " + shown);
}

}  // namespace

std::string jsonString(const nlohmann::json& value, const std::string& source, const std::string& where) {
  if (!value.is_string()) wrongType(value, source, where, "a string");
  return value.get<std::string>();
}

bool jsonBool(const nlohmann::json& value, const std::string& source, const std::string& where) {
  if (!value.is_boolean()) wrongType(value, source, where, "true or false");
  return value.get<bool>();
}

double jsonNumber(const nlohmann::json& value, const std::string& source, const std::string& where) {
  if (!value.is_number() || !std::isfinite(value.get<double>()))
    wrongType(value, source, where, "a finite number");
  return value.get<double>();
}

std::int64_t jsonInteger(const nlohmann::json& value, const std::string& source, const std::string& where,
                         std::int64_t lo, std::int64_t hi) {
  const std::string wanted = "a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(hi)) wrongType(value, source, where, wanted);
    return static_cast<std::int64_t>(u);
  }
  if (value.is_number_integer()) {
    const auto i = value.get<std::int64_t>();
    if (i < lo || i > hi) wrongType(value, source, where, wanted);
    return i;
  }
  if (value.is_number_float()) {
    // Compared as doubles before any conversion: 2^63 is the first double past int64's range.
    const double d = value.get<double>();
    if (!(std::isfinite(d) && d == std::trunc(d) && d >= -9.223372036854775808e18 &&
          d < 9.223372036854775808e18))
      wrongType(value, source, where, wanted);
    const auto i = static_cast<std::int64_t>(d);
    if (i < lo || i > hi) wrongType(value, source, where, wanted);
    return i;
  }
  wrongType(value, source, where, wanted);
}

int jsonInt(const nlohmann::json& value, const std::string& source, const std::string& where, int lo,
            int hi) {
  return static_cast<int>(jsonInteger(value, source, where, lo, hi));
}

}  // namespace sonopath::perception
