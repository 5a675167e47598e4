// bridgenav freeins: free-inertial navigation from the reference's initial
// state, printing the horizontal position drift at the GNSS outage times.
// This is the foundation's check that the simulator and the mechanization
// agree (with an ideal IMU) and shows how fast a MEMS IMU drifts (with the
// noisy one).
#include <algorithm>
#include <cstdio>
#include <iostream>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/geodesy.h"
#include "core/io/readers.h"
#include "core/outages.h"
#include "core/time.h"
#include "core/trajectory_tools.h"

DEFINE_double(freeins_min_outage_s, 5.0, "Shortest GNSS gap reported as an outage [s]");

namespace bridgenav::apps {
namespace {

double DriftAt(const Trajectory& nav, const Trajectory& ref, double t) {
  auto a = InterpolateTrajectory(nav, t, 0.05);
  auto b = InterpolateTrajectory(ref, t, 0.05);
  if (!a.ok() || !b.ok()) return kNaN;
  return EnuDifference(b->lla, a->lla).head<2>().norm();
}

int RunFreeIns() {
  if (FLAGS_imu.empty() || FLAGS_reference.empty()) {
    return Fail("freeins", Status::Error("--imu and --reference are required"));
  }
  auto imu = io::ReadImuCsv(FLAGS_imu);
  if (!imu.ok()) return Fail("freeins", imu.status());
  auto ref = io::ReadTrajectoryAnyFormat(FLAGS_reference);
  if (!ref.ok()) return Fail("freeins", ref.status());
  if (imu->samples.empty() || ref->empty()) return Fail("freeins", Status::Error("no data"));
  std::vector<TimeWindow> outages;
  if (!FLAGS_gnss.empty()) {
    auto gnss = io::ReadGnssAnyFormat(FLAGS_gnss);
    if (!gnss.ok()) return Fail("freeins", gnss.status());
    outages = DetectOutages(*gnss, FLAGS_freeins_min_outage_s);
  }
  // Start at the first reference epoch the IMU covers (the first IMU sample
  // integrates over (t - dt, t]), so no interpolation error enters the
  // initial state.
  const double imu_start = imu->samples.front().t - imu->samples.front().dt;
  auto first = std::find_if(ref->begin(), ref->end(), [&](const TrajectoryPoint& p) {
    return p.state.t >= imu_start - 1e-6;
  });
  if (first == ref->end()) return Fail("freeins", Status::Error("the reference ends before the IMU starts"));
  const double t0 = first->state.t;
  LOG(INFO) << "free-inertial from " << FormatGpst(t0) << " over "
            << imu->samples.size() << " IMU samples";
  ImuPropagatorStats prop;
  auto run = RunFreeInertial(first->state, imu->samples, &prop);
  if (!run.ok()) return Fail("freeins", run.status().WithContext(FLAGS_imu));
  const Trajectory& nav = *run;
  if (nav.empty()) return Fail("freeins", Status::Error("the IMU ends before the reference starts"));
  if (prop.gaps_bridged > 0) {
    std::printf("IMU gaps bridged at the last rate: %lld (%.3f s in all)\n",
                static_cast<long long>(prop.gaps_bridged), prop.bridged_s);
  }

  std::printf("free-inertial navigation from the true initial state at %s\n",
              FormatGpst(t0).c_str());
  std::printf("%-8s %12s %12s %14s %14s\n", "outage", "start_s", "end_s",
              "drift_start_m", "drift_end_m");
  for (size_t i = 0; i < outages.size(); ++i) {
    std::printf("%-8zu %12.1f %12.1f %14.6f %14.6f\n", i + 1, outages[i].start - t0,
                outages[i].end - t0, DriftAt(nav, *ref, outages[i].start),
                DriftAt(nav, *ref, outages[i].end));
  }
  std::printf("%-8s %12s %12s %14s\n", "elapsed", "t_s", "", "drift_m");
  for (double dt : {60.0, 300.0, 600.0}) {
    if (t0 + dt <= nav.back().state.t) {
      std::printf("%-8s %12.1f %12s %14.6f\n", "", dt, "", DriftAt(nav, *ref, t0 + dt));
    }
  }
  std::printf("%-8s %12.1f %12s %14.6f\n", "end", nav.back().state.t - t0, "",
              DriftAt(nav, *ref, nav.back().state.t));
  if (!FLAGS_out.empty()) {
    const Status s = io::WriteTrajectoryCsv(FLAGS_out, nav);
    if (!s.ok()) return Fail("freeins", s);
    std::printf("trajectory written to %s\n", FLAGS_out.c_str());
  }
  return 0;
}

BRIDGENAV_SUBCOMMAND(Subcommand{
    "freeins",
    "free-inertial navigation from the reference's initial state; drift at outages",
    "bridgenav freeins --imu imu.csv --reference reference.csv [--gnss gnss.csv] [--out traj.csv]",
    "cmd_freeins.cc", &RunFreeIns, {"imu", "gnss", "reference", "out"}});

}  // namespace
}  // namespace bridgenav::apps
