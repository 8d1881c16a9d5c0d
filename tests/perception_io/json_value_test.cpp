#include "sonopath/perception_io/json_value.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sonopath/core/error.hpp"

using nlohmann::json;
using sonopath::InputError;
using namespace sonopath::perception;

namespace {

// The message an InputError carries, or "" when none is thrown.
template <class F>
std::string messageOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(JsonValue, IntegersWithinTheirRange) {
  EXPECT_EQ(jsonInt(json(1024), "f.json", "w"), 1024);
  EXPECT_EQ(jsonInt(json(3.0), "f.json", "w"), 3);  // a writer that prints every number with a fraction
  EXPECT_EQ(jsonInteger(json(-9223372036854775807LL - 1), "f.json", "w"), INT64_MIN);
  EXPECT_EQ(jsonInteger(json(9223372036854775807ULL), "f.json", "w"), INT64_MAX);
}

TEST(JsonValue, NumbersOutsideTheIntegersRangeNameTheField) {
  // Each of these, converted by nlohmann's get<int>(), is undefined behaviour or a silent wrap.
  for (const json& v : {json(1e20), json(2147483648LL), json(-2147483649LL), json(18446744073709551615ULL),
                        json(9.223372036854775808e18), json(2.5), json(-0.5)}) {
    const auto m = messageOf([&] { jsonInt(v, "cal.json", "Cameras[0].SensorWidth"); });
    EXPECT_NE(m.find("cal.json: Cameras[0].SensorWidth must be a whole number in [-2147483648, 2147483647]"),
              std::string::npos)
        << v.dump() << ": " << m;
  }
  const auto m = messageOf([] { jsonInt(json(0), "cal.json", "SensorWidth", 1, 65536); });
  EXPECT_NE(m.find("SensorWidth must be a whole number in [1, 65536], is 0"), std::string::npos) << m;
}

TEST(JsonValue, TypeErrorsNameTheFieldAndTheValue) {
  EXPECT_NE(messageOf([] {
              jsonString(json(5), "cal.json", "Cameras[1].Location");
            }).find("cal.json: Cameras[1].Location must be a string, is 5"),
            std::string::npos);
  EXPECT_NE(messageOf([] {
              jsonBool(json("yes"), "t.json", "frames[0].valid");
            }).find("t.json: frames[0].valid must be true or false, is \"yes\""),
            std::string::npos);
  EXPECT_NE(messageOf([] {
              jsonNumber(json(nullptr), "t.json", "rotation[]");
            }).find("t.json: rotation[] must be a finite number, is null"),
            std::string::npos);
  EXPECT_NE(messageOf([] {
              jsonInt(json::array({1}), "b.json", "frames[2].frame_id");
            }).find("b.json: frames[2].frame_id must be a whole number"),
            std::string::npos);
  EXPECT_EQ(jsonString(json("D0"), "cal.json", "w"), "D0");
  EXPECT_TRUE(jsonBool(json(true), "t.json", "w"));
  EXPECT_DOUBLE_EQ(jsonNumber(json(0.25), "t.json", "w"), 0.25);
}
