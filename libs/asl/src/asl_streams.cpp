#include "insd/asl/asl_streams.hpp"

#include <array>

#include "insd/asl/csv_table.hpp"

namespace insd::asl {

namespace {
void merge(ReadStats* out, const ReadStats& in) {
  if (out != nullptr) *out = in;
}
}  // namespace

std::vector<ImuSample> read_imu(const std::filesystem::path& folder, ReadStats* stats, ReadLimit limit) {
  static constexpr std::array<ColumnRequest, 6> kColumns{{{"w_RS_S_x"}, {"w_RS_S_y"}, {"w_RS_S_z"},
                                                          {"a_RS_S_x"}, {"a_RS_S_y"}, {"a_RS_S_z"}}};
  const CsvTable t = read_csv(folder / "imu0" / "data.csv", kColumns, limit);
  std::vector<ImuSample> out(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    ImuSample& s = out[i];
    s.t_ns = t.t_ns(i);
    s.gyro_rad_s = {t.at(i, 0), t.at(i, 1), t.at(i, 2)};
    s.accel_m_s2 = {t.at(i, 3), t.at(i, 4), t.at(i, 5)};
    s.counter = static_cast<std::uint32_t>(i);
  }
  merge(stats, t.stats());
  return out;
}

std::vector<MagSample> read_mag(const std::filesystem::path& folder, ReadStats* stats, ReadLimit limit) {
  static constexpr std::array<ColumnRequest, 3> kColumns{{{"m_x"}, {"m_y"}, {"m_z"}}};
  const CsvTable t = read_csv(folder / "mag0" / "data.csv", kColumns, limit);
  std::vector<MagSample> out(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    out[i].t_ns = t.t_ns(i);
    out[i].mag_uT = {t.at(i, 0), t.at(i, 1), t.at(i, 2)};
    out[i].counter = static_cast<std::uint32_t>(i);
  }
  merge(stats, t.stats());
  return out;
}

std::filesystem::path truth_file(const std::filesystem::path& folder) {
  return folder / "state_groundtruth_estimate0" / "data.csv";
}

TruthTable read_truth(const std::filesystem::path& folder, ReadStats* stats, ReadLimit limit) {
  static constexpr std::array<ColumnRequest, 11> kColumns{{{"p_RS_R_x", false},
                                                           {"p_RS_R_y", false},
                                                           {"p_RS_R_z", false},
                                                           {"q_RS_w"},
                                                           {"q_RS_x"},
                                                           {"q_RS_y"},
                                                           {"q_RS_z"},
                                                           {"v_RS_R_x", false},
                                                           {"v_RS_R_y", false},
                                                           {"v_RS_R_z", false},
                                                           {"moving", false}}};
  const CsvTable t = read_csv(truth_file(folder), kColumns, limit);
  TruthTable out;
  out.has_position = t.has(0) && t.has(1) && t.has(2);
  out.has_velocity = t.has(7) && t.has(8) && t.has(9);
  out.has_moving = t.has(10);
  out.rows.resize(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    TruthRow& r = out.rows[i];
    r.t_ns = t.t_ns(i);
    r.p_m = {t.at(i, 0), t.at(i, 1), t.at(i, 2)};
    r.q = {t.at(i, 3), t.at(i, 4), t.at(i, 5), t.at(i, 6)};
    r.v_m_s = {t.at(i, 7), t.at(i, 8), t.at(i, 9)};
    r.moving = !out.has_moving || t.at(i, 10) > 0.5;
  }
  merge(stats, t.stats());
  return out;
}

}  // namespace insd::asl
