#include "sonopath/core/streamed_file.hpp"

#include <utility>

#include "sonopath/core/error.hpp"

namespace sonopath::core {

StreamedFile::StreamedFile(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "w")) {
  if (!f_) throw InputError(path + ": cannot write");
}

StreamedFile::~StreamedFile() {
  if (f_) std::fclose(f_);
}

void StreamedFile::close() {
  if (!f_) return;
  FILE* raw = std::exchange(f_, nullptr);
  const bool failed = std::ferror(raw) != 0;
  if (std::fclose(raw) != 0 || failed) throw InputError(path_ + ": cannot write (a write failed)");
}

void StreamedFile::checkWrites() const {
  if (f_ && std::ferror(f_)) throw InputError(path_ + ": cannot write (a write failed)");
}

}  // namespace sonopath::core
