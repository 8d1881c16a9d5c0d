#pragma once
// One JSON value read as the type a field needs. Every failure is an InputError naming the source and the
// field's path ("<source>: <where> must be …, is …"), and no number becomes an integer outside the integer's
// range: nlohmann's own get<int>() of 1e20 is undefined behaviour, and its type errors name no field.

#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace sonopath::perception {

std::string jsonString(const nlohmann::json& value, const std::string& source, const std::string& where);
bool jsonBool(const nlohmann::json& value, const std::string& source, const std::string& where);
// A finite number.
double jsonNumber(const nlohmann::json& value, const std::string& source, const std::string& where);
// A whole number in [lo, hi] (written as an integer, or as a number with no fraction such as 3.0).
std::int64_t jsonInteger(const nlohmann::json& value, const std::string& source, const std::string& where,
                         std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
                         std::int64_t hi = std::numeric_limits<std::int64_t>::max());
int jsonInt(const nlohmann::json& value, const std::string& source, const std::string& where,
            int lo = std::numeric_limits<int>::min(), int hi = std::numeric_limits<int>::max());

}  // namespace sonopath::perception
