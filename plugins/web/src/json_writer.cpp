#include "insd/web/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace insd::web {

void append_json_string(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

JsonWriter& JsonWriter::key(std::string_view k) {
  value_prefix();
  append_json_string(out_, k);
  out_ += ':';
  after_key_ = true;
  return *this;
}

namespace {
// Shortest round-trip text of any arithmetic value (std::to_chars).
template <typename T>
void append_chars(std::string& out, T v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}
}  // namespace

JsonWriter& JsonWriter::number(double v) {
  value_prefix();
  if (std::isfinite(v)) {
    append_chars(out_, v);
  } else {
    out_ += "null";
  }
  return *this;
}

JsonWriter& JsonWriter::integer(std::int64_t v) {
  value_prefix();
  append_chars(out_, v);
  return *this;
}

JsonWriter& JsonWriter::uinteger(std::uint64_t v) {
  value_prefix();
  append_chars(out_, v);
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view s) {
  value_prefix();
  append_json_string(out_, s);
  return *this;
}

JsonWriter& JsonWriter::string_field(const char* s, std::size_t max_len) {
  std::size_t n = 0;
  while (n < max_len && s[n] != '\0') ++n;
  return string(std::string_view(s, n));
}

JsonWriter& JsonWriter::vec3(std::string_view k, const double* v, const char* names) {
  key(k).begin_object();
  for (int i = 0; i < 3; ++i) field(std::string_view(names + i, 1), v[i]);
  return end_object();
}

}  // namespace insd::web
