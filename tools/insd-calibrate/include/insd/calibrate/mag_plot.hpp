// The seed's Fig. 4, done properly: raw and calibrated magnetometer points in the XY, XZ and YZ
// projections with the fitted ellipse (the ellipsoid's outline in each projection) over the raw
// points and the target circle over the calibrated ones. Rendered by gnuplot (pngcairo).
#pragma once

#include <string>

#include "insd/calibration/mag_calibrate.hpp"

namespace insd::calibrate {

// Writes `png_path`; false with `error` set when gnuplot is missing or fails.
bool plot_mag(const calibration::Points& raw_uT, const calibration::MagReport& report,
              const std::string& title, const std::string& png_path, std::string& error);

}  // namespace insd::calibrate
