// libFuzzer entry for dataset.toml (what a data-set folder says about itself) and the UTC time
// parser it uses. Malformed values must come out as DataError naming the file and key; what is
// accepted must be within what the rest of insd relies on.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "insd/asl/dataset_info.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const insd::asl::DatasetInfo info = insd::asl::parse_dataset_info(text, "fuzz/dataset.toml");
    if (!info.present) std::abort();
    (void)insd::asl::site_info_of(info);
    if (!info.metric.empty() && info.metric != "broad" && info.metric != "navigation") std::abort();
  } catch (const insd::asl::DataError&) {
  }
  // The time parser on its own, since the TOML layer rarely lets arbitrary strings through.
  try {
    (void)insd::asl::parse_utc_iso8601(text, "fuzz/dataset.toml");
  } catch (const insd::asl::DataError&) {
  }
  return 0;
}
