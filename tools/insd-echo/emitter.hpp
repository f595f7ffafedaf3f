// Writes one message as `ros2 topic echo` YAML or as one line of JSON, from the same calls.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace insd::echo {

class Emitter {
 public:
  explicit Emitter(bool json) : json_(json) {}
  void begin(std::string_view key);  // a nested map
  void end();
  void field(std::string_view key, double v);
  void field(std::string_view key, std::int64_t v);
  void field(std::string_view key, std::uint64_t v);
  void field(std::string_view key, std::string_view v);
  void array(std::string_view key, const double* v, std::size_t n);
  void array(std::string_view key, const std::uint32_t* v, std::size_t n);
  // A list of maps: begin_list, then begin_item/end per element, then end_list.
  void begin_list(std::string_view key);
  void begin_item();
  void end_list();
  // The finished text (YAML ends with "---", like ros2 topic echo; JSON is one line).
  std::string finish();

 private:
  void key(std::string_view k);
  void indent();
  static std::string number(double v, bool json);
  static std::string quoted(std::string_view s);

  bool json_;
  std::string out_;
  std::vector<bool> first_{true};  // JSON: no comma before the first member at each depth
  std::vector<bool> in_list_{false};
  int depth_ = 0;
  bool item_pending_ = false;  // YAML: the next key starts a list item ("- key: ...")
};

}  // namespace insd::echo
