// A GnssFix as a gpsd TPV JSON object: gpsd's field names and units, so tools that read gpsd's
// output (gpsd's regression .chk files, gpsfake users, gps clients) read insd-nmea's too.
//   mode 1 no fix / 2 / 3, time ISO-8601 UTC (only when the date is known), lat/lon deg,
//   altHAE/altMSL m, speed m/s, track deg true. Unknown values are left out, as gpsd does.
#pragma once

#include <string>

#include "insd/records.hpp"

namespace insd::nmea {

std::string iso8601_utc(std::int64_t utc_ns);  // "2019-04-07T00:02:31.420Z"
std::string tpv_json(const insd::GnssFix& fix);

}  // namespace insd::nmea
