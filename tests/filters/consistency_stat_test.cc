// Filter consistency over 50 simulated freeway drives (issue 7): with the
// simulator's noise model as the filter's model, the average NEES of the 15
// error states (against the truth, including the true biases) and the
// average NIS of the GNSS updates lie in their 95% chi-square bands, with
// GNSS and through the outages, for the EKF and the SOEKF with 1GMP biases.
//
// The model is matched where the filter has no choice: one 1GMP per axis
// (the profile's second coloured component is off), turn-on biases drawn
// from a normal law whose sigma is the P0 of the turn-on states, no
// quantisation, white GNSS errors whose std the fixes report, and an
// initial error drawn from P0.
//
// GNSS position-error states (GnssErrorStates): with the receiver's
// time-correlated error (1GMP 1.5/1.5/3 m, 60 s, plus white 0.7/0.7/1.4 m,
// the u-blox-7-like split, reporting the total std), the filter with the
// three 1GMP states stays consistent, and the filter that takes the error as
// white with the reported std does not (its position averages the
// correlated error away).
//
// Second 1GMP states (InsGnssFilterOptions::second_gm_states): with the
// profile's second coloured component on (the micro-iBB-like gyro's 0.006
// deg/s over 20-50 s and accelerometer's 0.5 mg over 15-45 s), the filter
// that carries it as states (sim::TrueNoiseModelTwoComponents) stays
// consistent; the one-1GMP filter of the moment-matched TrueNoiseModel
// does not.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "filters/chi_square.h"
#include "filters/ins_gnss_filter.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"
#include "sim/random.h"

namespace bridgenav::filters {
namespace {

constexpr int kRuns = 50;

sim::ImuErrorProfile MatchedProfile(bool two_components = false) {
  sim::ImuErrorProfile p = sim::MicroIbbLikeProfile();
  p.quantization_mode = sim::QuantizationMode::kNone;
  p.turn_on_bias_distribution = sim::TurnOnBiasDistribution::kNormal;
  if (!two_components) {
    p.gyro.gm2_sigma.setZero();
    p.accel.gm2_sigma.setZero();
  }
  return p;
}

sim::GnssErrorProfile WhiteGnss() {
  sim::GnssErrorProfile g = sim::ZeroGnssErrorProfile();
  g.white_sigma_m = Eigen::Vector3d(1.0, 1.0, 2.0);
  g.vel_white_sigma_mps = Eigen::Vector3d::Constant(0.05);
  return g;
}

sim::GnssErrorProfile GmGnss() {
  sim::GnssErrorProfile g = sim::ZeroGnssErrorProfile();
  g.gm_sigma_m = Eigen::Vector3d(1.5, 1.5, 3.0);
  g.gm_tc_s = Eigen::Vector3d::Constant(60.0);
  g.white_sigma_m = Eigen::Vector3d(0.7, 0.7, 1.4);
  g.vel_white_sigma_mps = Eigen::Vector3d::Constant(0.05);
  return g;
}

enum class GnssCase { kWhite, kGmWithStates, kGmTakenAsWhite };
// The IMU's coloured bias: one 1GMP (the model matched), or two components
// with the second as filter states, or two taken as the moment-matched one.
enum class BiasCase { kOne, kTwoWithStates, kTwoMomentMatched };

struct Epoch {
  double nees = 0.0;
  bool in_outage = false;
};

struct RunStats {
  std::vector<Epoch> epochs;  // one per second after the start
  double nis_sum = 0.0;
  int nis_count = 0;
  int nis_dim = 0;
};

// Multivariate normal sample with covariance P (diagonal here).
ErrorState Sample(const ErrorStateMatrix& P, std::mt19937_64* rng) {
  bridgenav::sim::Normal n01;
  ErrorState e;
  for (int i = 0; i < kErrorStateDim; ++i) e(i) = std::sqrt(P(i, i)) * n01(*rng);
  return e;
}

RunStats RunOnce(int seed, bool second_order, GnssCase gnss_case, BiasCase bias_case) {
  const sim::ImuErrorProfile profile = MatchedProfile(bias_case != BiasCase::kOne);
  const sim::Scenario scenario = sim::FreewayV1Scenario();
  const sim::GnssErrorProfile gnss_profile =
      gnss_case == GnssCase::kWhite ? WhiteGnss() : GmGnss();
  const sim::SimulationResult r = sim::RunSimulation(scenario, profile, gnss_profile, seed,
                                                     /*keep_imu_error_components=*/true);
  const sim::ImuErrorComponents& c = r.imu_errors;
  const double rate = r.truth.imu_rate_hz;
  const double t0 = r.truth.states.front().t;
  auto truth_at = [&](double t) {
    NavState<double> x = r.truth.Interpolate(t);
    const size_t k = std::min(c.gyro_gm.size() - 1,
                              static_cast<size_t>(std::lround((t - t0) * rate)));
    x.bg = c.gyro_turn_on + c.gyro_gm[k] + c.gyro_gm2[k];
    x.ba = c.accel_turn_on + c.accel_gm[k] + c.accel_gm2[k];
    return x;
  };

  InsGnssFilterOptions o;
  o.noise = bias_case == BiasCase::kTwoWithStates ? sim::TrueNoiseModelTwoComponents(profile)
                                                   : sim::TrueNoiseModel(profile);
  o.second_gm_states = bias_case == BiasCase::kTwoWithStates;
  o.bias_model = BiasModel::kGaussMarkov;
  o.second_order = second_order;
  o.gating_probability = 1.0;  // no gate: every innovation counts in the NIS
  o.covariance_interval_s = 0.1;
  if (gnss_case == GnssCase::kGmWithStates) {
    o.gnss_error.enabled = true;
    o.gnss_error.gm_sigma_m = gnss_profile.gm_sigma_m;
    o.gnss_error.gm_tc_s = gnss_profile.gm_tc_s;
    o.gnss_error.white_sigma_m = gnss_profile.white_sigma_m;
  }
  ErrorState sigma;
  const double g_to = sim::TurnOnBiasSigma(profile, profile.gyro);
  const double a_to = sim::TurnOnBiasSigma(profile, profile.accel);
  sigma << 1.0, 1.0, 2.0, 0.1, 0.1, 0.1, DegToRad(0.3), DegToRad(0.3), DegToRad(2.0),  //
      g_to, g_to, g_to, a_to, a_to, a_to;
  const ErrorStateMatrix P0 = sigma.cwiseAbs2().asDiagonal();
  // Estimate = truth with the turn-on biases (1GMP part estimated as 0, its
  // stationary law) plus an error drawn from P0.
  std::mt19937_64 rng(1000 + seed);
  NavState<double> start = r.truth.states.front();
  start.bg = c.gyro_turn_on;
  start.ba = c.accel_turn_on;
  const NavState<double> x0 = Plus(start, Sample(P0, &rng));

  VectorImuSource src(r.imu);
  InsGnssFilter f(o, x0, P0, &src);
  EXPECT_EQ(f.has_second_gm_states(), bias_case == BiasCase::kTwoWithStates);
  RunStats out;
  size_t next = 0;
  const std::vector<GnssSample>& gnss = r.gnss.data.samples;
  const double t_end = r.truth.states.back().t - 1.0;
  for (double t = std::ceil(t0) + 1.0; t < t_end; t += 1.0) {
    EXPECT_TRUE(f.PropagateTo(t).value());
    while (next < gnss.size() && gnss[next].t < t - 1e-6) ++next;
    const bool fix = next < gnss.size() && std::abs(gnss[next].t - t) < 1e-6;
    if (fix) {
      const UpdateReport u = f.Update(gnss[next]);
      out.nis_sum += u.nis;
      out.nis_dim = u.dim;
      ++out.nis_count;
    }
    const ErrorState e = Minus(f.state(), truth_at(t));
    Epoch ep;
    ep.nees = e.dot(f.covariance().ldlt().solve(e));
    ep.in_outage = !fix;
    out.epochs.push_back(ep);
  }
  return out;
}

struct Summary {
  double anees_gnss = 0.0, anees_outage = 0.0, anis = 0.0;
  double frac_in_band = 0.0;  // epochs whose 50-run average NEES is in the band
};

Summary RunMonteCarlo(bool second_order, GnssCase gnss_case = GnssCase::kWhite,
                      BiasCase bias_case = BiasCase::kOne) {
  std::vector<RunStats> runs;
  for (int s = 1; s <= kRuns; ++s) runs.push_back(RunOnce(s, second_order, gnss_case, bias_case));
  Summary sum;
  const size_t n_ep = runs.front().epochs.size();
  const double lo = ChiSquareQuantile(kRuns * kErrorStateDim, 0.025) / kRuns;
  const double hi = ChiSquareQuantile(kRuns * kErrorStateDim, 0.975) / kRuns;
  int n_gnss = 0, n_out = 0, in_band = 0;
  for (size_t k = 0; k < n_ep; ++k) {
    double avg = 0.0;
    for (const RunStats& r : runs) avg += r.epochs[k].nees / kRuns;
    in_band += avg >= lo && avg <= hi;
    if (runs.front().epochs[k].in_outage) {
      sum.anees_outage += avg;
      ++n_out;
    } else {
      sum.anees_gnss += avg;
      ++n_gnss;
    }
  }
  sum.anees_gnss /= n_gnss;
  sum.anees_outage /= n_out;
  sum.frac_in_band = static_cast<double>(in_band) / n_ep;
  double nis = 0.0;
  int count = 0;
  for (const RunStats& r : runs) {
    nis += r.nis_sum;
    count += r.nis_count;
  }
  sum.anis = nis / count;
  const char* kCase[] = {"white GNSS", "GM GNSS, error states", "GM GNSS taken as white"};
  const char* kBias[] = {"", ", two bias components as states",
                         ", two bias components moment-matched"};
  std::printf("%s, %s%s, over %d runs: ANEES %.2f with GNSS, %.2f in outages (band [%.2f, "
              "%.2f] per epoch), %.0f%% of epochs in the band; ANIS %.3f (dim %d)\n",
              second_order ? "SOEKF" : "EKF", kCase[static_cast<int>(gnss_case)],
              kBias[static_cast<int>(bias_case)], kRuns, sum.anees_gnss, sum.anees_outage, lo, hi,
              100.0 * sum.frac_in_band, sum.anis, runs.front().nis_dim);
  return sum;
}

void ExpectConsistent(const Summary& s) {
  // The band of the 50-run average at one epoch; the time averages must lie
  // in it (they average over correlated epochs, so their own band is not
  // much narrower).
  const double lo = ChiSquareQuantile(kRuns * kErrorStateDim, 0.025) / kRuns;
  const double hi = ChiSquareQuantile(kRuns * kErrorStateDim, 0.975) / kRuns;
  EXPECT_GT(s.anees_gnss, lo);
  EXPECT_LT(s.anees_gnss, hi);
  EXPECT_GT(s.anees_outage, lo);
  EXPECT_LT(s.anees_outage, hi);
  // NIS: about 300 updates x 50 runs of dim 6: the band of the mean is
  // 6 +- 1.96 sqrt(12 / 15000) = 6 +- 0.06; updates are not independent
  // across epochs of a run, so allow the per-run band (6 +- 1.96 sqrt(12 /
  // 300) x ~1).
  const int n = 300 * kRuns;
  const double nis_lo = ChiSquareQuantile(6 * n, 0.025) / n;
  const double nis_hi = ChiSquareQuantile(6 * n, 0.975) / n;
  EXPECT_GT(s.anis, nis_lo - 0.3);
  EXPECT_LT(s.anis, nis_hi + 0.3);
  EXPECT_GT(s.frac_in_band, 0.8);
}

TEST(FilterConsistencyTest, EkfNeesAndNisInsideTheirBands) { ExpectConsistent(RunMonteCarlo(false)); }

TEST(FilterConsistencyTest, SoekfNeesAndNisInsideTheirBands) {
  ExpectConsistent(RunMonteCarlo(true));
}

TEST(FilterConsistencyTest, GnssErrorStatesConsistentWithCorrelatedGnssErrors) {
  ExpectConsistent(RunMonteCarlo(false, GnssCase::kGmWithStates));
}

TEST(FilterConsistencyTest, CorrelatedGnssErrorTakenAsWhiteIsInconsistent) {
  // The same drives without the states: the ANEES with GNSS leaves the band.
  const Summary s = RunMonteCarlo(false, GnssCase::kGmTakenAsWhite);
  const double hi = ChiSquareQuantile(kRuns * kErrorStateDim, 0.975) / kRuns;
  EXPECT_GT(s.anees_gnss, hi);
}

TEST(FilterConsistencyTest, SecondGmStatesConsistentWithTwoComponentBiases) {
  ExpectConsistent(RunMonteCarlo(false, GnssCase::kWhite, BiasCase::kTwoWithStates));
}

TEST(FilterConsistencyTest, TwoComponentBiasesMomentMatchedAreInconsistent) {
  // The same drives with one 1GMP per axis, moment-matched to the two
  // (sigma^2 = s1^2 + s2^2, Tc by the zero-frequency PSD): that 1GMP keeps
  // the long-term drift but takes the fast component's 20-50 s variation
  // as nearly constant, and the ANEES leaves the band with GNSS and in the
  // outages (measured 21.1 and 24.4 against the band's 16.6; the states
  // above give 14.9 and 14.7).
  const Summary s = RunMonteCarlo(false, GnssCase::kWhite, BiasCase::kTwoMomentMatched);
  const double hi = ChiSquareQuantile(kRuns * kErrorStateDim, 0.975) / kRuns;
  EXPECT_GT(s.anees_gnss, hi);
  EXPECT_GT(s.anees_outage, hi);
  EXPECT_LT(s.frac_in_band, 0.5);
}

}  // namespace
}  // namespace bridgenav::filters
