#pragma once
// The PLplot colours of the closed-loop pictures (timeline.png, campaign.png): the modes as backgrounds
// (green waiting, yellow recovery, red scanning, blue human-guided) and the line colours.

#include <plstream.h>

#include "sonopath/navigation/mode.hpp"

namespace sonopath::apps {

// Colour map 0 indices (PLplot takes them as integers).
inline constexpr int kBackground = 0, kBlack = 1, kWaiting = 2, kRecovery = 3, kScanning = 4, kGuided = 5,
                     kX = 6, kY = 7, kZ = 8, kGrid = 9;

inline void setColours(plstream& p) {
  p.scol0(kBackground, 255, 255, 255);
  p.scol0(kBlack, 0, 0, 0);
  p.scol0(kWaiting, 198, 239, 198);
  p.scol0(kRecovery, 255, 243, 176);
  p.scol0(kScanning, 255, 205, 205);
  p.scol0(kGuided, 200, 215, 255);
  p.scol0(kX, 200, 30, 30);
  p.scol0(kY, 30, 150, 30);
  p.scol0(kZ, 30, 60, 200);
  p.scol0(kGrid, 150, 150, 150);
}

inline int modeColour(navigation::Mode m) {
  switch (m) {
    case navigation::Mode::kWaiting:
      return kWaiting;
    case navigation::Mode::kRecovery:
      return kRecovery;
    case navigation::Mode::kScanning:
      return kScanning;
    case navigation::Mode::kHumanGuided:
      return kGuided;
  }
  return kBackground;
}

}  // namespace sonopath::apps
