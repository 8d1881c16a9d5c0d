#pragma once
// The PLplot colours of the closed-loop pictures (timeline.png, campaign.png): the modes as backgrounds
// (green waiting, yellow recovery, red scanning, blue human-guided) and the line colours.

#include <plstream.h>

#include "sonopath/navigation/mode.hpp"

namespace sonopath::apps {

// Colour map 0 indices.
enum Colour { kBackground, kBlack, kWaiting, kRecovery, kScanning, kGuided, kX, kY, kZ, kGrid };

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
    case navigation::Mode::Waiting:
      return kWaiting;
    case navigation::Mode::Recovery:
      return kRecovery;
    case navigation::Mode::Scanning:
      return kScanning;
    case navigation::Mode::HumanGuided:
      return kGuided;
  }
  return kBackground;
}

}  // namespace sonopath::apps
