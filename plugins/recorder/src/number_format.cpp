#include "insd/recorder/number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace insd::recorder {

namespace {
template <typename T>
void append_shortest(std::string& out, T v, bool empty_nan) {
  if (std::isnan(v)) {
    if (!empty_nan) out += "nan";
    return;
  }
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec == std::errc{}) out.append(buf, end);
}
}  // namespace

void append_double(std::string& out, double v, bool empty_nan) { append_shortest(out, v, empty_nan); }
void append_float(std::string& out, float v, bool empty_nan) { append_shortest(out, v, empty_nan); }

void append_int(std::string& out, std::int64_t v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec == std::errc{}) out.append(buf, end);
}

void append_fixed(std::string& out, double v, int decimals) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (ec == std::errc{}) out.append(buf, end);
}

void append_hex(std::string& out, std::uint32_t v) {
  char buf[16];
  const int n = std::snprintf(buf, sizeof buf, "0x%x", v);
  if (n > 0) out.append(buf, static_cast<std::size_t>(n));
}

}  // namespace insd::recorder
