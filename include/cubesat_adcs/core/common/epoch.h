// Time: the mission epoch, UTC <-> Julian dates and UNIX time, and Earth orientation
// (GMST, obliquity) through ERFA. UT1 = UTC is assumed (docs/model.md "Epoch, time, Earth rotation,
// Sun").
#pragma once

#include <string>

namespace adcs {

/// A UTC instant as ERFA's two-part quasi Julian date (jd1 + jd2, UTC scale).
struct UtcJd {
  double jd1 = 0.0;
  double jd2 = 0.0;
};

/// Parse "YYYY-MM-DDTHH:MM:SS[.fff][Z]" (UTC). Throws std::invalid_argument naming the text.
UtcJd parseIso8601(const std::string& text);

/// Format as "YYYY-MM-DDTHH:MM:SS.fffZ".
std::string formatIso8601(const UtcJd& t);

/// The instant `seconds` of UTC (SI seconds, leap seconds honoured) after `t`.
UtcJd addSeconds(const UtcJd& t, double seconds);

/// UNIX time (seconds since 1970-01-01T00:00:00 UTC, leap seconds not counted).
double unixSeconds(const UtcJd& t);

/// Terrestrial Time of a UTC instant, two-part JD (TT scale).
UtcJd utcToTt(const UtcJd& utc);

/// Greenwich mean sidereal time, IAU 2006 (eraGmst06), with UT1 = UTC [rad, 0..2pi).
double gmstRad(const UtcJd& utc);

/// Mean obliquity of the ecliptic, IAU 2006 (eraObl06) [rad].
double obliquityRad(const UtcJd& utc);

/// Decimal year of the instant as the IGRF code counts it (year + elapsed fraction of
/// that calendar year's days).
double decimalYear(const UtcJd& utc);

/// The mission clock: epoch t0 plus elapsed sim seconds. All time-dependent models take
/// elapsed seconds and convert through this.
class MissionClock {
 public:
  explicit MissionClock(const UtcJd& epoch);
  static MissionClock fromIso8601(const std::string& text) {
    return MissionClock(parseIso8601(text));
  }
  const UtcJd& epoch() const { return epoch_; }
  UtcJd utc(double t_s) const { return addSeconds(epoch_, t_s); }
  /// UNIX time of the epoch: the ROS time of sim second 0.
  double epochUnixSeconds() const { return epoch_unix_s_; }
  /// GMST at sim time t. UT1 = UTC and no leap second inside the run (one would shift GMST
  /// by 7e-5 rad), so the epoch's UTC and TT dates advance by t / 86400 days.
  double gmstRad(double t_s) const;
  /// Decimal year at sim time t, advanced linearly from the epoch's [yr].
  double decimalYear(double t_s) const;

 private:
  UtcJd epoch_;
  UtcJd epoch_tt_;
  double epoch_unix_s_;
  double epoch_decimal_year_;
  double days_in_epoch_year_;
};

}  // namespace adcs
