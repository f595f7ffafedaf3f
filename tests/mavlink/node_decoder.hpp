// Runs tests/mavlink/decode.js (node-mavlink) on bytes and returns what it decoded.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace insd::mavlink_test {

struct Decoded {
  std::map<std::string, std::string> fields;  // name, seq, sysid, compid, len and every field
  double number(const std::string& key) const;  // NaN for "NaN"; fails the test when absent
  const std::string& text(const std::string& key) const;
};

struct DecodeResult {
  std::vector<Decoded> packets;
  Decoded summary;  // valid, invalid, unknown, crc_errors
  std::vector<Decoded> named(const std::string& name) const;
};

DecodeResult decode_with_node(std::span<const std::uint8_t> bytes);

}  // namespace insd::mavlink_test
