#include "cubesat_adcs/core/common/epoch.h"

#include <erfa.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cubesat_adcs/core/common/types.h"

namespace adcs {

namespace {
constexpr double kUnixEpochJd = 2440587.5;  // 1970-01-01T00:00:00 UTC as a JD

UtcJd fromCalendar(int y, int mo, int d, int h, int mi, double s, const std::string& what) {
  UtcJd t;
  if (eraDtf2d("UTC", y, mo, d, h, mi, s, &t.jd1, &t.jd2) < 0) {
    throw std::invalid_argument("invalid UTC date/time '" + what + "'");
  }
  return t;
}
}  // namespace

UtcJd parseIso8601(const std::string& text) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, consumed = 0;
  double s = 0.0;
  const int n =
      std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%n", &y, &mo, &d, &h, &mi, &s, &consumed);
  if (n != 6) {
    throw std::invalid_argument("'" + text + "' is not an ISO 8601 UTC time (YYYY-MM-DDTHH:MM:SS)");
  }
  const std::string rest = text.substr(static_cast<std::size_t>(consumed));
  if (!(rest.empty() || rest == "Z")) {
    throw std::invalid_argument("'" + text + "' has trailing characters after the time");
  }
  return fromCalendar(y, mo, d, h, mi, s, text);
}

std::string formatIso8601(const UtcJd& t) {
  int ymdhmsf[4] = {0, 0, 0, 0};
  int y = 0, mo = 0, d = 0;
  if (eraD2dtf("UTC", 3, t.jd1, t.jd2, &y, &mo, &d, ymdhmsf) < 0) {
    throw std::invalid_argument("UTC instant out of range");
  }
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", y, mo, d, ymdhmsf[0],
                ymdhmsf[1], ymdhmsf[2], ymdhmsf[3]);
  return buf;
}

UtcJd addSeconds(const UtcJd& t, double seconds) {
  // Through TAI so that leap seconds are counted as elapsed SI seconds.
  double tai1 = 0.0, tai2 = 0.0;
  if (eraUtctai(t.jd1, t.jd2, &tai1, &tai2) < 0) throw std::invalid_argument("bad UTC instant");
  tai2 += seconds / kSecondsPerDay;
  UtcJd out;
  if (eraTaiutc(tai1, tai2, &out.jd1, &out.jd2) < 0) throw std::invalid_argument("bad TAI instant");
  return out;
}

double unixSeconds(const UtcJd& t) {
  // ERFA's quasi-JD UTC counts 86400 s per calendar day, exactly as UNIX time does.
  return ((t.jd1 - kUnixEpochJd) + t.jd2) * kSecondsPerDay;
}

UtcJd utcToTt(const UtcJd& utc) {
  double tai1 = 0.0, tai2 = 0.0;
  UtcJd tt;
  if (eraUtctai(utc.jd1, utc.jd2, &tai1, &tai2) < 0 ||
      eraTaitt(tai1, tai2, &tt.jd1, &tt.jd2) != 0) {
    throw std::invalid_argument("UTC instant out of ERFA's range");
  }
  return tt;
}

double gmstRad(const UtcJd& utc) {
  const UtcJd tt = utcToTt(utc);
  return eraGmst06(utc.jd1, utc.jd2, tt.jd1, tt.jd2);
}

double obliquityRad(const UtcJd& utc) {
  const UtcJd tt = utcToTt(utc);
  return eraObl06(tt.jd1, tt.jd2);
}

double decimalYear(const UtcJd& utc) {
  int y = 0, mo = 0, d = 0;
  double fd = 0.0;
  if (eraJd2cal(utc.jd1, utc.jd2, &y, &mo, &d, &fd) != 0) {
    throw std::invalid_argument("UTC instant out of range for a calendar date");
  }
  double j0a = 0.0, j0b = 0.0, j1a = 0.0, j1b = 0.0;
  eraCal2jd(y, 1, 1, &j0a, &j0b);
  eraCal2jd(y + 1, 1, 1, &j1a, &j1b);
  const double year_days = (j1a + j1b) - (j0a + j0b);
  const double elapsed_days = (utc.jd1 - j0a) + (utc.jd2 - j0b);
  return y + elapsed_days / year_days;
}

MissionClock::MissionClock(const UtcJd& epoch)
    : epoch_(epoch),
      epoch_tt_(utcToTt(epoch)),
      epoch_unix_s_(unixSeconds(epoch)),
      epoch_decimal_year_(adcs::decimalYear(epoch)) {
  const double y = std::floor(epoch_decimal_year_);
  double j0a = 0.0, j0b = 0.0, j1a = 0.0, j1b = 0.0;
  eraCal2jd(static_cast<int>(y), 1, 1, &j0a, &j0b);
  eraCal2jd(static_cast<int>(y) + 1, 1, 1, &j1a, &j1b);
  days_in_epoch_year_ = (j1a + j1b) - (j0a + j0b);
}

double MissionClock::gmstRad(double t_s) const {
  const double d = t_s / kSecondsPerDay;
  return eraGmst06(epoch_.jd1, epoch_.jd2 + d, epoch_tt_.jd1, epoch_tt_.jd2 + d);
}

double MissionClock::decimalYear(double t_s) const {
  return epoch_decimal_year_ + t_s / (days_in_epoch_year_ * kSecondsPerDay);
}

}  // namespace adcs
