// Readers chosen by file name, for the apps and for users' own data.
#include <algorithm>
#include <cctype>
#include <string>

#include "core/io/readers.h"
#include "core/io/text_util.h"

namespace bridgenav::io {
namespace {

// Lower-case file name without a trailing ".gz" (the readers decompress).
std::string BaseName(const std::string& path) {
  std::string p = path;
  std::transform(p.begin(), p.end(), p.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (p.size() > 3 && EndsWith(p, ".gz")) p.resize(p.size() - 3);
  return p;
}

}  // namespace

StatusOr<GnssData> ReadGnssAnyFormat(const std::string& path, InputLog* log) {
  const std::string p = BaseName(path);
  if (EndsWith(p, ".pos")) return ReadRtklibPos(path, log);
  if (EndsWith(p, ".nmea") || EndsWith(p, ".nma")) return ReadNmea(path, -1.0, log);
  return ReadGnssCsv(path, log);
}

StatusOr<Trajectory> ReadTrajectoryAnyFormat(const std::string& path, InputLog* log) {
  const std::string p = BaseName(path);
  if (EndsWith(p, ".pos")) return ReadRtklibPosAsTrajectory(path, log);
  if (EndsWith(p, ".nav")) return ReadKfGinsTruth(path, log);
  if (EndsWith(p, ".asc") || EndsWith(p, ".log") || EndsWith(p, ".gps")) {
    return ReadNovatelInspva(path, nullptr, log);
  }
  return ReadTrajectoryCsv(path, log);
}

}  // namespace bridgenav::io
