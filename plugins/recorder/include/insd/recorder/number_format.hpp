// Number formatting for recordings: the shortest text that reads back to the same double
// (std::to_chars), so a replayed recording feeds an estimator bit-identical inputs.
#pragma once

#include <cstdint>
#include <string>

namespace insd::recorder {

// Appends `v` in shortest round-trip form; NaN as "nan" (or nothing when empty_nan).
void append_double(std::string& out, double v, bool empty_nan = false);
void append_float(std::string& out, float v, bool empty_nan = false);
void append_int(std::string& out, std::int64_t v);
void append_fixed(std::string& out, double v, int decimals);  // "%.Nf"
void append_hex(std::string& out, std::uint32_t v);           // "0x..."

}  // namespace insd::recorder
