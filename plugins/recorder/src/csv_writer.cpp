#include "insd/recorder/csv_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace insd::recorder {

bool BufferedFile::open(const std::filesystem::path& path) {
  close();
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  buffer_.clear();
  buffer_.reserve(kFlushBytes + 4096);
  rows_buffered_ = 0;
  bytes_on_disk_ = 0;
  error_ = 0;
  reported_ = false;
  return fd_ >= 0;
}

void BufferedFile::commit() {
  if (failed() || fd_ < 0) {
    buffer_.clear();
    ++dropped_rows_;
    return;
  }
  ++rows_buffered_;
  if (buffer_.size() >= kFlushBytes) flush();
}

void BufferedFile::fail(int error, std::size_t written) {
  // Keep the complete rows of this block that reached the file, cut off the partial one.
  const std::size_t last_newline = written == 0 ? std::string::npos : buffer_.rfind('\n', written - 1);
  const std::size_t kept = last_newline == std::string::npos ? 0 : last_newline + 1;
  std::size_t rows_kept = 0;
  for (std::size_t i = 0; i < kept; ++i) rows_kept += buffer_[i] == '\n' ? 1 : 0;
  bytes_on_disk_ += kept;
  if (::ftruncate(fd_, static_cast<off_t>(bytes_on_disk_)) == 0)
    ::lseek(fd_, static_cast<off_t>(bytes_on_disk_), SEEK_SET);
  // A row is a line except the NMEA log's (two sentences): count lines, bounded by the rows.
  rows_buffered_ -= std::min(rows_buffered_, rows_kept);
  error_ = error;
  ++write_errors_;
  dropped_rows_ += rows_buffered_;
  rows_buffered_ = 0;
  buffer_.clear();
}

bool BufferedFile::flush() {
  if (fd_ < 0 || failed()) return false;
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      fail(n == 0 ? ENOSPC : errno, done);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  bytes_on_disk_ += buffer_.size();
  buffer_.clear();
  rows_buffered_ = 0;
  return true;
}

void BufferedFile::close() {
  if (fd_ < 0) return;
  flush();
  if (::close(fd_) != 0 && !failed()) {
    error_ = errno;  // e.g. a network file system reporting the lost write only now
    ++write_errors_;
  }
  fd_ = -1;
}

}  // namespace insd::recorder
