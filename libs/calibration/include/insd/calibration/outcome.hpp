// A result or the reason there is none. Calibration refuses data that cannot determine a model
// (too few points, no rotation, a plane only): the refusal is a sentence for the person holding
// the device, saying what to do differently, never an exception or a silently bad fit.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace insd::calibration {

template <class T>
struct Outcome {
  std::optional<T> value;
  std::string refusal;  // set exactly when value is empty

  static Outcome ok(T v) { return Outcome{std::move(v), {}}; }
  static Outcome refuse(std::string why) { return Outcome{std::nullopt, std::move(why)}; }
  explicit operator bool() const { return value.has_value(); }
  const T& operator*() const { return *value; }
  const T* operator->() const { return &*value; }
};

}  // namespace insd::calibration
