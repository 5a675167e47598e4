#include "compare/compare.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/imu_source.h"
#include "core/io/imu_input.h"
#include "core/io/readers.h"
#include "core/outages.h"
#include "core/sensor_setup.h"
#include "estimation/smoothed_navigation.h"
#include "filters/navigation.h"
#include "sim/outages.h"
#include "sim/random.h"
#include "sim/simulation.h"
#include "sim/truth.h"

namespace bridgenav::compare {
namespace {

using identification::IdentMethod;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Runs body(i) for i in [0, n) on `threads` threads (the calling thread
// included); each i exactly once.
template <typename Body>
void ParallelFor(int n, int threads, const Body& body) {
  std::atomic<int> next{0};
  auto work = [&]() {
    for (int i = next++; i < n; i = next++) body(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

// One solution on the drive: navigation into memory, alignment, metrics.
StatusOr<evaluation::EvaluationReport> NavigateAndEvaluate(
    const DriveData& drive, const RunConfig& config, const ImuNoiseModel& noise,
    const CompareOptions& options, std::vector<SmootherWindowRow>* windows) {
  BRIDGENAV_ASSIGN_OR_RETURN(filters::NavigationOptions nav,
                             filters::NavigationOptionsFromConfig(config, noise));
  if (nav.constraints.odo) {
    if (drive.odometer.empty()) {
      return Status::Error("no odometer data for the odo constraint (compare --odometer)");
    }
    nav.odometer = &drive.odometer;
  }
  estimation::SmoothedNavigationOptions smoothed =
      estimation::SmoothedOptionsFromConfig(config, nav);
  smoothed.on_window = [windows](const estimation::WindowResult& w) {
    SmootherWindowRow row;
    row.t0 = w.t0;
    row.t_end = w.t_end;
    row.ok = w.ok;
    row.reason = w.reason;
    row.beta_identified = w.beta_identified;
    row.beta_refined = w.beta_refined;
    row.sigma_identified = w.sigma_identified;
    row.sigma_refined = w.sigma_refined;
    windows->push_back(row);
    return Status::Ok();
  };
  const SensorSetup sensor = MakeSensorSetup(config.sensor);
  VectorImuSource raw(drive.imu);
  MountedImuSource imu(&raw, sensor.C_bs, sensor.imu_time_offset_s);
  Trajectory trajectory;
  BRIDGENAV_RETURN_IF_ERROR(
      estimation::RunSmoothedNavigation(smoothed, &imu, drive.gnss, &drive.reference,
                                        [&trajectory](const TrajectoryPoint& p) {
                                          trajectory.push_back(p);
                                          return Status::Ok();
                                        })
          .status());
  BRIDGENAV_ASSIGN_OR_RETURN(
      const evaluation::Alignment alignment,
      evaluation::AlignToReference(trajectory, drive.reference, options.alignment));
  if (alignment.epochs.empty())
    return Status::Error("no epoch inside the reference's time span");
  return evaluation::Evaluate(alignment, drive.outages, options.metrics);
}

}  // namespace

const std::vector<SolutionSpec>& AllSolutions() {
  static const std::vector<SolutionSpec> kAll = [] {
    std::vector<SolutionSpec> v;
    auto identified = [&v](const std::string& id, const std::string& name, Solution s,
                           IdentMethod m, int lod) {
      v.push_back({id, name, s, NoiseSource::kIdentified, m, lod});
    };
    identified("soekf", kBaselineName, Solution::kSoekf, IdentMethod::kMl, 0);
    for (const int lod : {2, 6}) {
      identified("fs-acf" + std::to_string(lod), "FS(ACF" + std::to_string(lod) + ")",
                 Solution::kFs, IdentMethod::kAcf, lod);
    }
    struct Ar {
      IdentMethod method;
      const char* token;  // id part
      const char* label;  // name part
    };
    constexpr Ar kAr[] = {{IdentMethod::kModifiedCovariance, "mcov", "MCOV"},
                          {IdentMethod::kYuleWalker, "yw", "YW"},
                          {IdentMethod::kBurg, "burg", "BURG"}};
    for (const Ar& a : kAr) {
      for (const int lod : {2, 6, 8}) {
        identified(std::string("fs-") + a.token + std::to_string(lod),
                   std::string("FS(") + a.label + "-ARP" + std::to_string(lod) + ")",
                   Solution::kFs, a.method, lod);
      }
    }
    identified("fs-ml", "FS(ML)", Solution::kFs, IdentMethod::kMl, 0);
    auto truth = [&v](const std::string& id, const std::string& name, Solution s) {
      v.push_back({id, name, s, NoiseSource::kTrue, IdentMethod::kMl, 0});
    };
    truth("soekf-gm-true", "SOEKF-GM(true)", Solution::kSoekfGm);
    truth("ekf-true", "EKF(true)", Solution::kEkf);
    truth("ekf-rw-true", "EKF-RW(true)", Solution::kEkfRw);
    truth("fs-true", "FS(true)", Solution::kFs);
    // Derived rows: copies of a filter row with the land-vehicle constraints
    // ("+nhc+zupt+zaru", "+nhc+zupt+zaru+odo") and/or another backend
    // ("+smoother", "+full").
    auto derive = [&v](const std::string& id, Backend b, const std::string& constraints) {
      for (size_t k = 0; k < v.size(); ++k) {
        if (v[k].id != id) continue;
        SolutionSpec s = v[k];
        std::string suffix;
        if (!constraints.empty()) {
          s.constraints = constraints;
          suffix = "+" + constraints;
          std::replace(suffix.begin(), suffix.end(), ',', '+');
        }
        if (b == Backend::kOutageSmoother) suffix += "+smoother";
        if (b == Backend::kFullSmoother) suffix += "+full";
        if (b == Backend::kRts) suffix += "+rts";
        s.id += suffix;
        s.name += suffix;
        s.backend = b;
        v.push_back(s);
        return;
      }
    };
    for (const char* id : {"fs-burg6", "fs-ml", "fs-true", "soekf-gm-true", "ekf-rw-true"}) {
      derive(id, Backend::kOutageSmoother, "");
    }
    for (const char* id : {"fs-ml", "fs-true"}) derive(id, Backend::kFullSmoother, "");
    // Constrained rows (issue 11); the paper's rows above stay unconstrained.
    // The +odo rows need an odometer (simulated drives have one).
    for (const char* list : {"nhc,zupt,zaru", "nhc,zupt,zaru,odo"}) {
      for (const char* id : {"fs-ml", "fs-true", "ekf-rw-true"}) {
        derive(id, Backend::kFilter, list);
      }
      for (const char* id : {"fs-ml", "fs-true"}) derive(id, Backend::kOutageSmoother, list);
    }
    // The RTS baseline of the smoothers (filters/rts_smoother.h), and the
    // offline refinement of the filter it compares best with.
    for (const char* id : {"fs-burg6", "fs-ml", "fs-true", "ekf-rw-true"}) {
      derive(id, Backend::kRts, "");
    }
    derive("ekf-rw-true", Backend::kFullSmoother, "");
    // The true model with both coloured components, the second as filter
    // states (filter.second_gm_states).
    v.push_back({"fs-true2", "FS(true, 2 GM)", Solution::kFs, NoiseSource::kTrueTwoComponents,
                 IdentMethod::kMl, 0});
    v.push_back({"ekf-true2", "EKF(true, 2 GM)", Solution::kEkf,
                 NoiseSource::kTrueTwoComponents, IdentMethod::kMl, 0});
    // ml with the two-component fit (BIC per axis).
    SolutionSpec ml2{"fs-ml2", "FS(ML, 2 GM)", Solution::kFs, NoiseSource::kIdentified,
                     IdentMethod::kMl, 0};
    ml2.two_components = true;
    v.push_back(ml2);
    return v;
  }();
  return kAll;
}

StatusOr<std::vector<SolutionSpec>> ParseSolutionList(const std::string& list,
                                                      const std::string& field) {
  const std::vector<SolutionSpec>& all = AllSolutions();
  if (Lower(list) == "all") return all;
  std::vector<bool> chosen(all.size(), false);
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    std::string token = list.substr(start, comma - start);
    token.erase(0, token.find_first_not_of(" \t"));
    token.erase(token.find_last_not_of(" \t") + 1);
    start = comma + 1;
    size_t k = 0;
    while (k < all.size() && Lower(all[k].id) != Lower(token) &&
           Lower(all[k].name) != Lower(token)) {
      ++k;
    }
    if (k == all.size()) {
      std::string known;
      for (const SolutionSpec& s : all) known += (known.empty() ? "" : ", ") + s.id;
      return identification::FieldError(
          field,
          "unknown solution '" + token + "' (expected all or some of " + known + ")");
    }
    if (chosen[k])
      return identification::FieldError(field, "'" + token + "' given twice");
    chosen[k] = true;
  }
  std::vector<SolutionSpec> out;
  for (size_t k = 0; k < all.size(); ++k) {
    if (chosen[k]) out.push_back(all[k]);
  }
  return out;
}

std::string NoiseModelsCsv(
    const std::vector<SolutionSpec>& solutions, const std::vector<int>& seeds,
    const std::vector<std::vector<std::optional<ImuNoiseModel>>>& models) {
  std::string out =
      "seed,solution,sensor,axis,white_noise_density,gm_sigma,gm_beta_per_s,method,lod\n";
  char buf[96];
  auto number = [&buf](double v) {
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    return std::string(buf);
  };
  for (size_t i = 0; i < models.size(); ++i) {
    const std::string seed = i < seeds.size() ? std::to_string(seeds[i]) : "";
    for (size_t k = 0; k < solutions.size() && k < models[i].size(); ++k) {
      if (!models[i][k]) continue;
      for (const auto& [sensor, axes] : {std::pair{"gyro", &models[i][k]->gyro},
                                         std::pair{"accel", &models[i][k]->accel}}) {
        for (int a = 0; a < 3; ++a) {
          const AxisNoiseModel& m = (*axes)[a];
          out += seed + "," + solutions[k].id + "," + sensor + "," + "xyz"[a] + "," +
                 number(m.white_noise_density) + "," + number(m.gm_sigma) + "," +
                 number(m.gm_beta_per_s) + "," + m.method + "," + std::to_string(m.lod) +
                 "\n";
        }
      }
    }
  }
  return out;
}

std::string SmootherWindowsCsv(const std::vector<SolutionSpec>& solutions,
                               const std::vector<int>& seeds,
                               const std::vector<std::vector<std::vector<SmootherWindowRow>>>& w,
                               const std::optional<ImuNoiseModel>& true_noise) {
  std::string out =
      "seed,solution,window,t0_s,t_end_s,status,sensor,axis,beta_identified,beta_refined,"
      "beta_true,sigma_identified,sigma_refined,sigma_true\n";
  auto num = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.9g", v);
    return std::string(buf);
  };
  for (size_t k = 0; k < seeds.size() && k < w.size(); ++k) {
    for (size_t i = 0; i < solutions.size() && i < w[k].size(); ++i) {
      for (size_t j = 0; j < w[k][i].size(); ++j) {
        const SmootherWindowRow& r = w[k][i][j];
        for (int a = 0; a < 6; ++a) {
          double beta_true = std::nan(""), sigma_true = std::nan("");
          if (true_noise) {
            const AxisNoiseModel& m = a < 3 ? true_noise->gyro[a] : true_noise->accel[a - 3];
            beta_true = m.gm_beta_per_s;
            sigma_true = m.gm_sigma;
          }
          char t0[32], t1[32];
          std::snprintf(t0, sizeof(t0), "%.3f", r.t0);
          std::snprintf(t1, sizeof(t1), "%.3f", r.t_end);
          out += std::to_string(seeds[k]) + "," + solutions[i].name + "," + std::to_string(j) +
                 "," + t0 + "," + t1 + "," + (r.ok ? "smoother" : "filter-fallback") + "," +
                 (a < 3 ? "gyro" : "accel") + "," + "xyz"[a % 3] + "," +
                 num(r.beta_identified[a]) + "," + num(r.beta_refined[a]) + "," +
                 num(beta_true) + "," + num(r.sigma_identified[a]) + "," +
                 num(r.sigma_refined[a]) + "," + num(sigma_true) + "\n";
        }
      }
    }
  }
  return out;
}

namespace {

// Median of the finite values; NaN when there are none.
double FiniteMedian(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }),
          v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string BetaCell(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

}  // namespace

std::string SmootherBetaMarkdown(const std::vector<SolutionSpec>& solutions,
                                 const std::vector<std::vector<std::vector<SmootherWindowRow>>>& w,
                                 const std::optional<ImuNoiseModel>& true_noise) {
  std::string out;
  for (size_t i = 0; i < solutions.size(); ++i) {
    size_t n_windows = 0;
    for (const auto& seed : w) {
      if (i < seed.size()) n_windows = std::max(n_windows, seed[i].size());
    }
    if (n_windows == 0) continue;
    // Per axis: true, identified, then each window's refined median.
    std::vector<std::vector<double>> cells(6);
    bool any_refined = false;
    for (int a = 0; a < 6; ++a) {
      std::vector<double> identified;
      std::vector<std::vector<double>> refined(n_windows);
      for (const auto& seed : w) {
        if (i >= seed.size()) continue;
        for (size_t j = 0; j < seed[i].size(); ++j) {
          const SmootherWindowRow& r = seed[i][j];
          if (j == 0) identified.push_back(r.beta_identified[a]);
          if (r.ok) refined[j].push_back(r.beta_refined[a]);
        }
      }
      cells[a].push_back(true_noise ? (a < 3 ? true_noise->gyro[a] : true_noise->accel[a - 3])
                                          .gm_beta_per_s
                                    : std::nan(""));
      cells[a].push_back(FiniteMedian(identified));
      for (const std::vector<double>& v : refined) {
        cells[a].push_back(FiniteMedian(v));
        any_refined = any_refined || std::isfinite(cells[a].back());
      }
    }
    if (out.empty()) {
      out = "### Refined 1GMP beta per smoother window [1/s]\n\nMedians over the seeds of the "
            "windows that were smoothed; window k is outage k unless outages joined "
            "(smoother_windows.csv has every window).\n";
    }
    if (!any_refined) {
      out += "\n" + solutions[i].name +
             ": no refined beta (random-walk or constant biases, or no window smoothed).\n";
      continue;
    }
    out += "\n" + solutions[i].name + "\n\n| axis | true | identified |";
    std::string rule = "|---|---:|---:|";
    for (size_t j = 0; j < n_windows; ++j) {
      out += " window " + std::to_string(j + 1) + " |";
      rule += "---:|";
    }
    out += "\n" + rule + "\n";
    for (int a = 0; a < 6; ++a) {
      out += std::string("| ") + (a < 3 ? "gyro " : "accel ") + "xyz"[a % 3] + " |";
      for (double v : cells[a]) out += " " + BetaCell(v) + " |";
      out += "\n";
    }
  }
  return out;
}

std::string SmootherRatioMarkdown(const std::vector<SolutionSpec>& solutions,
                                  const std::vector<evaluation::SolutionRuns>& runs,
                                  const std::vector<int>& seeds) {
  auto same_filter = [](const SolutionSpec& a, const SolutionSpec& b) {
    return a.solution == b.solution && a.noise == b.noise && a.method == b.method &&
           a.lod == b.lod && a.constraints == b.constraints;
  };
  std::string rows;
  for (size_t i = 0; i < solutions.size() && i < runs.size(); ++i) {
    if (solutions[i].backend == Backend::kFilter) continue;
    size_t f = 0;
    while (f < solutions.size() &&
           !(solutions[f].backend == Backend::kFilter && same_filter(solutions[f], solutions[i]))) {
      ++f;
    }
    if (f == solutions.size() || f >= runs.size()) continue;
    int count = 0, above_04 = 0, above_1 = 0;
    double log_sum = 0.0, worst = -1.0;
    std::string worst_at;
    const size_t n_runs = std::min(runs[i].runs.size(), runs[f].runs.size());
    for (size_t k = 0; k < n_runs; ++k) {
      const evaluation::SolutionRun& a = runs[i].runs[k];
      const evaluation::SolutionRun& b = runs[f].runs[k];
      if (!a.ok || !b.ok) continue;
      const size_t n_out = std::min(a.report.outages.size(), b.report.outages.size());
      for (size_t j = 0; j < n_out; ++j) {
        const double num = a.report.outages[j][evaluation::kRmseH];
        const double den = b.report.outages[j][evaluation::kRmseH];
        if (!std::isfinite(num) || !std::isfinite(den) || !(den > 0.0) || !(num > 0.0)) continue;
        const double r = num / den;
        ++count;
        log_sum += std::log(r);
        above_04 += r > 0.4;
        above_1 += r > 1.0;
        if (r > worst) {
          worst = r;
          worst_at = (k < seeds.size() ? "seed " + std::to_string(seeds[k]) : std::string("drive")) +
                     " #" + std::to_string(j + 1);
        }
      }
    }
    char line[256];
    if (count == 0) {
      std::snprintf(line, sizeof(line), "| %s | %s | 0 | - | - | - | - |\n",
                    solutions[i].name.c_str(), solutions[f].name.c_str());
    } else {
      std::snprintf(line, sizeof(line), "| %s | %s | %d | %.3fx | %.3fx (%s) | %d | %d |\n",
                    solutions[i].name.c_str(), solutions[f].name.c_str(), count,
                    std::exp(log_sum / count), worst, worst_at.c_str(), above_04, above_1);
    }
    rows += line;
  }
  if (rows.empty()) return "";
  return "### Smoother / filter horizontal RMSE per outage\n\nThe ratio of each smoother row's "
         "horizontal RMSE to its filter's, per outage and seed where both ran.\n\n"
         "| solution | filter | outages | geometric mean | worst | above 0.4x | above 1x |\n"
         "|---|---|---:|---:|---|---:|---:|\n" +
         rows;
}

bool NeedsIdentification(const std::vector<SolutionSpec>& solutions) {
  return std::any_of(solutions.begin(), solutions.end(), [](const SolutionSpec& s) {
    return s.noise == NoiseSource::kIdentified;
  });
}

uint64_t StaticLogSeed(uint64_t seed) {
  // A stream of its own: the static log must not replay the drive's noise.
  return sim::SplitMix64(seed ^ 0x5374617469634c6fULL);  // "StaticLo"
}

DriveData SimulateDrive(const SimulationSetup& setup, uint64_t seed,
                        bool with_static_log) {
  DriveData d;
  {
    sim::SimulationResult r =
        sim::RunSimulation(setup.scenario, setup.imu_profile, setup.gnss_profile, seed);
    // The reference at 10 Hz, as `simulate` writes reference.csv.
    const int decimation =
        std::max(1, static_cast<int>(std::lround(r.truth.imu_rate_hz / 10.0)));
    d.reference = sim::TruthToTrajectory(r.truth, decimation);
    d.imu = std::move(r.imu);
    d.gnss = std::move(r.gnss.data.samples);
    d.odometer = std::move(r.odometer);
  }
  d.outages = setup.scenario.AbsoluteOutages();
  d.true_noise = sim::TrueNoiseModel(setup.imu_profile);
  d.true_noise_2gm = sim::TrueNoiseModelTwoComponents(setup.imu_profile);
  if (with_static_log) {
    d.static_imu.samples = sim::SimulateStaticImuLog(
        setup.imu_profile, setup.static_duration_s, 0.0, StaticLogSeed(seed));
    d.static_dt_s = 1.0 / setup.imu_profile.sample_rate_hz;
  }
  return d;
}

StatusOr<DriveData> LoadDrive(const DriveFiles& f, const RunConfig::Imu& imu_layout,
                              ImuFieldNames names, io::InputLog* log) {
  DriveData d;
  for (const auto& [path, flag] : {std::pair{&f.imu, "imu"}, std::pair{&f.gnss, "gnss"},
                                   std::pair{&f.reference, "reference"}}) {
    if (path->empty()) return identification::FieldError(flag, "required with user data");
  }
  RunConfig::Imu imu_input = imu_layout;
  {
    imu_input.file = f.imu;
    BRIDGENAV_ASSIGN_OR_RETURN(ImuData imu, io::ReadImuInput(imu_input, names, log));
    d.imu = std::move(imu.samples);
  }
  BRIDGENAV_ASSIGN_OR_RETURN(GnssData gnss, io::ReadGnssAnyFormat(f.gnss, log));
  BRIDGENAV_ASSIGN_OR_RETURN(d.reference, io::ReadTrajectoryAnyFormat(f.reference, log));
  if (d.reference.size() < 2)
    return DataError(f.reference, 0, "reference", "fewer than two epochs");
  BRIDGENAV_ASSIGN_OR_RETURN(
      sim::CutOutages cut,
      sim::CutScheduledOutages(f.outages, kMinOutageDurationS, &gnss));
  d.outages = std::move(cut.outages);
  d.gnss = std::move(gnss.samples);
  if (!f.odometer.empty()) {
    io::OdometerReadOptions read;
    read.distance_per_tick_m = f.odometer_distance_per_tick_m;
    BRIDGENAV_ASSIGN_OR_RETURN(d.odometer, io::ReadOdometerCsv(f.odometer, read, log));
  }
  if (!f.true_noise.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(d.true_noise, ReadNoiseModel(f.true_noise));
  }
  if (!f.static_imu.empty()) {
    imu_input.file = f.static_imu;
    BRIDGENAV_ASSIGN_OR_RETURN(d.static_imu, io::ReadImuInput(imu_input, names, log));
    if (d.static_imu.samples.size() < 2 || !(d.static_imu.stats.nominal_dt > 0.0)) {
      return DataError(f.static_imu, 0, "static_imu",
                       "fewer than two samples or no sample interval");
    }
    d.static_dt_s = 1.0 / identification::RecordRateHz(d.static_imu);
  }
  return d;
}

RunConfig SimulationRunConfig(const RunConfig& base, const SimulationSetup& setup) {
  RunConfig c = base;
  const sim::GnssErrorProfile& g = setup.gnss_profile;
  // The receiver model's split for gnss.error_states (used only when on;
  // kept at the defaults for a profile without both parts).
  const bool split = (g.gm_sigma_m.array() > 0.0).all() && (g.white_sigma_m.array() > 0.0).all();
  for (int i = 0; i < 3; ++i) {
    c.sensor.lever_arm_m[i] = g.lever_arm_b_m[i];
    if (!split) continue;
    c.gnss.error_gm_sigma_enu_m[i] = g.gm_sigma_m[i];
    c.gnss.error_gm_correlation_time_s[i] = g.gm_tc_s[i];
    c.gnss.error_white_sigma_enu_m[i] = g.white_sigma_m[i];
  }
  c.init.mode = InitMode::kStatic;
  return c;
}

Status CompareOptions::Validate() const {
  BRIDGENAV_RETURN_IF_ERROR(config.Validate());
  BRIDGENAV_RETURN_IF_ERROR(identification.Validate());
  BRIDGENAV_RETURN_IF_ERROR(alignment.Validate());
  BRIDGENAV_RETURN_IF_ERROR(metrics.Validate());
  if (threads < 1) return identification::FieldError("threads", "must be >= 1");
  return Status::Ok();
}

StatusOr<DriveResult> CompareOnDrive(const DriveData& drive,
                                     const std::vector<SolutionSpec>& solutions,
                                     const CompareOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  const int n = static_cast<int>(solutions.size());
  DriveResult result;
  result.runs.resize(n);
  result.noise_models.resize(n);
  result.windows.resize(n);
  // 1. Identification, once for all identified solutions.
  std::optional<identification::IdentificationResult> ident;
  if (NeedsIdentification(solutions)) {
    if (drive.static_imu.samples.empty()) {
      result.identification_error = "no static log for the identification";
    } else {
      identification::PipelineOptions ident_options = options.identification;
      ident_options.threads = options.threads;
      for (const SolutionSpec& s : solutions) {
        if (s.two_components && s.noise == NoiseSource::kIdentified) {
          ident_options.ml_two_components = true;
        }
      }
      StatusOr<identification::IdentificationResult> r =
          identification::IdentifyImu(drive.static_imu, drive.static_dt_s, ident_options);
      if (r.ok()) {
        ident = std::move(r).value();
      } else {
        result.identification_error = "identification: " + r.status().message();
      }
      if (options.on_step_done) options.on_step_done("identification");
    }
  }
  // 2. Each solution's noise model (or why it has none).
  for (int i = 0; i < n; ++i) {
    const SolutionSpec& s = solutions[i];
    evaluation::SolutionRun& run = result.runs[i];
    if (s.noise == NoiseSource::kTrue || s.noise == NoiseSource::kTrueTwoComponents) {
      const std::optional<ImuNoiseModel>& m =
          s.noise == NoiseSource::kTrueTwoComponents && drive.true_noise_2gm
              ? drive.true_noise_2gm
              : drive.true_noise;
      if (m) {
        result.noise_models[i] = *m;
      } else {
        run.error =
            "no true noise model (simulated drives have one; on user data give it)";
      }
      continue;
    }
    if (!ident) {
      run.error = result.identification_error;
      continue;
    }
    identification::NoiseModelChoice choice;
    choice.gm_method = s.method;
    choice.lod = s.lod;
    choice.two_components = s.two_components;
    StatusOr<ImuNoiseModel> model = identification::BuildNoiseModel(*ident, choice);
    if (model.ok()) {
      result.noise_models[i] = std::move(model).value();
    } else {
      run.error = "noise model: " + model.status().message();
    }
  }
  // 3. Navigation and evaluation, solutions in parallel into their slots.
  RunConfig config = options.config;
  config.output.rate_hz = options.alignment.eval_rate_hz;
  ParallelFor(n, options.threads, [&](int i) {
    if (!result.noise_models[i]) {
      if (options.on_step_done) options.on_step_done(solutions[i].name);
      return;
    }
    RunConfig c = config;
    c.filter.solution = solutions[i].solution;
    c.smoother.backend = solutions[i].backend;
    c.constraints.enabled = solutions[i].constraints;
    StatusOr<evaluation::EvaluationReport> report =
        NavigateAndEvaluate(drive, c, *result.noise_models[i], options, &result.windows[i]);
    evaluation::SolutionRun& run = result.runs[i];
    run.ok = report.ok();
    if (report.ok()) {
      run.report = std::move(report).value();
    } else {
      run.error = report.status().message();
    }
    if (options.on_step_done) options.on_step_done(solutions[i].name);
  });
  return result;
}

}  // namespace bridgenav::compare
