#include "emitter.hpp"

#include <charconv>
#include <cmath>

namespace insd::echo {

std::string Emitter::number(double v, bool json) {
  if (std::isnan(v)) return json ? "null" : ".nan";
  if (std::isinf(v)) return json ? "null" : (v > 0 ? ".inf" : "-.inf");
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  std::string s(buf, r.ptr);
  if (!json && s.find_first_of(".en") == std::string::npos) s += ".0";  // YAML: keep it a float
  return s;
}

std::string Emitter::quoted(std::string_view s) {
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      static const char* hex = "0123456789abcdef";
      q += "\\u00";
      q += hex[(c >> 4) & 0xf];
      q += hex[c & 0xf];
    } else {
      q += c;
    }
  }
  return q + "\"";
}

void Emitter::indent() { out_.append(static_cast<std::size_t>(depth_) * 2, ' '); }

void Emitter::key(std::string_view k) {
  if (json_) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    if (!in_list_.back()) out_ += quoted(k) + ":";
    return;
  }
  if (item_pending_) {
    out_.append(static_cast<std::size_t>(depth_ - 1) * 2, ' ');
    out_ += "- ";
    item_pending_ = false;
  } else {
    indent();
  }
  out_ += k;
  out_ += ':';
}

void Emitter::begin(std::string_view k) {
  key(k);
  if (json_) {
    out_ += '{';
  } else {
    out_ += '\n';
  }
  first_.push_back(true);
  in_list_.push_back(false);
  ++depth_;
}

void Emitter::end() {
  if (json_) out_ += '}';
  first_.pop_back();
  in_list_.pop_back();
  --depth_;
}

void Emitter::field(std::string_view k, double v) {
  key(k);
  out_ += json_ ? "" : " ";
  out_ += number(v, json_);
  if (!json_) out_ += '\n';
}

void Emitter::field(std::string_view k, std::int64_t v) {
  key(k);
  out_ += json_ ? "" : " ";
  out_ += std::to_string(v);
  if (!json_) out_ += '\n';
}

void Emitter::field(std::string_view k, std::uint64_t v) {
  key(k);
  out_ += json_ ? "" : " ";
  out_ += std::to_string(v);
  if (!json_) out_ += '\n';
}

void Emitter::field(std::string_view k, std::string_view v) {
  key(k);
  out_ += json_ ? "" : " ";
  out_ += json_ ? quoted(v) : "'" + std::string(v) + "'";
  if (!json_) out_ += '\n';
}

void Emitter::array(std::string_view k, const double* v, std::size_t n) {
  key(k);
  out_ += json_ ? "[" : " [";
  for (std::size_t i = 0; i < n; ++i) out_ += (i ? ", " : "") + number(v[i], json_);
  out_ += json_ ? "]" : "]\n";
}

void Emitter::array(std::string_view k, const std::uint32_t* v, std::size_t n) {
  key(k);
  out_ += json_ ? "[" : " [";
  for (std::size_t i = 0; i < n; ++i) out_ += (i ? ", " : "") + std::to_string(v[i]);
  out_ += json_ ? "]" : "]\n";
}

void Emitter::begin_list(std::string_view k) {
  key(k);
  out_ += json_ ? "[" : "\n";
  first_.push_back(true);
  in_list_.push_back(true);
}

void Emitter::begin_item() {
  if (json_) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    out_ += '{';
  } else {
    item_pending_ = true;
  }
  first_.push_back(true);
  in_list_.push_back(false);
  ++depth_;
}

void Emitter::end_list() {
  if (json_) out_ += ']';
  first_.pop_back();
  in_list_.pop_back();
}

std::string Emitter::finish() {
  std::string s = std::move(out_);
  out_.clear();
  if (json_) return "{" + s + "}";
  return s + "---\n";
}

}  // namespace insd::echo
