// bridgenav freeins: free-inertial navigation from the reference's initial
// state, printing the horizontal position drift at the GNSS outage times.
// This is the foundation's check that the simulator and the mechanization
// agree (with an ideal IMU) and shows how fast a MEMS IMU drifts (with the
// noisy one). The IMU is streamed through the propagator (core/imu_source.h)
// and the output trajectory is written point by point, so memory does not
// grow with the record.
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/geodesy.h"
#include "core/imu_propagator.h"
#include "core/io/readers.h"
#include "core/outages.h"
#include "core/time.h"
#include "core/trajectory_tools.h"

DEFINE_double(freeins_min_outage_s, 5.0, "Shortest GNSS gap reported as an outage [s]");
DEFINE_double(freeins_output_rate_hz, 0.0,
              "Rate of the --out trajectory [Hz]; 0 = every propagation step (IMU rate)");

namespace bridgenav::apps {
namespace {

// `first` (already read from `rest` to find the start), then the rest.
class FirstAgainImuSource final : public ImuSource {
 public:
  FirstAgainImuSource(const ImuSample& first, ImuSource* rest)
      : first_(first), rest_(rest) {}
  StatusOr<bool> Next(ImuSample* sample) override {
    if (!first_done_) {
      first_done_ = true;
      *sample = first_;
      return true;
    }
    return rest_->Next(sample);
  }

 private:
  ImuSample first_;
  ImuSource* rest_;
  bool first_done_ = false;
};

Status FreeIns() {
  if (FLAGS_imu.empty() || FLAGS_reference.empty()) {
    return Status::Error("--imu and --reference are required");
  }
  if (!(FLAGS_freeins_output_rate_hz >= 0.0)) {
    return Status::Error("--freeins_output_rate_hz: must be >= 0");
  }
  BRIDGENAV_ASSIGN_OR_RETURN(
      const Trajectory ref, io::ReadTrajectoryAnyFormat(FLAGS_reference, FlagInputLog()));
  if (ref.empty()) return Status::Error(FLAGS_reference + ": no epochs");
  std::vector<TimeWindow> outages;
  if (!FLAGS_gnss.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(const GnssData gnss,
                               io::ReadGnssAnyFormat(FLAGS_gnss, FlagInputLog()));
    outages = DetectOutages(gnss, FLAGS_freeins_min_outage_s);
  }
  // Start at the first reference epoch the IMU covers (the first IMU sample
  // integrates over (t - dt, t]), so no interpolation error enters the
  // initial state.
  ImuData held;  // formats other than the project CSV are read whole
  BRIDGENAV_ASSIGN_OR_RETURN(const std::unique_ptr<ImuSource> source,
                             OpenImuFromFlags(&held));
  ImuSample first_sample;
  BRIDGENAV_ASSIGN_OR_RETURN(const bool any, source->Next(&first_sample));
  if (!any) return Status::Error(FLAGS_imu + ": no IMU samples");
  const double imu_start = first_sample.t - first_sample.dt;
  const auto first = std::find_if(ref.begin(), ref.end(), [&](const TrajectoryPoint& p) {
    return p.state.t >= imu_start - 1e-6;
  });
  if (first == ref.end()) return Status::Error("the reference ends before the IMU starts");
  const double t0 = first->state.t;

  // Drift query times: outage bounds, fixed elapsed times, the reference end.
  std::vector<double> times;
  for (const TimeWindow& w : outages) times.insert(times.end(), {w.start, w.end});
  const double elapsed[] = {60.0, 300.0, 600.0};
  for (double dt : elapsed) times.push_back(t0 + dt);
  times.push_back(ref.back().state.t);
  StreamSampler sampler(times);

  io::TrajectoryCsvWriter writer;
  if (!FLAGS_out.empty()) {
    const double interval =
        FLAGS_freeins_output_rate_hz > 0.0 ? 1.0 / FLAGS_freeins_output_rate_hz : 0.0;
    BRIDGENAV_RETURN_IF_ERROR(writer.Open(FLAGS_out, interval));
  }
  VLOG(1) << "free-inertial from " << FormatGpst(t0) << " on " << FLAGS_imu;
  FirstAgainImuSource imu(first_sample, source.get());
  auto on_state = [&](const NavState<double>& x) -> Status {
    sampler.Add(x);
    if (FLAGS_out.empty()) return Status::Ok();
    TrajectoryPoint p;
    p.state = x;
    p.source = SolutionSource::kFreeInertial;
    return writer.Append(p);
  };
  BRIDGENAV_ASSIGN_OR_RETURN(
      const ImuPropagatorStats stats,
      InFile(PropagateFreeInertial(first->state, &imu, on_state), FLAGS_imu));
  if (!sampler.last()) return Status::Error("the IMU ends before the reference starts");

  // Horizontal drift at sample i; at the end, at the last common epoch.
  auto drift = [&](size_t i) {
    const std::optional<NavState<double>>& nav = sampler.samples()[i];
    if (!nav) return kNaN;
    const auto r = InterpolateTrajectory(ref, nav->t, 0.05);
    return r.ok() ? EnuDifference(r->lla, nav->lla).head<2>().norm() : kNaN;
  };
  // Drift over each outage alone: free-inertial again from the reference
  // state at the outage start (the columns above accumulate since t0). One
  // more pass over the IMU per outage; a quiet log, the skips were reported.
  std::vector<double> outage_drift(outages.size(), kNaN);
  for (size_t i = 0; i < outages.size(); ++i) {
    const auto start = InterpolateTrajectory(ref, outages[i].start, 0.0);
    const auto end = InterpolateTrajectory(ref, outages[i].end, 0.0);
    if (!start.ok() || !end.ok() || outages[i].start < t0) continue;
    io::InputLog quiet(FLAGS_strict_input);
    BRIDGENAV_ASSIGN_OR_RETURN(const std::unique_ptr<ImuSource> again,
                               OpenImuFromFlags(&held, &quiet));
    ImuPropagator propagator(*start, again.get());
    BRIDGENAV_ASSIGN_OR_RETURN(const bool reached,
                               InFile(propagator.PropagateTo(outages[i].end), FLAGS_imu));
    if (reached) {
      outage_drift[i] = EnuDifference(end->lla, propagator.state().lla).head<2>().norm();
    }
  }
  if (stats.gaps_bridged > 0) {
    std::printf("IMU gaps bridged at the last rate: %lld (%.3f s in all)\n",
                static_cast<long long>(stats.gaps_bridged), stats.bridged_s);
  }
  std::printf("free-inertial navigation from the true initial state at %s\n",
              FormatGpst(t0).c_str());
  // drift_start_m, drift_end_m: since t0; outage_drift_m: at the outage end,
  // free-inertial from the reference state at the outage start.
  std::printf("%-8s %12s %12s %14s %14s %15s\n", "outage", "start_s", "end_s",
              "drift_start_m", "drift_end_m", "outage_drift_m");
  for (size_t i = 0; i < outages.size(); ++i) {
    std::printf("%-8zu %12.1f %12.1f %14.6f %14.6f %15.6f\n", i + 1,
                outages[i].start - t0, outages[i].end - t0, drift(2 * i),
                drift(2 * i + 1), outage_drift[i]);
  }
  std::printf("%-8s %12s %12s %14s\n", "elapsed", "t_s", "", "drift_m");
  for (size_t k = 0; k < 3; ++k) {
    const size_t i = 2 * outages.size() + k;
    if (sampler.samples()[i]) {
      std::printf("%-8s %12.1f %12s %14.6f\n", "", elapsed[k], "", drift(i));
    }
  }
  const size_t end_index = times.size() - 1;
  double end_t = ref.back().state.t, end_drift = drift(end_index);
  if (!sampler.samples()[end_index]) {  // the IMU ends first
    end_t = sampler.last()->t;
    const auto r = InterpolateTrajectory(ref, end_t, 0.05);
    end_drift = r.ok() ? EnuDifference(r->lla, sampler.last()->lla).head<2>().norm() : kNaN;
  }
  std::printf("%-8s %12.1f %12s %14.6f\n", "end", end_t - t0, "", end_drift);
  if (!FLAGS_out.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(writer.Commit());
    std::printf("trajectory written to %s (%lld epochs)\n", FLAGS_out.c_str(),
                static_cast<long long>(writer.written()));
  }
  return Status::Ok();
}

int RunFreeIns() { return ExitCode("freeins", FreeIns()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "freeins",
    "free-inertial navigation from the reference's initial state; drift at outages",
    "bridgenav freeins --imu imu.csv [--format F ...] --reference reference.csv [--gnss "
    "gnss.csv] [--out traj.csv]"
    " [--freeins_output_rate_hz HZ]",
    "cmd_freeins.cc",
    &RunFreeIns,
    {BRIDGENAV_IMU_INPUT_FLAGS, "gnss", "reference", "out"}});

}  // namespace
}  // namespace bridgenav::apps
