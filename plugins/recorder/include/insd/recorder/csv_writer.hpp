// An output file with its own buffer: whole rows are appended in memory and written in large
// blocks, so the sink thread makes few system calls; flush() writes everything out.
//
// A write error (full disk, EIO, the file size limit) never leaves a partial row behind: the file
// is cut back to the end of the last complete row that reached it, so it stays a valid CSV up
// to that row. The error is kept (for one report, naming the file) and every later
// row is dropped and counted; the sink goes on, and its other files are not affected.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace insd::recorder {

class BufferedFile {
 public:
  BufferedFile() = default;
  ~BufferedFile() { close(); }
  BufferedFile(const BufferedFile&) = delete;
  BufferedFile& operator=(const BufferedFile&) = delete;

  // Creates the parent folder; false (with errno set) when the file cannot be opened.
  bool open(const std::filesystem::path& path);
  bool is_open() const { return fd_ >= 0; }
  // The row buffer to append one row (or a few lines that belong together) to; then commit().
  std::string& row() { return buffer_; }
  void commit();
  bool flush();  // false on a write error, now or before
  void close();

  const std::filesystem::path& path() const { return path_; }
  bool failed() const { return error_ != 0; }
  int error() const { return error_; }  // errno of the write that failed (0: none)
  std::uint64_t write_errors() const { return write_errors_; }
  std::uint64_t dropped_rows() const { return dropped_rows_; }
  // Whether the failure has been reported yet (the sink reports it once).
  bool failure_reported() const { return reported_; }
  void mark_failure_reported() { reported_ = true; }

 private:
  static constexpr std::size_t kFlushBytes = 1 << 20;
  void fail(int error, std::size_t written);

  int fd_ = -1;
  std::filesystem::path path_;
  std::string buffer_;
  std::size_t rows_buffered_ = 0;
  std::uint64_t bytes_on_disk_ = 0;  // all of it complete rows
  int error_ = 0;
  bool reported_ = false;
  std::uint64_t write_errors_ = 0;
  std::uint64_t dropped_rows_ = 0;
};

}  // namespace insd::recorder
