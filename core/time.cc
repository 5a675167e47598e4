#include "core/time.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace bridgenav {
namespace {

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant,
// "chrono-Compatible Low-Level Date Algorithms", days_from_civil).
long DaysFromCivil(int y, int m, int d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

void CivilFromDays(long z, int* y, int* m, int* d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long yy = yoe + era * 400;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  *d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *y = static_cast<int>(yy + (*m <= 2));
}

// Days from 1970-01-01 to the GPS epoch 1980-01-06.
constexpr long kGpsEpochDays = 3657;

double SecondsSince1970(const CalendarTime& c) {
  return static_cast<double>(DaysFromCivil(c.year, c.month, c.day)) *
             kSecondsPerDay +
         c.hour * 3600.0 + c.minute * 60.0 + c.second;
}

}  // namespace

double GpsSecondsFromWeek(int week, double seconds_of_week) {
  return week * kSecondsPerWeek + seconds_of_week;
}

GpsWeekTime WeekFromGpsSeconds(double t_gps) {
  GpsWeekTime w;
  w.week = static_cast<int>(std::floor(t_gps / kSecondsPerWeek));
  w.seconds_of_week = t_gps - w.week * kSecondsPerWeek;
  return w;
}

double GpsSecondsFromCalendar(const CalendarTime& gpst) {
  return SecondsSince1970(gpst) - kGpsEpochDays * kSecondsPerDay;
}

CalendarTime CalendarFromGpsSeconds(double t_gps) {
  const double since1970 = t_gps + kGpsEpochDays * kSecondsPerDay;
  long days = static_cast<long>(std::floor(since1970 / kSecondsPerDay));
  double sod = since1970 - days * kSecondsPerDay;
  CalendarTime c;
  CivilFromDays(days, &c.year, &c.month, &c.day);
  c.hour = static_cast<int>(sod / 3600.0);
  sod -= c.hour * 3600.0;
  c.minute = static_cast<int>(sod / 60.0);
  c.second = sod - c.minute * 60.0;
  return c;
}

int GpsUtcLeapSeconds(const CalendarTime& utc) {
  // UTC dates from which GPS - UTC takes the given value (IERS Bulletin C).
  struct Step {
    int y, m, d, leap;
  };
  static const Step kSteps[] = {
      {2017, 1, 1, 18}, {2015, 7, 1, 17}, {2012, 7, 1, 16}, {2009, 1, 1, 15},
      {2006, 1, 1, 14}, {1999, 1, 1, 13}, {1997, 7, 1, 12}, {1996, 1, 1, 11},
      {1994, 7, 1, 10}, {1993, 7, 1, 9},  {1992, 7, 1, 8},  {1991, 1, 1, 7},
      {1990, 1, 1, 6},  {1988, 1, 1, 5},  {1985, 7, 1, 4},  {1983, 7, 1, 3},
      {1982, 7, 1, 2},  {1981, 7, 1, 1}};
  const long days = DaysFromCivil(utc.year, utc.month, utc.day);
  for (const Step& s : kSteps) {
    if (days >= DaysFromCivil(s.y, s.m, s.d)) return s.leap;
  }
  return 0;
}

double GpsSecondsFromUtcCalendar(const CalendarTime& utc) {
  return GpsSecondsFromCalendar(utc) + GpsUtcLeapSeconds(utc);
}

double GpsSecondsFromGpstUnixStyle(double gpst_since_1970) {
  return gpst_since_1970 - kGpsEpochDays * kSecondsPerDay;
}

std::string FormatGpst(double t_gps, int decimals) {
  // Round first so that 59.9996 s does not print as 60.000.
  const double scale = std::pow(10.0, decimals);
  const double rounded = std::round(t_gps * scale) / scale;
  CalendarTime c = CalendarFromGpsSeconds(rounded);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d/%02d/%02d %02d:%02d:%0*.*f", c.year,
                c.month, c.day, c.hour, c.minute,
                decimals > 0 ? decimals + 3 : 2, decimals,
                std::fabs(c.second) < 0.5 / scale ? 0.0 : c.second);
  return buf;
}

StatusOr<double> ParseGpst(const std::string& text) {
  CalendarTime c;
  char sep1 = 0, sep2 = 0;
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c%d %d:%d:%lf%n", &c.year, &sep1,
                  &c.month, &sep2, &c.day, &c.hour, &c.minute, &c.second,
                  &consumed) != 8 ||
      sep1 != sep2 || (sep1 != '/' && sep1 != '-')) {
    return Status::Error("cannot parse GPS time '" + text +
                         "' (expected YYYY/MM/DD hh:mm:ss.sss)");
  }
  if (c.month < 1 || c.month > 12 || c.day < 1 || c.day > 31 || c.hour < 0 ||
      c.hour > 23 || c.minute < 0 || c.minute > 59 || c.second < 0 ||
      c.second >= 61) {
    return Status::Error("GPS time '" + text + "' has a field out of range");
  }
  return GpsSecondsFromCalendar(c);
}

}  // namespace bridgenav
