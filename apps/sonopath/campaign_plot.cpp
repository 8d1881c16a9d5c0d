#include "campaign_plot.hpp"

#include <plstream.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "mode_colours.hpp"
#include "plplot_picture.hpp"

namespace sonopath::apps {

namespace {

void plot(const std::string& file, const std::vector<experiment::EpisodeOutcome>& outcomes, double duration_s,
          const std::string& title) {
  if (outcomes.empty()) throw std::invalid_argument("campaign picture: no episodes to draw");
  const auto n = static_cast<double>(outcomes.size());
  auto p = std::make_unique<plstream>();
  p->sdev("pngcairo");
  p->sfnam(file.c_str());
  const int height = std::clamp(200 + 6 * static_cast<int>(outcomes.size()), 500, 2400);
  p->spage(0, 0, 1400, height, 0, 0);
  setColours(*p);
  p->init();
  p->adv(0);
  p->schr(0, 0.8);
  const double top_px = 80, bottom_px = 60;  // room for the two title lines and the time axis
  p->vpor(0.08, 0.97, bottom_px / height, 1.0 - top_px / height);
  p->wind(-0.02 * duration_s, duration_s, n, 0.0);  // episode 0 on top
  for (const auto& o : outcomes) {
    const double y0 = o.index + 0.08, y1 = o.index + 0.92;
    for (const auto& m : o.modes) {
      PLFLT x[4] = {m.start_s, m.end_s + 1e-3, m.end_s + 1e-3, m.start_s}, y[4] = {y0, y0, y1, y1};
      p->col0(modeColour(m.mode));
      p->fill(4, x, y);
    }
    if (o.failures().empty()) continue;
    PLFLT x[4] = {-0.02 * duration_s, 0.0, 0.0, -0.02 * duration_s}, y[4] = {y0, y0, y1, y1};
    p->col0(kX);
    p->fill(4, x, y);
    if (o.estop_at_s) {
      PLFLT sx[1] = {*o.estop_at_s}, sy[1] = {o.index + 0.5};
      p->col0(kBlack);
      p->poin(1, sx, sy, 5);  // ×
    }
  }
  p->col0(kBlack);
  p->box("bcnst", 0, 0, "bcnstv", std::max(1.0, std::ceil(n / 10.0)), 0);  // whole episodes
  p->mtex("b", 3.0, 0.5, 0.5, "time [s]");
  p->mtex("l", 4.0, 0.5, 0.5, "episode");
  p->mtex("t", 2.6, 0.5, 0.5, title.c_str());
  p->mtex("t", 1.0, 0.5, 0.5,
          "green waiting, yellow recovery, red scanning, blue human-guided; red mark: failed, x: stop");
  p.reset();  // closes and writes the file
}

}  // namespace

void drawCampaign(const std::string& path, const std::vector<experiment::EpisodeOutcome>& outcomes,
                  double duration_s, const std::string& title) {
  writePlplotPicture(path, [&](const std::string& f) { plot(f, outcomes, duration_s, title); });
}

}  // namespace sonopath::apps
