#pragma once
// A run's two CSV files, written the same by `simulate` and `live` (docs/simulation.md lists the columns).

#include <string>
#include <vector>

#include "sonopath/core/streamed_file.hpp"
#include "sonopath/system/cycle_log.hpp"
#include "sonopath/system/frame_log.hpp"

namespace sonopath::system {

// log.csv, a cycle at a time: the header on opening, a row per write().
class CycleCsvWriter {
 public:
  explicit CycleCsvWriter(const std::string& path);
  void write(const CycleLog& c);
  void checkWrites() const { file_.checkWrites(); }
  void close() { file_.close(); }

 private:
  core::StreamedFile file_;
};

// frames.csv, a frame at a time: capture time, valid, perception time, surface error, reason.
class FrameCsvWriter {
 public:
  explicit FrameCsvWriter(const std::string& path);
  void write(const FrameLog& f);
  void checkWrites() const { file_.checkWrites(); }
  void close() { file_.close(); }

 private:
  core::StreamedFile file_;
};

// The whole files at once.
void writeCycleCsv(const std::string& path, const std::vector<CycleLog>& cycles);
void writeFrameCsv(const std::string& path, const std::vector<FrameLog>& frames);

}  // namespace sonopath::system
