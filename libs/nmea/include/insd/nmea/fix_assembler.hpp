// Assembles one GnssFix per receiver epoch from complete NMEA sentences.
//
// A receiver reports each navigation epoch as a burst of sentences (GGA, RMC, GSA, VTG, ... in an
// order of its own). Sentences that carry a time (GGA, RMC, GLL, ZDA, GNS, PUBX,00) belong to the epoch of
// that time; those without (GSA, VTG) belong to the epoch open when they arrive (GSV is accepted
// but never opens an epoch: it carries nothing a fix uses). An epoch closes when a sentence with
// another time arrives, or when none of its sentences has arrived for `epoch_timeout_ns`
// (poll()). Its fix is stamped with the monotonic time of its first sentence; it is produced only
// if the epoch had a position sentence (GGA, RMC, GLL, GNS or PUBX,00), even one that says "no fix": then
// fix_type is kNone and the position is NaN, so a consumer knows the receiver is alive.
//
// How a fix is composed:
//   - fix type: GGA decides when present (quality 0 -> none; otherwise 3D with an altitude, else
//     2D), then GNS, then u-blox PUBX,00 (its navigation status), then GSA's mode, then a valid
//     RMC/GLL (2D). GSA does not downgrade a GGA with
//     an altitude: MediaTek receivers report GSA "2D" while giving a held altitude, and gpsd reports
//     those epochs as 3D too.
//   - alt_msl_m is GGA/GNS altitude, alt_hae_m = alt_msl_m + geoid separation (NaN when the
//     receiver gives no separation: insd carries no geoid model); a PUBX,00 altitude (ellipsoidal)
//     fills alt_hae_m when that is unknown.
//   - speed (m/s) and course (deg true) from a valid RMC, else a valid VTG, else PUBX,00.
//   - vertical velocity (kGnssHasVerticalVelocity) only from PUBX,00: no standard sentence has one.
//   - UTC: date from RMC or ZDA with the GPS week-rollover correction (Options); epochs without a
//     date (GGA/GLL only) take the last date seen and roll over at midnight; with no date ever seen
//     utc_ns is the time of day only and kGnssHasUtcDate is clear.
//
// Not real-time safe by design: it runs on a source's thread. It never allocates after construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "insd/nmea/fields.hpp"
#include "insd/nmea/messages.hpp"
#include "insd/nmea/reject.hpp"
#include "insd/records.hpp"

namespace insd::nmea {

class FixAssembler {
 public:
  struct Options {
    bool require_checksum = true;
    std::int64_t epoch_timeout_ns = 150'000'000;
    std::uint16_t source_id = 0;
    // Longest accepted sentence (without CR/LF); 0 = no limit. See line_framer.hpp for the 120.
    std::size_t max_len = 120;
    // Dates before this are moved forward by 1024 weeks (fields.hpp); 0 disables.
    std::int64_t rollover_pivot_utc_ns = kDefaultRolloverPivotNs;
  };

  FixAssembler();
  explicit FixAssembler(Options o);

  // Feed one sentence received at monotonic t_ns. Returns a completed fix when this sentence
  // started a new epoch (the previous epoch is returned), or when the open epoch had timed out.
  // At most one fix per call. A rejected sentence changes nothing but the counters.
  std::optional<insd::GnssFix> feed(std::string_view sentence, std::int64_t t_ns);
  // Close the open epoch if it has been silent for longer than the timeout at now_ns (or
  // unconditionally with force = true, at the end of the data).
  std::optional<insd::GnssFix> poll(std::int64_t now_ns, bool force = false);

  const Counters& counters() const { return counters_; }
  const Options& options() const { return options_; }
  // The message of the last accepted sentence (e.g. a $PMTK001 acknowledgement, which the
  // assembler itself ignores). Valid until the next feed().
  const Message& last_message() const { return last_; }

 private:
  struct Epoch {
    bool open = false;
    std::int64_t t_first_ns = 0;
    std::int64_t t_last_ns = 0;
    std::optional<std::int64_t> tod_ns;  // the epoch's time of day (from its timed sentences)
    std::optional<Gga> gga;
    std::optional<Rmc> rmc;
    std::optional<Vtg> vtg;
    std::optional<Gll> gll;
    std::optional<Zda> zda;
    std::optional<Gns> gns;
    std::optional<PubxPosition> pubx;
    bool has_gsa = false;
    int gsa_fix_mode = 0;  // best over the epoch's GSAs (one per constellation on GN receivers)
    int gsa_used = 0;      // satellites used, summed over them
    double pdop = kAbsent, hdop = kAbsent, vdop = kAbsent;
  };

  void open_epoch(std::int64_t t_ns);
  void apply(const Message& m);
  std::optional<insd::GnssFix> close();
  insd::GnssFix compose(const Epoch& e);
  std::int64_t utc_of(const Epoch& e, bool& has_date);

  Options options_;
  Counters counters_{};
  Epoch epoch_{};
  Message last_{};
  std::optional<std::int64_t> last_closed_tod_ns_;
  std::optional<std::int64_t> day_start_utc_ns_;  // UTC of 00:00 of the day of the last epoch
  std::int64_t last_tod_ns_ = 0;
};

}  // namespace insd::nmea
