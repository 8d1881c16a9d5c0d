#pragma once
// An output file written a piece at a time (a log streamed while a run goes on). Throws InputError naming
// the path when it cannot be opened, and from close() or checkWrites() once a write failed — a full disk
// shows only when the buffer is flushed, so the close is checked too.

#include <cstdio>
#include <string>

namespace sonopath::core {

class StreamedFile {
 public:
  explicit StreamedFile(const std::string& path);
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;
  ~StreamedFile();  // closes without a check: call close() to know
  FILE* get() const { return f_; }
  void checkWrites() const;
  void close();

 private:
  std::string path_;
  FILE* f_;
};

}  // namespace sonopath::core
