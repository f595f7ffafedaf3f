// What the filter does with rejected GNSS positions. One rejected fix is an outlier, and the
// inertial solution rides through it; a long run of them means the inertial solution has left
// the GNSS for good (a bad alignment, a long outage), and the position is reset to the receiver.
// The velocity's verdict only raises the health flag: it never resets anything.
#pragma once

namespace insd::ins {

class GnssRejectionPolicy {
 public:
  void position_accepted() { in_row_ = 0; }
  // A rejected position: true when it is the reset_after-th in a row (the count then restarts).
  bool position_rejected_calls_for_reset(int reset_after) {
    if (++in_row_ < reset_after) return false;
    in_row_ = 0;
    return true;
  }
  int rejections_in_row() const { return in_row_; }

 private:
  int in_row_ = 0;
};

}  // namespace insd::ins
