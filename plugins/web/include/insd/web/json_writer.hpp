// A small append-only JSON writer for the web sink's messages: numbers in shortest round-trip
// form (std::to_chars, as the recorder writes them, so a client reads the recorded value back
// bit for bit), NaN/Inf as null (JSON has neither), strings escaped.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace insd::web {

class JsonWriter {
 public:
  explicit JsonWriter(std::string& out) : out_(out) {}

  JsonWriter& begin_object() { value_prefix(); out_ += '{'; first_ = true; return *this; }
  JsonWriter& end_object() { out_ += '}'; first_ = false; return *this; }
  JsonWriter& begin_array() { value_prefix(); out_ += '['; first_ = true; return *this; }
  JsonWriter& end_array() { out_ += ']'; first_ = false; return *this; }
  // The key of the next value in an object.
  JsonWriter& key(std::string_view k);
  JsonWriter& number(double v);
  JsonWriter& integer(std::int64_t v);
  JsonWriter& uinteger(std::uint64_t v);
  JsonWriter& boolean(bool v) { value_prefix(); out_ += v ? "true" : "false"; return *this; }
  JsonWriter& string(std::string_view s);
  // A fixed-size char field of a record (may lack its terminating NUL).
  JsonWriter& string_field(const char* s, std::size_t max_len);
  // Pre-formatted JSON (a schema held as text, or a sub-document).
  JsonWriter& raw(std::string_view json) { value_prefix(); out_ += json; return *this; }

  // Shorthands for "key": value.
  JsonWriter& field(std::string_view k, double v) { return key(k).number(v); }
  JsonWriter& field_int(std::string_view k, std::int64_t v) { return key(k).integer(v); }
  JsonWriter& field_uint(std::string_view k, std::uint64_t v) { return key(k).uinteger(v); }
  JsonWriter& field_str(std::string_view k, std::string_view v) { return key(k).string(v); }
  // {"x":..,"y":..,"z":..} (or other names) from three values.
  JsonWriter& vec3(std::string_view k, const double* v, const char* names = "xyz");

 private:
  void value_prefix() {
    if (after_key_) { after_key_ = false; return; }
    if (!first_) out_ += ',';
    first_ = false;
  }
  std::string& out_;
  bool first_ = true;
  bool after_key_ = false;
};

// Appends s as a JSON string literal (quotes included) to out.
void append_json_string(std::string& out, std::string_view s);

}  // namespace insd::web
