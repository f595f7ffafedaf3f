#include "option_reader.hpp"

#include <limits>

namespace insd::sim {

double as_number(const toml::node* n) {
  if (n == nullptr) return std::numeric_limits<double>::quiet_NaN();
  if (const auto* f = n->as_floating_point()) return f->get();
  if (const auto* i = n->as_integer()) return static_cast<double>(i->get());
  return std::numeric_limits<double>::quiet_NaN();
}

Eigen::Vector3d OptionReader::vec3(std::string_view key) const {
  Eigen::Vector3d v = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const std::vector<double> x = numbers(key);
  for (std::size_t i = 0; i < 3 && i < x.size(); ++i) v[static_cast<Eigen::Index>(i)] = x[i];
  return v;
}

Eigen::Matrix3d OptionReader::mat3(std::string_view key) const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const std::vector<std::vector<double>> rows = matrix(key);
  for (std::size_t r = 0; r < 3 && r < rows.size(); ++r) {
    for (std::size_t c = 0; c < 3 && c < rows[r].size(); ++c) {
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    }
  }
  return m;
}

}  // namespace insd::sim
