#include "timeline_plot.hpp"

#include <plstream.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <stdexcept>

#include "mode_colours.hpp"
#include "plplot_picture.hpp"
#include "sonopath/experiment/closed_loop_report.hpp"
#include "sonopath/system/run_figures.hpp"

namespace sonopath::apps {

namespace {

struct Series {
  std::string label;
  std::function<double(const system::CycleLog&)> value;
  int colour;
};

void plot(const std::string& file, const std::vector<system::CycleLog>& cycles, double k_g,
          const std::string& title) {
  if (cycles.empty()) throw std::invalid_argument("timeline: no cycles to draw");
  // Every 10th cycle (100 Hz) is plenty for the eye.
  std::vector<const system::CycleLog*> rows;
  for (std::size_t i = 0; i < cycles.size(); i += 10) rows.push_back(&cycles[i]);
  std::vector<PLFLT> t;
  for (const auto* r : rows) t.push_back(r->t_s);
  const double t0 = cycles.front().t_s, t1 = cycles.back().t_s;
  const auto intervals = system::modeIntervals(cycles);

  struct Panel {
    std::string ylabel;
    std::vector<Series> series;
    double ymin, ymax;  // ymax < ymin: automatic
  };
  const std::vector<Panel> panels = {
      {"a#dh#u", {{"", [](const system::CycleLog& c) { return c.a_h; }, kBlack}}, -0.05, 1.05},
      {"a#dp#u", {{"", [](const system::CycleLog& c) { return c.a_p; }, kBlack}}, -0.05, 1.05},
      {"a#df#u", {{"", [](const system::CycleLog& c) { return c.a_f; }, kBlack}}, -0.05, 1.05},
      {"k#dd1#u [N/m]",
       {{"", [](const system::CycleLog& c) { return c.stiffness[0]; }, kBlack}},
       -0.05 * k_g,
       1.05 * k_g},
      {"||x#u~#d|| [m]",
       {{"", [](const system::CycleLog& c) { return c.error.head<3>().norm(); }, kBlack}},
       1.0,
       0.0},
      {"x#dd#u [m]",
       {{"x", [](const system::CycleLog& c) { return c.x_d.x(); }, kX},
        {"y", [](const system::CycleLog& c) { return c.x_d.y(); }, kY},
        {"z", [](const system::CycleLog& c) { return c.x_d.z(); }, kZ}},
       1.0,
       0.0},
      {"#u#fiE#fn#df#dz#u [N]", {{"", [](const system::CycleLog& c) { return c.fz_N; }, kBlack}}, 1.0, 0.0},
      {"tank [J]", {{"", [](const system::CycleLog& c) { return c.tank_J; }, kBlack}}, 1.0, 0.0},
  };

  auto p = std::make_unique<plstream>();
  p->sdev("pngcairo");
  p->sfnam(file.c_str());
  p->spage(0, 0, 1400, 2100, 0, 0);
  setColours(*p);
  p->init();
  p->adv(0);
  p->schr(0, 0.75);
  const double top = 0.95, bottom = 0.05, gap = 0.012;
  const double h = (top - bottom - gap * (panels.size() - 1)) / static_cast<double>(panels.size());
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const auto& panel = panels[k];
    double ymin = panel.ymin, ymax = panel.ymax;
    if (ymax < ymin) {
      ymin = 1e300, ymax = -1e300;
      for (const auto& s : panel.series)
        for (const auto* r : rows) {
          const double v = s.value(*r);
          ymin = std::min(ymin, v), ymax = std::max(ymax, v);
        }
      const double pad = std::max(1e-3, 0.08 * (ymax - ymin));
      ymin -= pad, ymax += pad;
    }
    const double y1 = top - static_cast<double>(k) * (h + gap);
    p->vpor(0.15, 0.95, y1 - h, y1);
    p->wind(t0, t1, ymin, ymax);
    for (const auto& m : intervals) {  // the mode as the background
      PLFLT x[4] = {m.start_s, m.end_s + 1e-3, m.end_s + 1e-3, m.start_s}, y[4] = {ymin, ymin, ymax, ymax};
      p->col0(modeColour(m.mode));
      p->fill(4, x, y);
    }
    p->col0(kGrid);
    p->box("g", 0, 0, "g", 0, 0);
    p->col0(kBlack);
    // Fixed-point y labels: PLplot's "(x10⁻³)" scale note would sit on the axis title.
    p->box(k + 1 == panels.size() ? "bcnst" : "bcst", 0, 0, "bcnstvf", 0, 0);
    for (const auto& s : panel.series) {
      std::vector<PLFLT> y;
      for (const auto* r : rows) y.push_back(s.value(*r));
      p->col0(s.colour);
      p->width(1.5);
      p->line(static_cast<PLINT>(t.size()), t.data(), y.data());
      if (!s.label.empty()) p->mtex("rv", 0.5, 0.15 + 0.3 * (&s - panel.series.data()), 0.0, s.label.c_str());
    }
    p->col0(kBlack);
    p->mtex("l", 6.0, 0.5, 0.5, panel.ylabel.c_str());
    if (k == 0) {  // two lines: one is wider than the panel
      p->mtex("t", 2.2, 0.5, 0.5, title.c_str());
      p->mtex("t", 0.8, 0.5, 0.5, "green waiting, yellow recovery, red scanning, blue human-guided");
    }
  }
  p->mtex("b", 3.0, 0.5, 0.5, "time [s]");
  p.reset();  // closes and writes the file
}

}  // namespace

void drawTimeline(const std::string& path, const std::vector<system::CycleLog>& cycles, double k_g,
                  const std::string& title) {
  writePlplotPicture(path, [&](const std::string& f) { plot(f, cycles, k_g, title); });
}

}  // namespace sonopath::apps
