// bridgenav convert: reads IMU, GNSS and reference files in any supported
// format and writes them in the project's CSV formats (docs/formats.md),
// optionally also as KF-GINS text (to run the same data through KF-GINS side
// by side) and KML. Thin: readers and writers are in core/io.
#include <cstdio>
#include <string>

#include <gflags/gflags.h>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/time.h"

DEFINE_string(tag, "", "drive0708 IMU: RTKLIB .tag time-tag file (default: <imu>.tag)");
DEFINE_int32(gps_week, -1, "kfgins IMU input: GPS week of its seconds-of-week time stamps");
DEFINE_bool(to_kfgins, false, "Also write KF-GINS imu.txt, gnss.txt, truth.nav");
DEFINE_bool(to_kml, false, "Also write reference.kml (and gnss.kml) for viewing");

namespace bridgenav::apps {
namespace {

StatusOr<ImuData> ReadImu() {
  const std::string format = FLAGS_format.empty() ? "csv" : FLAGS_format;
  if (format == "csv") return io::ReadImuCsv(FLAGS_imu);
  if (format == "kfgins") {
    if (FLAGS_gps_week < 0) return Status::Error("--format kfgins needs --gps_week");
    return io::ReadKfGinsImu(FLAGS_imu, FLAGS_gps_week);
  }
  if (format == "drive0708") {
    return io::ReadDrive0708Imu(FLAGS_imu, FLAGS_tag.empty() ? FLAGS_imu + ".tag" : FLAGS_tag,
                                io::DefaultDrive0708Options());
  }
  return Status::Error("--format '" + format + "': expected csv, kfgins or drive0708");
}

// Points of a GNSS record as a (position-only) trajectory, for KML.
Trajectory AsTrajectory(const GnssData& gnss) {
  Trajectory t;
  for (const GnssSample& s : gnss.samples) {
    TrajectoryPoint p;
    p.state.t = s.t;
    p.state.lla = s.lla;
    p.has_attitude = false;
    p.has_velocity = false;
    p.source = SolutionSource::kGnss;
    t.push_back(p);
  }
  return t;
}

int RunConvert() {
  if (FLAGS_out.empty()) return Fail("convert", Status::Error("--out DIR is required"));
  if (FLAGS_imu.empty() && FLAGS_gnss.empty() && FLAGS_reference.empty()) {
    return Fail(
        "convert",
        Status::Error("nothing to convert: give --imu, --gnss and/or --reference"));
  }
  // Read and validate everything before writing anything.
  StatusOr<ImuData> imu = Status::Error("unset");
  StatusOr<GnssData> gnss = Status::Error("unset");
  StatusOr<Trajectory> ref = Status::Error("unset");
  if (!FLAGS_imu.empty() && !(imu = ReadImu()).ok()) return Fail("convert", imu.status());
  if (!FLAGS_gnss.empty() && !(gnss = io::ReadGnssAnyFormat(FLAGS_gnss)).ok()) {
    return Fail("convert", gnss.status());
  }
  if (!FLAGS_reference.empty() &&
      !(ref = io::ReadTrajectoryAnyFormat(FLAGS_reference)).ok()) {
    return Fail("convert", ref.status());
  }
  // All outputs appear together or not at all (staged, then moved into --out).
  io::StagedDirectory staged;
  const Status dir = staged.Open(FLAGS_out);
  if (!dir.ok()) return Fail("convert", dir);
  const std::string out = staged.staging_dir() + "/";
  if (!FLAGS_imu.empty()) {
    const ImuSequenceStats& st = imu->stats;
    std::printf("imu: %zu samples %s .. %s, nominal dt %.6f s; %lld duplicates, %lld out of "
                "order dropped, %lld gaps, %lld repeated values, %lld partial lines\n",
                imu->samples.size(), FormatGpst(imu->samples.front().t).c_str(),
                FormatGpst(imu->samples.back().t).c_str(), st.nominal_dt,
                static_cast<long long>(st.duplicates_dropped),
                static_cast<long long>(st.out_of_order_dropped),
                static_cast<long long>(st.gaps), static_cast<long long>(st.repeated_values),
                static_cast<long long>(st.partial_lines_skipped));
    Status s = io::WriteImuCsv(out + "imu.csv", imu->samples);
    if (s.ok() && FLAGS_to_kfgins) s = io::WriteKfGinsImu(out + "imu.txt", imu->samples);
    if (!s.ok()) return Fail("convert", s);
  }
  if (!FLAGS_gnss.empty()) {
    std::printf("gnss: %zu epochs %s .. %s\n", gnss->samples.size(),
                gnss->samples.empty() ? "-" : FormatGpst(gnss->samples.front().t).c_str(),
                gnss->samples.empty() ? "-" : FormatGpst(gnss->samples.back().t).c_str());
    Status s = io::WriteGnssCsv(out + "gnss.csv", gnss->samples);
    if (s.ok() && FLAGS_to_kfgins) s = io::WriteKfGinsGnss(out + "gnss.txt", gnss->samples);
    if (s.ok() && FLAGS_to_kml) s = io::WriteKml(out + "gnss.kml", AsTrajectory(*gnss), "gnss");
    if (!s.ok()) return Fail("convert", s);
  }
  if (!FLAGS_reference.empty()) {
    std::printf("reference: %zu epochs%s\n", ref->size(),
                !ref->empty() && !ref->front().has_attitude ? " (no attitude)" : "");
    Status s = io::WriteTrajectoryCsv(out + "reference.csv", *ref);
    if (s.ok() && FLAGS_to_kfgins) s = io::WriteKfGinsTruth(out + "truth.nav", *ref);
    if (s.ok() && FLAGS_to_kml) s = io::WriteKml(out + "reference.kml", *ref, "reference");
    if (!s.ok()) return Fail("convert", s);
  }
  const Status committed = staged.CommitAll();
  if (!committed.ok()) return Fail("convert", committed);
  std::printf("written to %s\n", FLAGS_out.c_str());
  return 0;
}

BRIDGENAV_SUBCOMMAND(Subcommand{
    "convert",
    "convert IMU/GNSS/reference files of any supported format to the project CSV (+KF-GINS, KML)",
    "bridgenav convert [--imu F --format csv|kfgins|drive0708 [--tag F.tag] [--gps_week W]] "
    "[--gnss F.pos|.nmea|.csv] [--reference F.csv|.pos|.nav|.asc] --out DIR [--to_kfgins] [--to_kml]",
    "cmd_convert.cc", &RunConvert, {"imu", "format", "gnss", "reference", "out"}});

}  // namespace
}  // namespace bridgenav::apps
