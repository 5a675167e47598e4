// GPS time handling. Inside the library a time stamp is GPS seconds since the
// GPS epoch (1980-01-06 00:00:00 GPST) as a double.
#ifndef BRIDGENAV_CORE_TIME_H_
#define BRIDGENAV_CORE_TIME_H_

#include <string>

#include "core/status.h"

namespace bridgenav {

constexpr double kSecondsPerWeek = 604800.0;
constexpr double kSecondsPerDay = 86400.0;

struct GpsWeekTime {
  int week = 0;
  double seconds_of_week = 0.0;
};

struct CalendarTime {
  int year = 1980, month = 1, day = 6, hour = 0, minute = 0;
  double second = 0.0;
};

double GpsSecondsFromWeek(int week, double seconds_of_week);
GpsWeekTime WeekFromGpsSeconds(double t_gps);

// Calendar date/time on the GPS time scale (no leap seconds) <-> GPS seconds.
double GpsSecondsFromCalendar(const CalendarTime& gpst);
CalendarTime CalendarFromGpsSeconds(double t_gps);

// GPS - UTC leap seconds valid at the given UTC calendar time (table from
// IERS Bulletin C; 18 s since 2017-01-01).
int GpsUtcLeapSeconds(const CalendarTime& utc);
double GpsSecondsFromUtcCalendar(const CalendarTime& utc);
// GPS seconds of a Unix-style count of GPST seconds (RTKLIB gtime_t holds
// GPST with the 1970 epoch, no leap seconds).
double GpsSecondsFromGpstUnixStyle(double gpst_since_1970);

// "YYYY/MM/DD hh:mm:ss.sss" on the GPS scale (RTKLIB style), `decimals`
// digits after the point.
std::string FormatGpst(double t_gps, int decimals = 3);
// Parses "YYYY/MM/DD hh:mm:ss[.fff]" or "YYYY-MM-DD hh:mm:ss[.fff]" (GPST).
StatusOr<double> ParseGpst(const std::string& text);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_TIME_H_
