#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace sonopath::apps {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fputc('\n', stderr);
}

void ProgressBar::update(int done, int total) {
  if (!enabled_ || total <= 0) return;
  constexpr int kWidth = 40;
  const int fill = done * kWidth / total;
  std::fprintf(stderr, "\r%s [%.*s%*s] %d/%d", label_.c_str(), fill,
               "########################################", kWidth - fill, "", done, total);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace sonopath::apps
