// The one error type of the data-set readers: a message for a person that names the file and,
// where there is one, the line. Plugins catch it at their boundary and return Status::error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace insd::asl {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<file>:<line>: <what>" (line 0 = the file as a whole: "<file>: <what>").
[[noreturn]] void throw_data_error(const std::filesystem::path& file, std::uint64_t line,
                                   std::string_view what);

// What a reader skipped without failing: rows whose timestamp is NaN or not after the previous one.
struct ReadStats {
  std::uint64_t rows = 0;         // rows kept
  std::uint64_t skipped_time = 0; // NaN, unparsable-as-time or non-monotonic timestamps
};

}  // namespace insd::asl
