#include "snapshot_montage.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonopath/perception_io/output_file.hpp"

namespace sonopath::apps {

void drawSnapshots(const std::string& path, const std::vector<experiment::Snapshot>& snapshots) {
  if (snapshots.empty()) return;
  const int columns = snapshots.size() > 4 ? 3 : static_cast<int>(snapshots.size());
  const int rows = (static_cast<int>(snapshots.size()) + columns - 1) / columns;
  const cv::Size tile = snapshots.front().image.size();
  cv::Mat out(rows * tile.height, columns * tile.width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < snapshots.size(); ++i) {
    const auto& s = snapshots[i];
    const cv::Rect where(static_cast<int>(i % columns) * tile.width,
                         static_cast<int>(i / columns) * tile.height, tile.width, tile.height);
    s.image.copyTo(out(where));
    char label[96];
    std::snprintf(label, sizeof label, "(%c) %.1f s, %s", static_cast<char>('a' + i), s.t_s,
                  navigation::modeName(s.mode));
    const cv::Point at(where.x + 12, where.y + 30);
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 4, cv::LINE_AA);
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(20, 20, 20), 2, cv::LINE_AA);
    cv::rectangle(out, where, cv::Scalar(90, 90, 90), 1);
  }
  perception::writeOutputFile(path, "picture", [&](const std::string& p) { return cv::imwrite(p, out); });
}

}  // namespace sonopath::apps
