// GeoJSON writer (RFC 7946) beside the KML one, for web maps and GIS tools
// (QGIS, geojson.io, Leaflet): one LineString Feature of the trajectory.
#include <cmath>
#include <cstdio>
#include <string>

#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/units.h"

namespace bridgenav::io {
namespace {

// A JSON string literal (RFC 8259 section 7).
std::string JsonQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

Status WriteGeoJson(const std::string& path, const Trajectory& trajectory,
                    const std::string& name) {
  if (trajectory.size() < 2) {
    return Status::Error(path + ": a GeoJSON LineString needs at least 2 points, got " +
                         std::to_string(trajectory.size()));
  }
  for (size_t k = 0; k < trajectory.size(); ++k) {
    if (!trajectory[k].state.lla.allFinite() || !std::isfinite(trajectory[k].state.t)) {
      return Status::Error(path + ": trajectory point " + std::to_string(k) +
                           " has a non-finite position or time");
    }
  }
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  std::ostream& o = w.stream();
  o << "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\",\n"
    << " \"properties\": {\"name\": " << JsonQuote(name)
    << ", \"source\": " << JsonQuote(SolutionSourceName(trajectory.front().source))
    << ", \"epochs\": " << trajectory.size()
    << ", \"t_start_gps_s\": " << FormatFixed(trajectory.front().state.t, 3)
    << ", \"t_end_gps_s\": " << FormatFixed(trajectory.back().state.t, 3) << "},\n"
    << " \"geometry\": {\"type\": \"LineString\", \"coordinates\": [\n";
  for (size_t k = 0; k < trajectory.size(); ++k) {
    const TrajectoryPoint& p = trajectory[k];
    // 1e-9 deg ~ 0.1 mm, as the KML writer.
    o << "  [" << FormatFixed(RadToDeg(p.state.lla[1]), 9) << ", "
      << FormatFixed(RadToDeg(p.state.lla[0]), 9) << ", " << FormatFixed(p.state.lla[2], 3)
      << "]" << (k + 1 < trajectory.size() ? ",\n" : "\n");
  }
  o << "]}}]}\n";
  return w.Commit();
}

}  // namespace bridgenav::io
