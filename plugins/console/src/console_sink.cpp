#include "insd/console/console_sink.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstring>

#include "insd/alignment_text.hpp"
#include "insd/fixed_name.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/option_view.hpp"

namespace insd::console {

namespace {

// A fixed buffer filled by printf-style appends; overflowing text is cut, never overrun.
class LineBuffer {
 public:
  __attribute__((format(printf, 2, 3))) void put(const char* fmt, ...) {
    if (len_ >= sizeof buf_ - 1) return;
    va_list args;
    va_start(args, fmt);
    const int n = std::vsnprintf(buf_ + len_, sizeof buf_ - len_, fmt, args);
    va_end(args);
    if (n > 0) len_ = std::min(sizeof buf_ - 1, len_ + static_cast<std::size_t>(n));
  }
  const char* c_str() const { return buf_; }

 private:
  char buf_[512] = {};
  std::size_t len_ = 0;
};

}  // namespace

double ErrorScore::attitude_rms_deg() const {
  if (samples == 0) return std::nan("");
  return navmath::rad_to_deg(std::sqrt(sum_att_sq_rad2 / static_cast<double>(samples)));
}

double ErrorScore::heading_rms_deg() const {
  if (samples == 0) return std::nan("");
  return navmath::rad_to_deg(std::sqrt(sum_heading_sq_rad2 / static_cast<double>(samples)));
}

Status ConsoleSink::configure(const PluginConfig& config) {
  const Options o(config.options, kConsoleOptions);
  skip_s_ = o.number("skip_s");
  every_n_ = o.integer("every_n");
  quiet_ = o.flag("quiet");
  truth_max_age_ns_ = std::llround(o.number("truth_max_age_ms") * 1e6);
  if (!(skip_s_ >= 0.0)) return Status::error("skip_s: expected a number >= 0");
  if (every_n_ < 1) return Status::error("every_n: expected an integer >= 1");
  if (truth_max_age_ns_ < 0) return Status::error("truth_max_age_ms: expected a number >= 0");
  return Status::ok();
}

std::uint32_t ConsoleSink::wanted_kinds() const {
  return kind_bit(RecordKind::kNav) | kind_bit(RecordKind::kTruth) |
         kind_bit(RecordKind::kDiagnostics);
}

void ConsoleSink::consume(const OutputRecord& record) {
  switch (record.kind) {
    case RecordKind::kTruth: on_truth(record.truth); break;
    case RecordKind::kNav: on_nav(record.nav); break;
    case RecordKind::kDiagnostics: on_diagnostics(record.diag); break;
    default: break;  // not asked for
  }
}

void ConsoleSink::on_truth(const Truth& t) {
  if (!(t.flags & kTruthHasAttitude)) return;
  truths_[truth_count_ % kTruthRing] = TruthAttitude{t.t_ns, t.q_nb};
  ++truth_count_;
}

const ConsoleSink::TruthAttitude* ConsoleSink::find_truth(std::int64_t t_ns) const {
  const std::size_t n = truth_count_ < kTruthRing ? truth_count_ : kTruthRing;
  // Newest first: the match is normally the last truth received.
  for (std::size_t i = 0; i < n; ++i) {
    const TruthAttitude& c = truths_[(truth_count_ - 1 - i) % kTruthRing];
    if (c.t_ns == t_ns) return &c;
    if (c.t_ns < t_ns) return t_ns - c.t_ns <= truth_max_age_ns_ ? &c : nullptr;
  }
  return nullptr;
}

void ConsoleSink::on_nav(const NavState& nav) {
  if (!have_nav_) first_nav_ns_ = nav.t_ns;
  have_nav_ = true;
  last_nav_ = nav;
  const TruthAttitude* truth = find_truth(nav.t_ns);
  if (truth == nullptr) return;
  const Eigen::Quaterniond q_nav = navmath::to_eigen(nav.q_nb);
  const Eigen::Quaterniond q_true = navmath::to_eigen(truth->q_nb);
  last_att_err_rad_ = navmath::angle_between(q_nav, q_true);
  last_heading_err_rad_ = navmath::wrap_pi(navmath::euler_from_quat(q_nav).z() -
                                           navmath::euler_from_quat(q_true).z());
  have_error_ = true;
  if (!std::isfinite(last_att_err_rad_) || !std::isfinite(last_heading_err_rad_)) return;
  if (static_cast<double>(nav.t_ns - first_nav_ns_) * 1e-9 <= skip_s_) return;
  score_.sum_att_sq_rad2 += last_att_err_rad_ * last_att_err_rad_;
  score_.sum_heading_sq_rad2 += last_heading_err_rad_ * last_heading_err_rad_;
  ++score_.samples;
}

void ConsoleSink::on_diagnostics(const Diagnostics& d) {
  ++diagnostics_seen_;
  if (quiet_ || (diagnostics_seen_ - 1) % static_cast<std::uint64_t>(every_n_) != 0) return;

  char name[kEstimatorNameLen + 1];
  if (have_nav_) copy_name(name, last_nav_.estimator);  // a record's name may be unterminated
  else copy_name(name, d.active == 0 ? d.primary : d.fallback);
  if (name[0] == '\0') std::strcpy(name, "-");

  std::uint64_t drops = 0;
  for (int i = 0; i < d.n_sources && i < kMaxStreams; ++i) drops += d.sources[i].dropped;
  for (int i = 0; i < d.n_sinks && i < kMaxStreams; ++i) drops += d.sinks[i].dropped;

  LineBuffer out;
  const double t_s = have_nav_ ? static_cast<double>(last_nav_.t_ns - first_nav_ns_) * 1e-9 : 0.0;
  out.put("t=%.2f est=%s", t_s, name);
  if (have_nav_) {
    const NavState& v = last_nav_;
    out.put(" rpy_deg=%.2f,%.2f,%.2f", navmath::rad_to_deg(v.euler_rad[0]),
        navmath::rad_to_deg(v.euler_rad[1]), navmath::rad_to_deg(v.euler_rad[2]));
    if (v.validity & kNavPositionValid) {
      out.put(" ned_m=%.2f,%.2f,%.2f", v.p_ned_m[0], v.p_ned_m[1], v.p_ned_m[2]);
    } else {
      out.put(" ned_m=-");
    }
    if (v.validity & kNavVelocityValid) {
      out.put(" vel_m_s=%.2f,%.2f,%.2f", v.v_ned_m_s[0], v.v_ned_m_s[1], v.v_ned_m_s[2]);
    } else {
      out.put(" vel_m_s=-");
    }
    // How it aligned, or what it waits for (never silent about a missing position).
    const std::string_view kind = alignment_name(v.alignment);
    out.put(" align=%.*s", static_cast<int>(kind.size()), kind.data());
    char wait[48];
    if (alignment_wait_text(v.alignment_wait, wait, sizeof wait) > 0) out.put(" wait=%s", wait);
  }
  out.put(" wake_us=%.0f/%.0f exec_us=%.0f/%.0f misses=%" PRIu64 " drops=%" PRIu64,
      static_cast<double>(d.deadline.wake_mean_ns) * 1e-3,
      static_cast<double>(d.deadline.wake_max_ns) * 1e-3,
      static_cast<double>(d.deadline.exec_mean_ns) * 1e-3,
      static_cast<double>(d.deadline.exec_max_ns) * 1e-3, d.deadline.misses, drops);
  if (d.failovers > 0) out.put(" failovers=%u", static_cast<unsigned>(d.failovers));
  if (have_error_) {
    out.put(" att_err_deg=%.2f hdg_err_deg=%.2f", navmath::rad_to_deg(last_att_err_rad_),
        navmath::rad_to_deg(last_heading_err_rad_));
  }
  out.put("\n");
  std::fputs(out.c_str(), out_);
  std::fflush(out_);
}

void ConsoleSink::flush() { std::fflush(out_); }

void ConsoleSink::stop() {
  if (stopped_) return;  // one summary even if stop() is called twice
  stopped_ = true;
  std::fprintf(out_, "summary: attitude_rms_deg=%.3f heading_rms_deg=%.3f samples=%" PRIu64
                     " after_s=%g\n",
               score_.attitude_rms_deg(), score_.heading_rms_deg(), score_.samples, skip_s_);
  std::fflush(out_);
}

}  // namespace insd::console
