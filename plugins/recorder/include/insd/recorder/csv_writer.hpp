// An output file with its own buffer: rows are appended in memory and written in large blocks,
// so the sink thread makes few system calls; flush() writes everything out.
#pragma once

#include <cstdio>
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
  bool is_open() const { return file_ != nullptr; }
  // The row buffer to append to; call commit() after each row.
  std::string& row() { return buffer_; }
  void commit();
  bool flush();  // false on a write error
  void close();
  std::uint64_t write_errors() const { return write_errors_; }

 private:
  static constexpr std::size_t kFlushBytes = 1 << 20;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  std::uint64_t write_errors_ = 0;
};

}  // namespace insd::recorder
