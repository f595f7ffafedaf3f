#include "insd/ins/option_reader.hpp"

#include <cstring>

namespace insd::ins {

const insd::OptionSpec* OptionReader::declared(const char* key) {
  for (std::size_t i = 0; i < specs_.size; ++i) {
    if (std::strcmp(specs_.specs[i].key, key) == 0) return &specs_.specs[i];
  }
  fail(key, "a declared option (not in the option table)");
  return nullptr;
}

bool OptionReader::in_range(const insd::OptionSpec& spec, double v) {
  if (v >= spec.min && v <= spec.max) return true;  // also false for NaN
  fail(spec.key, "a number in [" + std::to_string(spec.min) + ", " + std::to_string(spec.max) + "]");
  return false;
}

void OptionReader::fail(const char* key, const std::string& expected) {
  if (error_.empty()) error_ = std::string("option ") + key + ": expected " + expected;
}

void OptionReader::read(const char* key, double& value) {
  const insd::OptionSpec* spec = declared(key);
  const toml::node* n = table_.get(key);
  if (spec == nullptr || n == nullptr) return;
  const auto v = n->value<double>();  // integers are valid floats
  if (!v) return fail(key, "a number");
  if (in_range(*spec, *v)) value = *v;
}

void OptionReader::read(const char* key, int& value) {
  const insd::OptionSpec* spec = declared(key);
  const toml::node* n = table_.get(key);
  if (spec == nullptr || n == nullptr) return;
  const auto v = n->value_exact<std::int64_t>();
  if (!v) return fail(key, "an integer");
  if (in_range(*spec, static_cast<double>(*v))) value = static_cast<int>(*v);
}

void OptionReader::read(const char* key, std::string& value) {
  const insd::OptionSpec* spec = declared(key);
  const toml::node* n = table_.get(key);
  if (spec == nullptr || n == nullptr) return;
  const auto v = n->value<std::string>();
  if (!v) return fail(key, "a string");
  if (spec->choices != nullptr) {
    // choices is "a|b|c": the value must be one of them, whole.
    const std::string choices = spec->choices;
    const std::string bounded = "|" + choices + "|";
    if (v->empty() || v->find('|') != std::string::npos || bounded.find("|" + *v + "|") == std::string::npos)
      return fail(key, "one of " + choices);
  }
  value = *v;
}

void OptionReader::read(const char* key, bool& value) {
  const toml::node* n = table_.get(key);
  if (declared(key) == nullptr || n == nullptr) return;
  const auto v = n->value_exact<bool>();
  if (!v) return fail(key, "true or false");
  value = *v;
}

void OptionReader::read(const char* key, Eigen::Vector3d& value) {
  const insd::OptionSpec* spec = declared(key);
  const toml::node* n = table_.get(key);
  if (spec == nullptr || n == nullptr) return;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() != 3) return fail(key, "3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const auto e = (*a)[static_cast<std::size_t>(i)].value<double>();
    if (!e) return fail(key, "3 numbers");
    if (!in_range(*spec, *e)) return;
    v(i) = *e;
  }
  value = v;
}

insd::Status OptionReader::status() const {
  return error_.empty() ? insd::Status::ok() : insd::Status::error(error_);
}

}  // namespace insd::ins
