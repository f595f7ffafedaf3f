// The ASL/EuRoC streams of a data-set folder as insd records: imu0/, mag0/ and the ground truth
// state_groundtruth_estimate0/ (see docs/design.md "Data sets on disk").
//
// Values are returned exactly as the files hold them, in the data set's own frames: the caller
// converts (dataset_info.hpp says which frames they are). NaN truth is kept, because BROAD marks
// the samples where the cameras lost the marker that way and the metric must skip them.
#pragma once

#include <filesystem>
#include <vector>

#include "insd/asl/csv_table.hpp"
#include "insd/asl/data_error.hpp"
#include "insd/records.hpp"

namespace insd::asl {

// <folder>/imu0/data.csv: w_RS_S_{x,y,z} [rad/s], a_RS_S_{x,y,z} [m/s^2]. counter = row index.
std::vector<ImuSample> read_imu(const std::filesystem::path& folder, ReadStats* stats = nullptr, ReadLimit limit = {});

// <folder>/mag0/data.csv: m_{x,y,z} [uT].
std::vector<MagSample> read_mag(const std::filesystem::path& folder, ReadStats* stats = nullptr, ReadLimit limit = {});

// One row of state_groundtruth_estimate0/data.csv, in the data set's world frame.
struct TruthRow {
  std::int64_t t_ns = 0;
  Vec3 p_m = kNaN3;        // p_RS_R: position in the world frame (NaN when absent)
  Quat q = {kNaN, kNaN, kNaN, kNaN};  // q_RS: body -> world, w x y z (NaN when lost)
  Vec3 v_m_s = kNaN3;      // v_RS_R (NaN when absent)
  bool moving = true;      // BROAD's moving column; true where the file has none
};

struct TruthTable {
  std::vector<TruthRow> rows;
  bool has_position = false;
  bool has_velocity = false;
  bool has_moving = false;
};

std::filesystem::path truth_file(const std::filesystem::path& folder);
TruthTable read_truth(const std::filesystem::path& folder, ReadStats* stats = nullptr, ReadLimit limit = {});

}  // namespace insd::asl
