// Outage oracle (a diagnostic, not a benchmark): how much of a solution's
// error over each GNSS outage of a simulated drive comes from its state at
// the outage start, and how much is the drift of the inertial noise itself,
// which no causal filter can remove.
//
//   build/bench/outage_oracle [--scenario downtown] [--seeds 1-5] [--solution fs]
//
// Per seed the drive is simulated as `bridgenav compare` does
// (compare::SimulateDrive, the built-in micro-iBB-like IMU and u-blox-7-like
// GNSS, true noise model, static alignment) and the solution is run through
// RunNavigation. At the last accepted GNSS epoch before each outage the
// filter's state (total biases) is taken and the IMU is integrated free-
// inertially to the outage end from:
//   filter      the filter's state (what the filter itself does, without the
//               1GMP decay and the SOEKF mean feedback);
//   true-nav    the true position, velocity and attitude, the filter's biases;
//   true-bias   the filter's position, velocity and attitude, the true total
//               IMU bias at the outage start (turn-on + both coloured terms);
//   oracle-hold the true state and the true bias at the start, held constant;
//   oracle      the true state, and the IMU corrected by the best causal
//               prediction of the bias from its true value at the start: the
//               turn-on bias plus each coloured term decaying with its own
//               correlation time (the conditional mean of a 1GMP). What no
//               causal filter can beat on average;
//   white-only  the true state, the IMU corrected by the true bias history:
//               the drift of the white noise (and quantisation) alone;
//   oracle-acf  as `oracle`, but knowing only the coloured total at the start,
//               not its split: the total predicted by its normalised
//               two-exponential ACF (s1^2 e^{-t/T1} + s2^2 e^{-t/T2}) /
//               (s1^2 + s2^2). What a filter with both components as states
//               could reach if the GNSS before the outage told it the total
//               exactly and nothing about the split.
// Printed: the horizontal RMSE over the outage [m] of the solution itself and
// of each start, and the errors at the start (horizontal velocity [m/s],
// tilt and heading [deg], horizontal and vertical gyro bias [deg/h],
// horizontal accelerometer bias [mg]).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "core/geodesy.h"
#include "core/imu_propagator.h"
#include "core/imu_source.h"
#include "core/run_config.h"
#include "core/sensor_setup.h"
#include "core/units.h"
#include "filters/navigation.h"
#include "sim/imu_error_model.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"

namespace bridgenav {
namespace {

struct Args {
  std::string scenario = "downtown";
  int seed_first = 1, seed_last = 5;
  std::string solution = "fs";
};

bool ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](const char* flag) -> const char* {
      if (s == flag && i + 1 < argc) return argv[++i];
      return nullptr;
    };
    if (const char* v = value("--scenario")) {
      a->scenario = v;
    } else if (const char* v = value("--seeds")) {
      if (std::sscanf(v, "%d-%d", &a->seed_first, &a->seed_last) != 2) {
        a->seed_first = a->seed_last = std::atoi(v);
      }
    } else if (const char* v = value("--solution")) {
      a->solution = v;
    } else {
      std::fprintf(stderr, "usage: outage_oracle [--scenario S] [--seeds A-B] [--solution fs]\n");
      return false;
    }
  }
  return a->seed_first >= 1 && a->seed_last >= a->seed_first;
}

// Small-angle attitude error of `est` against `truth`, navigation frame (ENU).
Eigen::Vector3d AttitudeError(const NavState<double>& est, const NavState<double>& truth) {
  const Eigen::AngleAxisd aa(truth.q_nb * est.q_nb.conjugate());
  return aa.angle() * aa.axis();
}

// Free-inertial from `x0` over the IMU samples after x0.t up to t_end; the
// horizontal RMSE against the truth at the samples' times (every 10th).
// `bias_history` subtracts the true bias of every sample instead; with
// `predict` the prediction from the sample at x0.t (k0) of the profile's
// correlation times.
StatusOr<double> FreeInertialRmse(const NavState<double>& x0, double t_end,
                                  const std::vector<ImuSample>& imu,
                                  const sim::SimulatedTruth& truth,
                                  const sim::ImuErrorComponents* bias_history,
                                  const sim::ImuErrorProfile* predict = nullptr, size_t k0 = 0,
                                  bool total_only = false) {
  std::vector<ImuSample> seg;
  for (size_t k = 0; k < imu.size(); ++k) {
    if (imu[k].t <= x0.t + 1e-9) continue;
    if (imu[k].t > t_end + 1e-9) break;
    ImuSample s = imu[k];
    // The bias the IMU is corrected by (zero without a history).
    Eigen::Vector3d bg = Eigen::Vector3d::Zero(), ba = Eigen::Vector3d::Zero();
    if (bias_history && predict) {
      const sim::ImuErrorComponents& c = *bias_history;
      const double dt = imu[k].t - imu[k0].t;
      auto decay = [dt](const Eigen::Vector3d& tc) {
        return Eigen::Vector3d((-dt / tc.array()).exp());
      };
      // The coloured total's conditional mean given only its value at k0:
      // the normalised two-exponential ACF, rho = (s1^2 e1 + s2^2 e2) / (s1^2 + s2^2).
      auto rho = [&decay](const sim::TriadErrorParams& p) {
        const Eigen::Array3d v1 = p.gm_sigma.array().square(), v2 = p.gm2_sigma.array().square();
        return Eigen::Vector3d((v1 * decay(p.gm_tc_s).array() + v2 * decay(p.gm2_tc_s).array()) /
                               (v1 + v2));
      };
      if (total_only) {
        bg = c.gyro_turn_on + (c.gyro_gm[k0] + c.gyro_gm2[k0]).cwiseProduct(rho(predict->gyro));
        ba = c.accel_turn_on +
             (c.accel_gm[k0] + c.accel_gm2[k0]).cwiseProduct(rho(predict->accel));
      } else {
        bg = c.gyro_turn_on + c.gyro_gm[k0].cwiseProduct(decay(predict->gyro.gm_tc_s)) +
             c.gyro_gm2[k0].cwiseProduct(decay(predict->gyro.gm2_tc_s));
        ba = c.accel_turn_on + c.accel_gm[k0].cwiseProduct(decay(predict->accel.gm_tc_s)) +
             c.accel_gm2[k0].cwiseProduct(decay(predict->accel.gm2_tc_s));
      }
    } else if (bias_history) {
      const sim::ImuErrorComponents& c = *bias_history;
      bg = c.gyro_turn_on + c.gyro_gm[k] + c.gyro_gm2[k];
      ba = c.accel_turn_on + c.accel_gm[k] + c.accel_gm2[k];
    }
    s.dtheta -= bg * s.dt;
    s.dvel -= ba * s.dt;
    seg.push_back(s);
  }
  VectorImuSource source(seg);
  ImuPropagator p(x0, &source);
  double sum = 0.0;
  int n = 0, step = 0;
  while (true) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, p.Step());
    if (!more) break;
    if (++step % 20 != 0) continue;
    const NavState<double> t = truth.Interpolate(p.state().t);
    sum += EnuDifference(t.lla, p.state().lla).head<2>().squaredNorm();
    ++n;
  }
  if (n == 0) return Status::Error("no IMU sample in the outage");
  return std::sqrt(sum / n);
}

Status Run(const Args& a) {
  BRIDGENAV_ASSIGN_OR_RETURN(const sim::Scenario scenario,
                             sim::ScenarioByName(a.scenario, 0.0, 0.0, "--scenario"));
  compare::SimulationSetup setup(scenario);
  RunConfig config;
  config.constraints.enabled = "none";  // the unconstrained filter's outages
  if (a.solution == "fs") {
    config.filter.solution = Solution::kFs;
  } else if (a.solution == "soekf-gm") {
    config.filter.solution = Solution::kSoekfGm;
  } else if (a.solution == "ekf") {
    config.filter.solution = Solution::kEkf;
  } else if (a.solution == "ekf-rw") {
    config.filter.solution = Solution::kEkfRw;
  } else {
    return Status::Error("--solution: fs, soekf-gm, ekf or ekf-rw");
  }
  config = compare::SimulationRunConfig(config, setup);
  const std::vector<TimeWindow> outages = scenario.AbsoluteOutages();
  const char* kRows[] = {"solution", "filter",  "true-nav",  "true-bias",
                         "oracle-hold", "oracle", "white-only", "oracle-acf"};
  constexpr int kNumRows = 8;
  std::vector<std::vector<double>> sums(kNumRows, std::vector<double>(outages.size(), 0.0));
  int seeds = 0;
  for (int seed = a.seed_first; seed <= a.seed_last; ++seed) {
    const sim::SimulationResult r = sim::RunSimulation(
        setup.scenario, setup.imu_profile, setup.gnss_profile, seed, true);
    const ImuNoiseModel noise = sim::TrueNoiseModel(setup.imu_profile);
    BRIDGENAV_ASSIGN_OR_RETURN(filters::NavigationOptions nav,
                               filters::NavigationOptionsFromConfig(config, noise));
    nav.output_interval_s = 0.0;
    Trajectory traj;
    const GnssData& gnss = r.gnss.data;
    VectorImuSource imu(r.imu);
    // The state after an update is the next output (same time).
    std::vector<double> fix_t;
    nav.on_gnss_epoch = [&](const filters::GnssEpochRecord& rec) {
      if (rec.report->accepted || rec.report->reset) fix_t.push_back(rec.sample->t);
      return Status::Ok();
    };
    BRIDGENAV_RETURN_IF_ERROR(
        filters::RunNavigation(nav, &imu, gnss.samples, nullptr,
                               [&](const TrajectoryPoint& p) {
                                 traj.push_back(p);
                                 return Status::Ok();
                               })
            .status());
    std::printf("seed %d\n", seed);
    std::printf("%-3s %8s %8s %8s %9s %11s %8s %10s %10s | %6s %6s %6s %7s %7s %6s\n", "#",
                kRows[0], kRows[1], kRows[2], kRows[3], kRows[4], kRows[5], kRows[6], kRows[7],
                "dv_h",
                "tilt", "head", "dbg_h", "dbg_u", "dba_h");
    for (size_t i = 0; i < outages.size(); ++i) {
      const TimeWindow& w = outages[i];
      // Last accepted epoch before the outage and the filter state there.
      double t_s = -1.0;
      for (double t : fix_t) {
        if (t <= w.start + 1e-6) t_s = t;
      }
      if (t_s < 0.0) return Status::Error("no accepted fix before outage " + w.label);
      NavState<double> xf;
      bool found = false;
      double sol_sum = 0.0;
      int sol_n = 0;
      for (const TrajectoryPoint& p : traj) {
        if (!found && std::abs(p.state.t - t_s) < 1e-6) {
          xf = p.state;  // the output after the update at t_s
          found = true;
        }
        if (p.state.t > t_s + 1e-6 && p.state.t <= w.end + 1e-6) {
          if (static_cast<int>(std::lround(p.state.t * 200.0)) % 20 != 0) continue;
          const NavState<double> t = r.truth.Interpolate(p.state.t);
          sol_sum += EnuDifference(t.lla, p.state.lla).head<2>().squaredNorm();
          ++sol_n;
        }
      }
      if (!found) return Status::Error("no output at the last fix");
      // The output after the update comes last among those at t_s.
      for (const TrajectoryPoint& p : traj) {
        if (std::abs(p.state.t - t_s) < 1e-6) xf = p.state;
      }
      const NavState<double> xt = r.truth.Interpolate(t_s);
      // The true total bias at t_s (sample index of t_s).
      size_t k = 0;
      while (k + 1 < r.imu.size() && r.imu[k].t < t_s - 1e-9) ++k;
      const sim::ImuErrorComponents& c = r.imu_errors;
      const Eigen::Vector3d bg = c.gyro_turn_on + c.gyro_gm[k] + c.gyro_gm2[k];
      const Eigen::Vector3d ba = c.accel_turn_on + c.accel_gm[k] + c.accel_gm2[k];

      NavState<double> true_nav = xt;
      true_nav.bg = xf.bg;
      true_nav.ba = xf.ba;
      NavState<double> true_bias = xf;
      true_bias.bg = bg;
      true_bias.ba = ba;
      NavState<double> oracle = xt;
      oracle.bg = bg;
      oracle.ba = ba;
      NavState<double> bare = xt;
      bare.bg.setZero();
      bare.ba.setZero();
      double rmse[kNumRows];
      rmse[0] = std::sqrt(sol_sum / std::max(sol_n, 1));
      const NavState<double>* starts[] = {&xf, &true_nav, &true_bias, &oracle};
      for (int j = 0; j < 4; ++j) {
        BRIDGENAV_ASSIGN_OR_RETURN(rmse[j + 1],
                                   FreeInertialRmse(*starts[j], w.end, r.imu, r.truth, nullptr));
      }
      BRIDGENAV_ASSIGN_OR_RETURN(rmse[5], FreeInertialRmse(bare, w.end, r.imu, r.truth,
                                                           &r.imu_errors, &setup.imu_profile, k));
      BRIDGENAV_ASSIGN_OR_RETURN(rmse[6],
                                 FreeInertialRmse(bare, w.end, r.imu, r.truth, &r.imu_errors));
      BRIDGENAV_ASSIGN_OR_RETURN(rmse[7], FreeInertialRmse(bare, w.end, r.imu, r.truth,
                                                           &r.imu_errors, &setup.imu_profile, k,
                                                           /*total_only=*/true));
      for (int j = 0; j < kNumRows; ++j) sums[j][i] += rmse[j];
      const Eigen::Vector3d att = AttitudeError(xf, xt) * kRadToDeg;
      const Eigen::Vector3d dbg_n = xf.q_nb * (xf.bg - bg) * kRadToDeg * 3600.0;
      const Eigen::Vector3d dba_n = xf.q_nb * (xf.ba - ba) / kStandardGravity * 1e3;
      std::printf(
          "%-3zu %8.1f %8.1f %8.1f %9.1f %11.1f %8.1f %10.1f %10.1f | %6.3f %6.3f %6.2f %7.2f "
          "%7.2f %6.2f\n",
          i + 1, rmse[0], rmse[1], rmse[2], rmse[3], rmse[4], rmse[5], rmse[6], rmse[7],
                  (xf.v_n - xt.v_n).head<2>().norm(), att.head<2>().norm(), att[2],
                  dbg_n.head<2>().norm(), dbg_n[2], dba_n.head<2>().norm());
    }
    ++seeds;
  }
  std::printf("mean over %d seeds, horizontal RMSE per outage [m]\n", seeds);
  std::printf("%-11s", "start");
  for (size_t i = 0; i < outages.size(); ++i) std::printf(" %9zu", i + 1);
  std::printf("\n");
  for (int j = 0; j < kNumRows; ++j) {
    std::printf("%-11s", kRows[j]);
    for (size_t i = 0; i < outages.size(); ++i) std::printf(" %9.1f", sums[j][i] / seeds);
    std::printf("\n");
  }
  return Status::Ok();
}

}  // namespace
}  // namespace bridgenav

int main(int argc, char** argv) {
  bridgenav::Args args;
  if (!bridgenav::ParseArgs(argc, argv, &args)) return 2;
  const bridgenav::Status s = bridgenav::Run(args);
  if (!s.ok()) {
    std::fprintf(stderr, "outage_oracle: %s\n", s.message().c_str());
    return 1;
  }
  return 0;
}
