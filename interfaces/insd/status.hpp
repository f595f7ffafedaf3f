// The outcome of a step that can fail (a plugin's lifecycle step, a library's loader): ok, or an
// error with a message meant for a person. Its own header so that libraries can return one
// without including the plugin contract (plugin.hpp).
#pragma once

#include <string>
#include <utility>

namespace insd {

class Status {
 public:
  static Status ok() { return Status{}; }
  static Status error(std::string message) { return Status{std::move(message)}; }
  bool is_ok() const { return !failed_; }
  explicit operator bool() const { return is_ok(); }
  const std::string& message() const { return message_; }

 private:
  Status() = default;
  explicit Status(std::string m) : failed_(true), message_(std::move(m)) {}
  bool failed_ = false;
  std::string message_;
};

}  // namespace insd
