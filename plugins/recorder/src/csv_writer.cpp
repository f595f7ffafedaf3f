#include "insd/recorder/csv_writer.hpp"

namespace insd::recorder {

bool BufferedFile::open(const std::filesystem::path& path) {
  close();
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  file_ = std::fopen(path.c_str(), "w");
  buffer_.reserve(kFlushBytes + 4096);
  return file_ != nullptr;
}

void BufferedFile::commit() {
  if (buffer_.size() >= kFlushBytes) flush();
}

bool BufferedFile::flush() {
  if (file_ == nullptr) return false;
  bool ok = true;
  if (!buffer_.empty()) {
    ok = std::fwrite(buffer_.data(), 1, buffer_.size(), file_) == buffer_.size();
    buffer_.clear();
  }
  ok = std::fflush(file_) == 0 && ok;
  if (!ok) ++write_errors_;
  return ok;
}

void BufferedFile::close() {
  if (file_ == nullptr) return;
  flush();
  std::fclose(file_);
  file_ = nullptr;
}

}  // namespace insd::recorder
