// bridgenav convert: reads IMU, GNSS and reference files in any supported
// format and writes them in the project's CSV formats (docs/formats.md),
// optionally also as KF-GINS text (to run the same data through KF-GINS side
// by side), KML and GeoJSON. Thin: readers and writers are in core/io.
#include <cstdio>
#include <string>

#include <gflags/gflags.h>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/time.h"

DEFINE_bool(to_kfgins, false, "Also write KF-GINS imu.txt, gnss.txt, truth.nav");
DEFINE_bool(to_kml, false, "Also write reference.kml (and gnss.kml) for viewing");
DEFINE_bool(to_geojson, false,
            "Also write reference.geojson (and gnss.geojson), RFC 7946, for web maps and GIS");

namespace bridgenav::apps {
namespace {

// "; 3 damaged input lines skipped (2 wrong CRC, 1 ...)" for the summary
// line of `path`, "" when nothing was skipped.
std::string SkippedNote(const std::string& path) {
  const io::InputLog& log = *FlagInputLog();
  if (log.Total(path) == 0) return "";
  return "; " + std::to_string(log.Total(path)) + " damaged input line(s) skipped (" +
         log.Causes(path) + ")";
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

Status Convert() {
  if (FLAGS_out.empty()) return Status::Error("--out DIR is required");
  if (FLAGS_imu.empty() && FLAGS_gnss.empty() && FLAGS_reference.empty()) {
    return Status::Error("nothing to convert: give --imu, --gnss and/or --reference");
  }
  // Read and validate everything before writing anything.
  ImuData imu;
  GnssData gnss;
  Trajectory ref;
  if (!FLAGS_imu.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(imu, ReadImuFromFlags());
  } else {
    BRIDGENAV_RETURN_IF_ERROR(ImuFlagsNeedImu("the IMU record"));
  }
  if (!FLAGS_gnss.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(gnss, io::ReadGnssAnyFormat(FLAGS_gnss, FlagInputLog()));
  }
  if (!FLAGS_reference.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(
        ref, io::ReadTrajectoryAnyFormat(FLAGS_reference, FlagInputLog()));
  }
  // All outputs appear together or not at all (staged, then moved into --out;
  // errors name the final paths, and a failed run leaves no new directory).
  io::StagedDirectory staged;
  BRIDGENAV_RETURN_IF_ERROR(staged.Open(FLAGS_out));
  const std::string out = staged.staging_dir() + "/";
  if (!FLAGS_imu.empty()) {
    const ImuSequenceStats& st = imu.stats;
    std::printf(
        "imu: %zu samples %s .. %s, nominal dt %.6f s; %lld duplicates, %lld out of "
        "order dropped, %lld gaps, %lld repeated values, %lld partial lines%s\n",
        imu.samples.size(), FormatGpst(imu.samples.front().t).c_str(),
        FormatGpst(imu.samples.back().t).c_str(), st.nominal_dt,
        static_cast<long long>(st.duplicates_dropped),
        static_cast<long long>(st.out_of_order_dropped), static_cast<long long>(st.gaps),
        static_cast<long long>(st.repeated_values),
        static_cast<long long>(st.partial_lines_skipped), SkippedNote(FLAGS_imu).c_str());
    BRIDGENAV_RETURN_IF_ERROR(
        staged.InTarget(io::WriteImuCsv(out + "imu.csv", imu.samples)));
    if (FLAGS_to_kfgins)
      BRIDGENAV_RETURN_IF_ERROR(
          staged.InTarget(io::WriteKfGinsImu(out + "imu.txt", imu.samples)));
  }
  if (!FLAGS_gnss.empty()) {
    std::printf("gnss: %zu epochs %s .. %s%s\n", gnss.samples.size(),
                gnss.samples.empty() ? "-" : FormatGpst(gnss.samples.front().t).c_str(),
                gnss.samples.empty() ? "-" : FormatGpst(gnss.samples.back().t).c_str(),
                SkippedNote(FLAGS_gnss).c_str());
    BRIDGENAV_RETURN_IF_ERROR(
        staged.InTarget(io::WriteGnssCsv(out + "gnss.csv", gnss.samples)));
    if (FLAGS_to_kfgins) {
      BRIDGENAV_RETURN_IF_ERROR(staged.InTarget(io::WriteKfGinsGnss(
          out + "gnss.txt", gnss.samples, FLAGS_kfgins_gnss_columns)));
    }
    if (FLAGS_to_kml) {
      BRIDGENAV_RETURN_IF_ERROR(
          staged.InTarget(io::WriteKml(out + "gnss.kml", AsTrajectory(gnss), "gnss")));
    }
    if (FLAGS_to_geojson) {
      BRIDGENAV_RETURN_IF_ERROR(staged.InTarget(
          io::WriteGeoJson(out + "gnss.geojson", AsTrajectory(gnss), "gnss")));
    }
  }
  if (!FLAGS_reference.empty()) {
    std::printf("reference: %zu epochs%s%s\n", ref.size(),
                !ref.empty() && !ref.front().has_attitude ? " (no attitude)" : "",
                SkippedNote(FLAGS_reference).c_str());
    BRIDGENAV_RETURN_IF_ERROR(
        staged.InTarget(io::WriteTrajectoryCsv(out + "reference.csv", ref)));
    if (FLAGS_to_kfgins)
      BRIDGENAV_RETURN_IF_ERROR(
          staged.InTarget(io::WriteKfGinsTruth(out + "truth.nav", ref)));
    if (FLAGS_to_kml)
      BRIDGENAV_RETURN_IF_ERROR(
          staged.InTarget(io::WriteKml(out + "reference.kml", ref, "reference")));
    if (FLAGS_to_geojson)
      BRIDGENAV_RETURN_IF_ERROR(
          staged.InTarget(io::WriteGeoJson(out + "reference.geojson", ref, "reference")));
  }
  BRIDGENAV_RETURN_IF_ERROR(staged.InTarget(staged.CommitAll()));
  std::printf("written to %s\n", FLAGS_out.c_str());
  return Status::Ok();
}

int RunConvert() { return ExitCode("convert", Convert()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "convert",
    "convert IMU/GNSS/reference files of any supported format to the project CSV "
    "(+KF-GINS, KML, GeoJSON)",
    "bridgenav convert [--imu F --format csv|kfgins|drive0708|columns|adis16405 "
    "[--tag F.tag] "
    "[--gps_week W] [--columns_* ... --imu_time_tag end|start --imu_axes y,x,-z]] "
    "[--gnss F.pos|.nmea|.csv] [--reference F.csv|.pos|.nav|.asc] --out DIR "
    "[--to_kfgins] [--to_kml] [--to_geojson]",
    "cmd_convert.cc",
    &RunConvert,
    {BRIDGENAV_IMU_INPUT_FLAGS, "gnss", "reference", "out", "kfgins_gnss_columns"}});

}  // namespace
}  // namespace bridgenav::apps
