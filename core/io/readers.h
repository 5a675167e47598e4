// Readers and writers of every supported file format. Each reader validates
// its input (column count, numbers, NaN, monotonic time, positive standard
// deviations) and reports the first problem as "file:line: field 'x': what".
// Frames and units are converted to conventions.h at the reader. The formats
// are specified in docs/formats.md. Damaged input that a reader skips (bad
// checksum, truncated last line, line noise, dropped IMU rows) is reported
// to the optional `log` (core/io/input_log.h); under a strict log it is an
// error.
#ifndef BRIDGENAV_CORE_IO_READERS_H_
#define BRIDGENAV_CORE_IO_READERS_H_

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/imu_source.h"
#include "core/io/input_log.h"
#include "core/status.h"
#include "core/types.h"

namespace bridgenav::io {

// ---- The project's own CSV formats (docs/formats.md) -----------------------
// IMU: increment form (t_gps_s, dt_s, dtheta_*_rad, dvel_*_mps) or rate form
// (t_gps_s, gyro_*_radps, acc_*_mps2), recognised from the header.
StatusOr<ImuData> ReadImuCsv(const std::string& path, InputLog* log = nullptr);
Status WriteImuCsv(const std::string& path, const std::vector<ImuSample>& samples);
// The same file as a pull-style source (core/imu_source.h): rows are read and
// sequenced one at a time, the nominal dt from the first 201 rows, so memory
// does not grow with the record. `log` must outlive the source.
StatusOr<std::unique_ptr<ImuSource>> OpenImuCsvStream(const std::string& path,
                                                      InputLog* log = nullptr);

StatusOr<GnssData> ReadGnssCsv(const std::string& path, InputLog* log = nullptr);
Status WriteGnssCsv(const std::string& path, const std::vector<GnssSample>& samples);

// Odometer / wheel speed (`odometer.csv`): t_gps_s and exactly one of
// speed_mps (forward speed over the interval ending at t, signed) or ticks
// (cumulative integer count; the speed of row k is (ticks_k - ticks_{k-1}) *
// distance_per_tick_m / (t_k - t_{k-1}), the first row starts the first
// interval and gives no sample), optional std_mps (> 0, empty = unknown).
struct OdometerReadOptions {
  // Distance per tick [m]; needed (> 0) for a ticks file, ignored otherwise.
  double distance_per_tick_m = 0.0;
};
StatusOr<std::vector<OdometerSample>> ReadOdometerCsv(const std::string& path,
                                                      const OdometerReadOptions& options = {},
                                                      InputLog* log = nullptr);
// Writes the speed form (t_gps_s,speed_mps,std_mps).
Status WriteOdometerCsv(const std::string& path, const std::vector<OdometerSample>& samples);

StatusOr<Trajectory> ReadTrajectoryCsv(const std::string& path, InputLog* log = nullptr);
Status WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory);
// The same file written point by point (a filter's output need not be held
// in memory), atomically: nothing appears at `path` before Commit(), and a
// writer destroyed without Commit() leaves nothing. min_interval_s > 0
// decimates: a point is written when it is at least that long after the last
// written one (1 / output rate); the first and the last appended points are
// always written.
class TrajectoryCsvWriter {
 public:
  TrajectoryCsvWriter();
  ~TrajectoryCsvWriter();
  Status Open(const std::string& path, double min_interval_s = 0.0);
  // Validates the point (finite, strictly later than the previous one).
  Status Append(const TrajectoryPoint& point);
  Status Commit();
  int64_t written() const;  // points written so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---- RTKLIB, NMEA, NovAtel ---------------------------------------------------
StatusOr<GnssData> ReadRtklibPos(const std::string& path, InputLog* log = nullptr);
// Position/velocity reference from a .pos file (no attitude).
StatusOr<Trajectory> ReadRtklibPosAsTrajectory(const std::string& path,
                                               InputLog* log = nullptr);
// NMEA 0183 (GGA, RMC, VTG, GSA, GSV). UTC is converted to GPS time with the
// leap-second table; the date comes from RMC (or `date_hint_gps` if none).
StatusOr<GnssData> ReadNmea(const std::string& path, double date_hint_gps = -1.0,
                            InputLog* log = nullptr);

// What ReadNmeaEpochs did with the lines of the file.
struct NmeaReadStats {
  int64_t lines = 0;            // lines in the file
  int64_t sentences_used = 0;   // GGA/RMC/VTG/GSA/GSV/GST with a valid checksum
  int64_t bad_checksum = 0;     // '$' lines with a wrong or missing checksum: skipped
  int64_t other_sentences = 0;  // valid sentences of other types: skipped
  int64_t non_nmea_lines = 0;   // lines not starting with '$' (e.g. binary): skipped
  int64_t epochs = 0;           // distinct UTC times
  int64_t epochs_without_fix = 0;
};

// One NMEA epoch (all sentences sharing a UTC time; untimed VTG/GSA/GSV
// attach to the epoch of the last timed sentence).
struct NmeaEpoch {
  // `sample.t`; `sample.lla` and `sample.quality` from GGA (without GGA:
  // RMC latitude/longitude with h = NaN, quality 0, no fix); `sample.pos_std`
  // from GST, else NaN; `sample.hdop` from GGA field 8, else NaN;
  // `sample.num_satellites` = GSA count of used satellites, else GGA.
  // `sample.has_velocity` stays false: NMEA gives only a 2D speed/course
  // without accuracy, kept below.
  GnssSample sample;
  bool has_fix = false;            // quality > 0 and a position
  int sats_used_gga = -1;          // GGA field 7
  int sats_used_gsa = -1;          // sum of the PRNs listed by the epoch's GSA sentences
  int sats_in_view_gsv = -1;       // sum over talkers of the GSV "satellites in view"
  int fix_type_gsa = -1;           // GSA: 1 none, 2 2D, 3 3D
  bool has_horizontal_velocity = false;  // RMC or VTG speed and course
  double speed_mps = kNaN;
  double course_rad = kNaN;        // true course over ground, clockwise from north
};

// The full epoch list behind ReadNmea (also epochs without a fix, for
// satellite-count time series). `stats` may be null.
StatusOr<std::vector<NmeaEpoch>> ReadNmeaEpochs(const std::string& path,
                                                double date_hint_gps,
                                                NmeaReadStats* stats,
                                                InputLog* log = nullptr);
// What ReadNovatelInspva did with the lines of the file. Damaged lines
// (bad_crc, truncated, non_novatel_lines) are also reported to the InputLog.
struct NovatelReadStats {
  int64_t records_used = 0;
  int64_t bad_crc = 0;    // INSPVA(X)A records with a wrong CRC: skipped
  int64_t truncated = 0;  // INSPVA(X)A records without '*' + CRC (cut mid-line): skipped
  int64_t non_novatel_lines =
      0;  // lines not starting with '#'/'%' (noise, console): skipped
  int64_t not_navigating = 0;      // INS status without a solution (aligning...): skipped
  int64_t unknown_time = 0;        // header time status UNKNOWN: skipped
  int64_t duplicates_merged = 0;   // same time as another record (INSPVAX wins)
  int64_t other_logs = 0;          // other logs (BESTPOSA, ...): skipped
};
// NovAtel SPAN ASCII INSPVAA, INSPVASA and INSPVAXA logs (other logs are
// skipped). `stats` and `log` may be null.
StatusOr<Trajectory> ReadNovatelInspva(const std::string& path,
                                       NovatelReadStats* stats = nullptr,
                                       InputLog* log = nullptr);

// GNSS solutions by file name (case-insensitive, optionally `.gz`): `.pos`
// RTKLIB, `.nmea`/`.nma` NMEA 0183, anything else the project CSV.
StatusOr<GnssData> ReadGnssAnyFormat(const std::string& path, InputLog* log = nullptr);
// Reference trajectories by file name: `.pos` RTKLIB (no attitude), `.nav`
// KF-GINS truth.nav, `.asc`/`.log`/`.gps` NovAtel SPAN INSPVA(X)A, anything
// else the project trajectory CSV.
StatusOr<Trajectory> ReadTrajectoryAnyFormat(const std::string& path,
                                             InputLog* log = nullptr);

// ---- KF-GINS / OB_GINS text formats ----------------------------------------
// IMU: "sow dtheta_x dtheta_y dtheta_z dvel_x dvel_y dvel_z" (FRD, rad, m/s).
// `gps_week` places seconds-of-week on the absolute GPS time line.
StatusOr<ImuData> ReadKfGinsImu(const std::string& path, int gps_week,
                                InputLog* log = nullptr);
Status WriteKfGinsImu(const std::string& path, const std::vector<ImuSample>& samples);
// GNSS: "sow lat_deg lon_deg h_m std_n std_e std_d" (+ optional velocity).
StatusOr<GnssData> ReadKfGinsGnss(const std::string& path, int gps_week,
                                  InputLog* log = nullptr);
// KF-GINS's own column order (src/fileio/gnssfileloader.h): 7 columns
// `sow lat lon h std_n std_e std_d`, or 13 columns `sow lat lon h vn ve vd
// std_n std_e std_d std_vn std_ve std_vd`. columns = 7, 13, or 0 (auto: 13
// when every sample has a velocity with positive deviations, else 7).
Status WriteKfGinsGnss(const std::string& path, const std::vector<GnssSample>& samples,
                       int columns = 0);
// truth.nav: "week sow lat lon h vn ve vd roll pitch yaw" (deg, NED/FRD).
StatusOr<Trajectory> ReadKfGinsTruth(const std::string& path, InputLog* log = nullptr);
Status WriteKfGinsTruth(const std::string& path, const Trajectory& trajectory);

// ---- drive_0708 (rtklibexplorer GNSS_IMU) -------------------------------------
struct Drive0708Options {
  // Summed mounting + residual Euler angles (roll, pitch, yaw) [rad] of the
  // dataset README; C_bs = GrovesEulerToCtm(...) maps sensor into FRD body.
  Eigen::Vector3d mount_euler = Eigen::Vector3d::Zero();
  double logging_delay_s = -0.125;
};
Drive0708Options DefaultDrive0708Options();
StatusOr<ImuData> ReadDrive0708Imu(const std::string& csv_path,
                                   const std::string& tag_path,
                                   const Drive0708Options& options,
                                   InputLog* log = nullptr);

// ---- Generic IMU column CSV (`--format columns` of every IMU subcommand) ----
struct ImuColumnsOptions {
  enum class GyroUnit { kDegPerS, kRadPerS };
  enum class AccUnit { kG, kMps2 };
  // Which instant of the sampling interval the time stamp names: its end
  // (the project's convention, t covers (t - dt, t]) or its start (then
  // every time stamp is moved forward by the nominal interval).
  enum class TimeTag { kEnd, kStart };
  // Column of the time stamp [s]; -1: no time column, row k is at
  // t0_s + k / rate_hz.
  int time_column = -1;
  std::string time_column_name;  // alternative to time_column (needs a header line)
  double time_unit_s = 1.0;      // seconds per unit of the time column (1e-3 for ms)
  // -1: the time column is GPS seconds since 1980-01-06; >= 0: it is seconds
  // of this GPS week.
  int gps_week = -1;
  TimeTag time_tag = TimeTag::kEnd;
  double rate_hz = 0.0;          // used when there is no time column
  double t0_s = 0.0;
  // Columns of gyro x, y, z and acc x, y, z: by 0-based index or by header
  // name (a name, when given, wins and needs a header line).
  int gyro_columns[3] = {-1, -1, -1};
  int acc_columns[3] = {-1, -1, -1};
  std::string gyro_column_names[3];
  std::string acc_column_names[3];
  GyroUnit gyro_unit = GyroUnit::kRadPerS;
  AccUnit acc_unit = AccUnit::kMps2;
  // Lines before the data; with names, the last of them is the header line.
  int header_lines = 0;
  char delimiter = ',';  // ' ' means runs of blanks
  // Mounting: w_b = C_bs * w_s, f_b = C_bs * f_s.
  Eigen::Matrix3d C_bs = Eigen::Matrix3d::Identity();
  // OK, or an error saying what is wrong (no file context: callers add it).
  Status Validate() const;
};
// Parses an axis mapping "y,x,-z": for each body axis x, y, z (RFU: right,
// forward, up) the sensor axis (x, y or z) and sign it equals; "y,x,-z" maps
// a forward-right-down sensor into RFU. Sets *C_bs (w_b = C_bs * w_s); an
// error unless every sensor axis is used once and the result is a rotation
// (det +1, a mirror mapping such as "x,y,-z" is refused).
Status ParseImuAxes(const std::string& text, Eigen::Matrix3d* C_bs);
// Reads an IMU record in arbitrary column layout, gzip transparent (".gz").
// Rows are rates; increments follow the IMU sequence policy.
StatusOr<ImuData> ReadImuColumnsCsv(const std::string& path, const ImuColumnsOptions& opt,
                                    InputLog* log = nullptr);
// Named column layouts of known records, for `--format NAME` (rate_hz is
// left 0: the caller sets it, or a time column). Error for an unknown name.
//   "adis16405"  the ADIS16405 static record (adis16405_static/, README of
//                the record): gyro_x_dps,gyro_y_dps,gyro_z_dps,acc_x_g,
//                acc_y_g,acc_z_g, one header line, no time column; sensor
//                axes kept (z down, C_bs = I).
StatusOr<ImuColumnsOptions> ImuColumnsPreset(const std::string& name);

// ---- Writers for viewing ------------------------------------------------------
Status WriteKml(const std::string& path, const Trajectory& trajectory, const std::string& name);
// GeoJSON (RFC 7946): a FeatureCollection with one Feature, a LineString of
// [longitude, latitude, ellipsoidal height] (RFC 7946 section 4: WGS 84,
// height above the ellipsoid) and the properties name, source (of the first
// epoch), epochs, t_start_gps_s and t_end_gps_s. At least 2 finite points.
Status WriteGeoJson(const std::string& path, const Trajectory& trajectory,
                    const std::string& name);

}  // namespace bridgenav::io

#endif  // BRIDGENAV_CORE_IO_READERS_H_
