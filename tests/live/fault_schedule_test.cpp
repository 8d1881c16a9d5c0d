#include "sonopath/live/fault_schedule.hpp"

#include <gtest/gtest.h>

#include "sonopath/core/error.hpp"

using sonopath::UsageError;
using namespace sonopath::live;

TEST(FaultSchedule, ParsesStartAndDuration) {
  const auto w = parseFaultWindow(FaultKind::kCameraBlackout, "12.5:2", "--camera-blackout");
  EXPECT_DOUBLE_EQ(w.start_s, 12.5);
  EXPECT_DOUBLE_EQ(w.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(w.end_s(), 14.5);
  FaultSchedule s{{w, parseFaultWindow(FaultKind::kPerceptionStall, "0:1", "--perception-stall")}};
  EXPECT_TRUE(s.active(FaultKind::kCameraBlackout, 12.5));
  EXPECT_FALSE(s.active(FaultKind::kCameraBlackout, 14.5));  // [start, end)
  EXPECT_FALSE(s.active(FaultKind::kSkeletonLoss, 13.0));
  EXPECT_TRUE(s.active(FaultKind::kPerceptionStall, 0.5));
  EXPECT_DOUBLE_EQ(s.activeUntil(FaultKind::kCameraBlackout, 13.0), 14.5);
  EXPECT_DOUBLE_EQ(s.activeUntil(FaultKind::kCameraBlackout, 20.0), 20.0);
}

TEST(FaultSchedule, RejectsWhatIsNotAWindowNamingTheOption) {
  for (const char* bad :
       {"", "5", "5:", ":2", "a:1", "1:b", "-1:2", "1:0", "1:-2", "nan:1", "1:inf", "1:2:3", "1 :2"}) {
    try {
      parseFaultWindow(FaultKind::kSkeletonLoss, bad, "--skeleton-loss");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--skeleton-loss"), std::string::npos) << e.what();
    }
  }
}
