#pragma once
// A one-line progress bar on stderr, shown only when stderr is a terminal.

#include <string>

namespace sonopath::apps {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  void update(int done, int total);

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
};

}  // namespace sonopath::apps
