// libFuzzer entry for the ASL/EuRoC CSV reader (imu0/, mag0/, state_groundtruth_estimate0/ and
// the recorder's nav0/ files). Each input is read twice: for the IMU's six required columns,
// and for the truth table's (some optional) with a read limit. Bad files
// must come out as DataError naming the line, never as a crash or a sanitizer report; what is
// read must be time-ordered and complete.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <sstream>
#include <string>
#include <string_view>

#include "insd/asl/csv_table.hpp"

namespace {

using insd::asl::ColumnRequest;

constexpr std::array<ColumnRequest, 6> kImuColumns{{{"w_RS_S_x"}, {"w_RS_S_y"}, {"w_RS_S_z"},
                                                    {"a_RS_S_x"}, {"a_RS_S_y"}, {"a_RS_S_z"}}};
constexpr std::array<ColumnRequest, 6> kTruthColumns{{{"p_RS_R_x", false},
                                                      {"q_RS_w"},
                                                      {"q_RS_x"},
                                                      {"q_RS_y"},
                                                      {"q_RS_z"},
                                                      {"moving", false}}};

void read(std::string_view file, std::span<const ColumnRequest> columns, insd::asl::ReadLimit limit) {
  std::istringstream in{std::string(file)};
  try {
    const insd::asl::CsvTable t = insd::asl::read_csv(in, "fuzz/imu0/data.csv", columns, limit);
    if (t.columns() != columns.size() || t.stats().rows != t.rows()) std::abort();
    for (std::size_t r = 1; r < t.rows(); ++r) {
      if (t.t_ns(r) <= t.t_ns(r - 1)) std::abort();  // strictly increasing, glitches skipped
    }
    for (std::size_t r = 0; r < t.rows(); ++r) {
      for (std::size_t c = 0; c < t.columns(); ++c) (void)t.at(r, c);
    }
  } catch (const insd::asl::DataError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view file(reinterpret_cast<const char*>(data), size);
  read(file, kImuColumns, {});
  // The truth columns with a replay's stop_s, its form chosen by the last byte (the file's final
  // newline in real data: from the first row, 1 s).
  const std::uint8_t knobs = size > 0 ? data[size - 1] : 0;
  insd::asl::ReadLimit limit;
  limit.from_first = (knobs & 2) != 0;
  limit.until_ns = (knobs & 4) ? std::int64_t{1} << 62 : std::int64_t{1'000'000'000};
  read(file, kTruthColumns, limit);
  return 0;
}
