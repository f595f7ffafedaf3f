// Test/tool helper: replays a nav data set (ASL folder) straight into an insd::Estimator in
// timestamp order (IMU, magnetometer, NMEA through the real FixAssembler), optionally with GNSS
// outages, records its output, and scores it against the truth.
#pragma once

#include <filesystem>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "insd/asl/asl_streams.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/asl/nmea_log.hpp"
#include "insd/eval/evaluate.hpp"
#include "insd/plugin.hpp"

namespace insd::ins::testing {

struct DriveData {
  asl::DatasetInfo info;
  std::vector<ImuSample> imu;
  std::vector<MagSample> mag;
  std::vector<asl::NmeaLine> nmea;
  std::vector<BaroSample> baro;  // baro0/data.csv, when the data set has one
  std::vector<eval::TruthSample> truth;
};

DriveData load_drive(const std::filesystem::path& folder);

struct Outage {
  double start_s = 0.0;  // GNSS sentences received in [start, end) are withheld
  double end_s = 0.0;
};

struct DriveRun {
  std::vector<eval::EstimateSample> track;  // one per IMU sample once the position is valid
  std::vector<NavState> nav;                // same samples, the whole NavState
};

// Runs the estimator (already configured) over the drive.
DriveRun run_drive(Estimator& estimator, const DriveData& data, const std::vector<Outage>& outages);

// A what-if, for comparing with filters that were given more than the drive's NMEA carries: every
// fix also gets a vertical velocity, the truth's at the fix's epoch plus white noise of
// `sigma_m_s` (fixed random seed), as a receiver sending PUBX,00 would give it.
DriveRun run_drive_with_vertical_velocity(Estimator& estimator, const DriveData& data,
                                          const std::vector<Outage>& outages, double sigma_m_s);

// The biases a run ended with: what the state file carries into the next run (a warm start).
struct LearntBiases {
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();
};
LearntBiases final_biases(const DriveRun& run);  // zero when the run has no output

struct OutageError {
  double horizontal_m = 0.0;  // at the end of the outage, before the first fix after it
};

// Scores a run with insd_eval; outage errors from the last estimate before each outage ends.
eval::Evaluation score(const DriveData& data, const DriveRun& run);
std::vector<OutageError> outage_errors(const DriveData& data, const DriveRun& run,
                                       const std::vector<Outage>& outages);

// Heading RMSE (deg) over samples where the truth speed exceeds min_speed_m_s.
double heading_rmse_moving_deg(const DriveData& data, const DriveRun& run, double min_speed_m_s);

// Path of a data set under INSD_DATA_DIR (or /work/shared/data when unset).
std::filesystem::path data_dir();

}  // namespace insd::ins::testing
