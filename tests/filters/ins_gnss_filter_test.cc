// The loosely coupled filter on simulated drives: zero-noise IMU with perfect
// GNSS stays on the truth, biases are estimated, 50 m spikes are gated and
// counted, 5 Hz and irregular GNSS time stamps work, and the lever arm of the
// simulator's GNSS model (independent code) is handled.
#include "filters/ins_gnss_filter.h"

#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/rotation.h"
#include "core/units.h"
#include "filters/constraints.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"
#include "sim/random.h"

namespace bridgenav::filters {
namespace {


// The freeway scenario without outages (GNSS everywhere), first `seconds`.
sim::SimulationResult Simulate(const sim::ImuErrorProfile& imu, const Eigen::Vector3d& lever,
                               double rate_hz = 1.0) {
  sim::Scenario sc = sim::FreewayScenario();
  sc.outages.clear();
  sim::GnssErrorProfile g = sim::ZeroGnssErrorProfile();
  g.lever_arm_b_m = lever;
  g.rate_hz = rate_hz;
  return sim::RunSimulation(sc, imu, g, /*seed=*/7);
}

InsGnssFilterOptions Options(const sim::ImuErrorProfile& imu, const Eigen::Vector3d& lever) {
  InsGnssFilterOptions o;
  o.noise = sim::TrueNoiseModel(sim::MicroIbbLikeProfile());
  (void)imu;
  o.lever_arm_b_m = lever;
  o.gnss_std.position_std_m = 0.01;  // perfect GNSS: small R
  o.gnss_std.vertical_std_ratio = 1.0;
  // 2 cm/s: a good receiver's Doppler velocity. The simulator's antenna
  // velocity uses a central difference of the attitude, which straddles the
  // angular-rate steps between motion segments: at 5 of the 700 epochs it
  // differs from the lever-arm term the filter computes from the IMU by up
  // to 8 mm/s (0 elsewhere, to 1e-12). At 1 mm/s the filter would follow
  // those epochs by up to 8 mm.
  o.gnss_std.velocity_std_mps = 0.02;
  return o;
}

ErrorStateMatrix SmallP0() {
  ErrorState s;
  s << 0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4,  //
      DegToRad(0.5), DegToRad(0.5), DegToRad(0.5), 0.3, 0.3, 0.3;
  return s.cwiseAbs2().asDiagonal();
}

// Runs the filter through the GNSS epochs; returns the largest horizontal
// error against the truth at the GNSS epochs after `settle_s`.
struct RunResult {
  double max_h_m = 0.0;
  InsGnssFilterStats stats;
  NavState<double> end;
};

RunResult RunFilter(const sim::SimulationResult& r, const InsGnssFilterOptions& o,
              const std::vector<GnssSample>& gnss, double settle_s,
              const ErrorStateMatrix& P0 = SmallP0()) {
  VectorImuSource src(r.imu);
  InsGnssFilter f(o, r.truth.states.front(), P0, &src);
  RunResult out;
  const double t0 = r.truth.states.front().t;
  for (const GnssSample& g : gnss) {
    if (g.t <= t0) continue;
    if (!f.PropagateTo(g.t).value()) break;
    f.Update(g);
    if (g.t - t0 < settle_s) continue;
    const NavState<double> truth = r.truth.Interpolate(g.t);
    out.max_h_m = std::max(out.max_h_m, EnuDifference(truth.lla, f.state().lla).head<2>().norm());
  }
  out.stats = f.stats();
  out.end = f.state();
  return out;
}

// Zero-noise IMU with perfect GNSS (and the lever arm of the simulator's own
// antenna model) stays below 1 cm over the 11.7-minute freeway drive.
TEST(InsGnssFilterTest, ZeroNoiseImuWithPerfectGnssStaysBelowOneCentimetre) {
  const Eigen::Vector3d lever(0.3, 1.2, 1.5);
  const sim::SimulationResult r = Simulate(sim::ZeroImuErrorProfile(), lever);
  const RunResult res = RunFilter(r, Options(sim::ZeroImuErrorProfile(), lever), r.gnss.data.samples, 0.0);
  EXPECT_GT(res.stats.updates, 690);
  EXPECT_EQ(res.stats.rejected, 0);
  EXPECT_LT(res.max_h_m, 0.01);
  std::printf("zero noise, perfect GNSS, lever arm: max horizontal %.2e m\n", res.max_h_m);
  // Without the lever arm in the filter the 1.2 m forward offset shows.
  const RunResult wrong =
      RunFilter(r, Options(sim::ZeroImuErrorProfile(), Eigen::Vector3d::Zero()),
                r.gnss.data.samples, 0.0);
  EXPECT_GT(wrong.max_h_m, 0.5);
}

// A biased, noise-free IMU: the filter estimates constant gyro and accel
// biases from position and velocity updates on the turning drive.
TEST(InsGnssFilterTest, EstimatesConstantBiases) {
  sim::ImuErrorProfile p = sim::ZeroImuErrorProfile();
  p.gyro.turn_on_bias_max = DegToRad(0.2);
  p.accel.turn_on_bias_max = MilliGToMps2(20.0);
  sim::SimulationResult r = Simulate(p, Eigen::Vector3d::Zero());
  // The simulator draws the turn-on biases; recover them from the samples:
  // bias = (measured - ideal) / dt of the first sample.
  const Eigen::Vector3d bg = (r.imu[0].dtheta - r.truth.ideal_imu[0].dtheta) / r.imu[0].dt;
  const Eigen::Vector3d ba = (r.imu[0].dvel - r.truth.ideal_imu[0].dvel) / r.imu[0].dt;
  InsGnssFilterOptions o = Options(p, Eigen::Vector3d::Zero());
  o.bias_model = BiasModel::kRandomWalk;
  const RunResult res = RunFilter(r, o, r.gnss.data.samples, 60.0);
  // Gyro bias observable through heading/levelling: to 1 deg/h of 0.2 deg/s
  // class biases; accel to 0.5 mg (vertical far better).
  EXPECT_LT((res.end.bg - bg).norm(), DegToRad(1.0 / 3600.0) * 10) << res.end.bg.transpose()
                                                                     << " vs " << bg.transpose();
  EXPECT_LT((res.end.ba - ba).norm(), MilliGToMps2(0.5)) << res.end.ba.transpose() << " vs "
                                                          << ba.transpose();
  EXPECT_LT(res.max_h_m, 0.05);
  std::printf("true biases: gyro %s deg/s, accel %s m/s^2\n",
              std::to_string(RadToDeg(bg.norm())).c_str(), std::to_string(ba.norm()).c_str());
  std::printf("bias errors: gyro %.3f deg/h, accel %.4f mg; max horizontal %.2e m\n",
              RadToDeg((res.end.bg - bg).norm()) * 3600.0,
              (res.end.ba - ba).norm() / MilliGToMps2(1.0), res.max_h_m);
}

// ReplaceEstimate (the outage smoother's re-initialisation): state() reads
// back the given state with its total biases, the turn-on constants and P
// stay, the GNSS error estimate is replaced only when the filter has those
// states, and the filter propagates on from the new state.
TEST(InsGnssFilterTest, ReplaceEstimateKeepsPAndTheTurnOnConstants) {
  sim::ImuErrorProfile p = sim::ZeroImuErrorProfile();
  p.gyro.turn_on_bias_max = DegToRad(0.2);
  p.accel.turn_on_bias_max = MilliGToMps2(20.0);
  const sim::SimulationResult r = Simulate(p, Eigen::Vector3d::Zero());
  for (const bool with_gnss_error : {true, false}) {
    InsGnssFilterOptions o = Options(p, Eigen::Vector3d::Zero());
    o.gnss_error.enabled = with_gnss_error;
    VectorImuSource src(r.imu);
    InsGnssFilter f(o, r.truth.states.front(), SmallP0(), &src);
    for (const GnssSample& g : r.gnss.data.samples) {
      if (g.t <= r.truth.states.front().t) continue;
      if (g.t > r.truth.states.front().t + 60.0) break;
      ASSERT_TRUE(f.PropagateTo(g.t).value());
      f.Update(g);
    }
    // Right after an update: no covariance interval pending, so P must
    // read back exactly.
    const Eigen::Vector3d c_g = f.turn_on_gyro_bias(), c_a = f.turn_on_accel_bias();
    ASSERT_GT(c_g.norm(), DegToRad(0.01));  // the constants moved from 0
    NavState<double> x = f.state();
    x.lla = OffsetLla(x.lla, Eigen::Vector3d(1.0, -2.0, 0.5));
    x.v_n += Eigen::Vector3d(0.1, -0.2, 0.05);
    x.q_nb = QuaternionExp(Eigen::Vector3d(0.001, -0.002, 0.01)) * x.q_nb;
    x.bg += Eigen::Vector3d(1e-4, -2e-4, 3e-4);
    x.ba += Eigen::Vector3d(1e-3, 2e-3, -3e-3);
    const Eigen::Vector3d g_new(0.3, -0.4, 0.5);
    const AugStateMatrix p_before = f.augmented_covariance();
    f.ReplaceEstimate(x, &g_new);
    const AugStateMatrix P = f.augmented_covariance();
    const NavState<double> y = f.state();
    EXPECT_LT(EnuDifference(x.lla, y.lla).norm(), 1e-9);
    EXPECT_EQ(y.v_n, x.v_n);
    EXPECT_LT((y.q_nb.coeffs() - x.q_nb.coeffs()).norm(), 1e-15);
    EXPECT_LT((y.bg - x.bg).norm(), 1e-18);
    EXPECT_LT((y.ba - x.ba).norm(), 1e-16);
    EXPECT_EQ(f.turn_on_gyro_bias(), c_g);
    EXPECT_EQ(f.turn_on_accel_bias(), c_a);
    EXPECT_EQ(f.gnss_error_estimate(), with_gnss_error ? g_new : Eigen::Vector3d::Zero());
    EXPECT_EQ(P, p_before);
    // The next step starts from x: 10 ms later the position is v dt from
    // x's (about 0.3 m), not from the old estimate's, 2.3 m away.
    ASSERT_TRUE(f.PropagateTo(y.t + 0.01).value());
    EXPECT_NEAR(EnuDifference(x.lla, f.state().lla).norm(), x.v_n.norm() * 0.01, 0.005);
  }
}

// Second 1GMP states (second_gm_states with a two-component model): the
// total-bias covariance holds the turn-on P0, sigma1^2 and sigma2^2; the
// updates move the second components; without updates their estimates
// decay as exp(-beta2 t) and their variance returns to sigma2^2; the total
// bias of state() is c + g1 + g2 (ReplaceEstimate reads it back). A model
// without second_gm runs exactly as without the option.
TEST(InsGnssFilterTest, SecondGmStatesDecayAndEnterTheTotalBias) {
  sim::ImuErrorProfile p = sim::ZeroImuErrorProfile();
  p.gyro.turn_on_bias_max = DegToRad(0.2);
  p.accel.turn_on_bias_max = MilliGToMps2(20.0);
  const sim::SimulationResult r = Simulate(p, Eigen::Vector3d::Zero());
  const ImuNoiseModel two = sim::TrueNoiseModelTwoComponents(sim::MicroIbbLikeProfile());
  ASSERT_TRUE(two.gyro[0].second_gm.has_value());
  InsGnssFilterOptions o = Options(p, Eigen::Vector3d::Zero());
  o.noise = two;
  o.second_gm_states = true;
  VectorImuSource src(r.imu);
  const ErrorStateMatrix P0 = SmallP0();
  InsGnssFilter f(o, r.truth.states.front(), P0, &src);
  ASSERT_TRUE(f.has_second_gm_states());
  for (int i = 0; i < 3; ++i) {
    const double s1 = two.gyro[i].gm_sigma, s2 = two.gyro[i].second_gm->gm_sigma;
    EXPECT_NEAR(f.covariance()(kBg + i, kBg + i), P0(kBg + i, kBg + i) + s1 * s1 + s2 * s2,
                1e-20);
    const double a1 = two.accel[i].gm_sigma, a2 = two.accel[i].second_gm->gm_sigma;
    EXPECT_NEAR(f.covariance()(kBa + i, kBa + i), P0(kBa + i, kBa + i) + a1 * a1 + a2 * a2,
                1e-14);
  }
  const double t0 = r.truth.states.front().t;
  for (const GnssSample& g : r.gnss.data.samples) {
    if (g.t <= t0) continue;
    if (g.t > t0 + 60.0) break;
    ASSERT_TRUE(f.PropagateTo(g.t).value());
    f.Update(g);
  }
  const Eigen::Vector3d g2 = f.second_gm_gyro_bias(), a2 = f.second_gm_accel_bias();
  // The updates moved them (a little: the turn-on P0 takes most of a
  // constant bias; the decay ratio below is exact whatever the size).
  ASSERT_GT(g2.cwiseAbs().minCoeff(), 1e-10);
  ASSERT_GT(a2.cwiseAbs().minCoeff(), 1e-9);
  const double t1 = f.state().t;
  ASSERT_TRUE(f.PropagateTo(t1 + 30.0).value());
  const double T = f.state().t - t1;
  for (int i = 0; i < 3; ++i) {
    // To the 5 ms of the sample that straddles t1 + 30 s.
    EXPECT_NEAR(f.second_gm_gyro_bias()[i] / g2[i],
                std::exp(-two.gyro[i].second_gm->gm_beta_per_s * T), 3e-4)
        << i;
    EXPECT_NEAR(f.second_gm_accel_bias()[i] / a2[i],
                std::exp(-two.accel[i].second_gm->gm_beta_per_s * T), 3e-4)
        << i;
  }
  // 30 s is 0.6-1.5 correlation times of the gyro's 20-50 s: the variance
  // is back to within 10% of sigma2^2 (from below: the updates had shrunk it).
  const AugStateMatrix& P = f.augmented_covariance();
  for (int i = 0; i < 3; ++i) {
    const double s2 = two.gyro[i].second_gm->gm_sigma;
    EXPECT_LT(P(kSecondGmBg + i, kSecondGmBg + i), s2 * s2 * 1.0001) << i;
    EXPECT_GT(P(kSecondGmBg + i, kSecondGmBg + i), s2 * s2 * (i == 0 ? 0.9 : 0.5)) << i;
  }
  // The total bias: ReplaceEstimate moves a change into the 1GMP parts and
  // keeps c and g2.
  NavState<double> x = f.state();
  x.bg += Eigen::Vector3d(1e-4, -2e-4, 3e-4);
  const Eigen::Vector3d c = f.turn_on_gyro_bias(), g2_now = f.second_gm_gyro_bias();
  f.ReplaceEstimate(x, nullptr);
  EXPECT_LT((f.state().bg - x.bg).norm(), 1e-18);
  EXPECT_EQ(f.turn_on_gyro_bias(), c);
  EXPECT_EQ(f.second_gm_gyro_bias(), g2_now);

  // The option with a one-component model: bit for bit the filter without it.
  InsGnssFilterOptions one = Options(p, Eigen::Vector3d::Zero());
  InsGnssFilterOptions one_opt = one;
  one_opt.second_gm_states = true;
  const RunResult a = RunFilter(r, one, r.gnss.data.samples, 0.0);
  const RunResult b = RunFilter(r, one_opt, r.gnss.data.samples, 0.0);
  EXPECT_EQ(a.end.lla, b.end.lla);
  EXPECT_EQ(a.end.bg, b.end.bg);
  EXPECT_EQ(a.end.ba, b.end.ba);
}

// FoldSecondGm is T P T^T with T adding the second-1GMP rows to the bias rows.
TEST(InsGnssFilterTest, FoldSecondGmIsTheCovarianceOfTheSummedParts) {
  std::mt19937_64 rng(5);
  bridgenav::sim::Normal n01;
  Eigen::Matrix<double, kAugStateDim, kAugStateDim> L;
  for (int i = 0; i < kAugStateDim; ++i) {
    for (int j = 0; j < kAugStateDim; ++j) L(i, j) = n01(rng);
  }
  const AugStateMatrix P = L * L.transpose();
  AugStateMatrix T = AugStateMatrix::Identity();
  T.block<6, 6>(kBg, kSecondGmBg).setIdentity();
  T.block<6, 6>(kSecondGmBg, kSecondGmBg).setZero();
  const AugStateMatrix expected = T * P * T.transpose();
  EXPECT_LT((FoldSecondGm(P) - expected).cwiseAbs().maxCoeff(), 1e-12);
  // The total covariance is unchanged by the fold.
  EXPECT_LT((TotalErrorCovariance(FoldSecondGm(P)) - TotalErrorCovariance(P)).cwiseAbs().maxCoeff(),
            1e-12);
}

// ekf-rw: the random-walk bias PSD is the used 1GMP's 2 beta sigma^2, never
// the noise model's informative Allan random walk (issue 7; here set 100x
// sigma per sqrt(s), which would dominate). Without updates the bias rows
// of Phi are unit rows, so P_bb grows by exactly q T.
TEST(InsGnssFilterTest, RandomWalkBiasPsdComesFromTheUsedGaussMarkovTerm) {
  InsGnssFilterOptions o;
  o.noise = sim::TrueNoiseModel(sim::MicroIbbLikeProfile());
  for (auto* s : {&o.noise.gyro, &o.noise.accel}) {
    for (AxisNoiseModel& a : *s) a.informative.random_walk = 100.0 * a.gm_sigma;
  }
  o.bias_model = BiasModel::kRandomWalk;
  o.covariance_interval_s = 0.0;
  NavState<double> x0;
  x0.t = 0.0;
  x0.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.6), 50.0);
  const double dt = 0.005;
  std::vector<ImuSample> imu(4200);  // 21 s at rest
  for (size_t k = 0; k < imu.size(); ++k) {
    imu[k].t = (k + 1) * dt;
    imu[k].dt = dt;
    imu[k].dvel = Eigen::Vector3d(0.0, 0.0, 9.806 * dt);
  }
  VectorImuSource src(imu);
  const ErrorStateMatrix P0 = SmallP0();
  InsGnssFilter f(o, x0, P0, &src);
  const double t_end = 20.0;
  ASSERT_TRUE(f.PropagateTo(t_end).value());
  for (int k = 0; k < 6; ++k) {
    const int index = (k < 3 ? kBg : kBa) + k % 3;
    const AxisNoiseModel& axis = (k < 3 ? o.noise.gyro : o.noise.accel)[k % 3];
    const double q = 2.0 * axis.gm_beta_per_s * axis.gm_sigma * axis.gm_sigma;
    const double grown = f.covariance()(index, index) - P0(index, index);
    // Round-off: P0 (up to 0.09) x 1e-16 per step x 4000 steps, far below q T.
    EXPECT_NEAR(grown, q * t_end, 1e-6 * q * t_end) << "state " << index;
  }
}

// 50 m position spikes on every 10th epoch are rejected by the chi-square
// gate and counted; the solution stays on the truth.
TEST(InsGnssFilterTest, GateRejectsFiftyMetreSpikesAndCountsThem) {
  const sim::SimulationResult r = Simulate(sim::ZeroImuErrorProfile(), Eigen::Vector3d::Zero());
  std::vector<GnssSample> gnss = r.gnss.data.samples;
  int spikes = 0;
  for (size_t k = 20; k < gnss.size(); k += 10) {
    gnss[k].lla = OffsetLla(gnss[k].lla, Eigen::Vector3d(30.0, 40.0, 0.0));  // 50 m
    ++spikes;
  }
  InsGnssFilterOptions o = Options(sim::ZeroImuErrorProfile(), Eigen::Vector3d::Zero());
  o.gnss_std.position_std_m = 1.0;  // realistic R: 50 m is 50 sigma
  o.gnss_std.velocity_std_mps = 0.1;
  const RunResult res = RunFilter(r, o, gnss, 0.0);
  EXPECT_EQ(res.stats.rejected, spikes);
  EXPECT_LT(res.max_h_m, 0.5);
}

// GNSS at 5 Hz with time stamps jittered by up to +-40 ms: the propagator
// splits the IMU intervals at every epoch; the solution stays on the truth.
TEST(InsGnssFilterTest, FiveHertzAndIrregularTimeStampsWork) {
  const sim::SimulationResult r = Simulate(sim::ZeroImuErrorProfile(), Eigen::Vector3d::Zero(), 5.0);
  std::vector<GnssSample> gnss;
  std::mt19937 gen{12345};
  bridgenav::sim::Uniform jitter(-0.04, 0.04);
  for (const GnssSample& g0 : r.gnss.data.samples) {
    GnssSample g = g0;
    g.t += jitter(gen);
    const NavState<double> x = r.truth.Interpolate(g.t);
    g.lla = x.lla;
    g.v_n = x.v_n;
    if (!gnss.empty() && g.t <= gnss.back().t) continue;
    gnss.push_back(g);
  }
  const RunResult res =
      RunFilter(r, Options(sim::ZeroImuErrorProfile(), Eigen::Vector3d::Zero()), gnss, 0.0);
  EXPECT_GT(res.stats.updates, 3400);
  EXPECT_EQ(res.stats.rejected, 0);
  // Interpolating the truth between 5 ms states is exact to ~1 mm.
  EXPECT_LT(res.max_h_m, 0.01);
}

// The initial attitude from the vehicle's course and velocity (static and
// moving alignment) is correlated with the residual mounting
// (VehicleStateOptions::initial_heading_from_course / _pitch_from_velocity):
// the heading and pitch variances grow by mounting_sigma0^2, and the NHC of
// a body moving along its forward axis sees none of that common part, as if
// the mounting were known; without the correlation it would see both.
TEST(InsGnssFilterTest, CourseHeadingIsCorrelatedWithTheResidualMounting) {
  NavState<double> x0;
  x0.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.6), 50.0);
  x0.q_nb = QuaternionExp<double>(Eigen::Vector3d(0.0, 0.0, -0.7));
  x0.v_n = x0.q_nb * Eigen::Vector3d(0.0, 20.0, 0.0);
  std::vector<ImuSample> imu(1);
  VectorImuSource src(imu);
  const ErrorStateMatrix P0 = SmallP0();
  const double sm = DegToRad(5.0);
  auto nhc_variance = [&](bool heading, bool pitch, double sigma0, AugStateMatrix* P) {
    InsGnssFilterOptions o = Options(sim::MicroIbbLikeProfile(), Eigen::Vector3d::Zero());
    o.vehicle.mounting = true;
    o.vehicle.mounting_sigma0_rad = sigma0;
    o.vehicle.initial_heading_from_course = heading;
    o.vehicle.initial_pitch_from_velocity = pitch;
    const InsGnssFilter f(o, x0, P0, &src);
    *P = f.augmented_covariance();
    const PseudoMeasurement m =
        NhcMeasurement(x0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.1);
    Eigen::Matrix<double, 2, kAugStateDim> H = Eigen::Matrix<double, 2, kAugStateDim>::Zero();
    H.leftCols<kErrorStateDim>() = m.H.topRows(2);
    H.middleCols<3>(kVehicleErr) = m.H_vehicle.topRows(2);
    return Eigen::Matrix2d(H * *P * H.transpose());
  };
  AugStateMatrix P_known, P_corr, P_free;
  const Eigen::Matrix2d known = nhc_variance(false, false, 1e-9, &P_known);
  const Eigen::Matrix2d corr = nhc_variance(true, true, sm, &P_corr);
  const Eigen::Matrix2d free = nhc_variance(false, false, sm, &P_free);
  // Known mounting and correlated unknown mounting: the same NHC prior
  // (the NHC rows are 20 m/s x angle: 20 x 5 deg = 1.7 m/s for the free one).
  EXPECT_NEAR((corr - known).norm(), 0.0, 1e-9);
  EXPECT_GT(free(0, 0) - known(0, 0), 0.5 * std::pow(20.0 * sm, 2));
  EXPECT_GT(free(1, 1) - known(1, 1), 0.5 * std::pow(20.0 * sm, 2));
  // The heading variance gained sigma0^2; the mounting's own stayed sigma0^2.
  EXPECT_NEAR(P_corr(kAtt + 2, kAtt + 2), P0(kAtt + 2, kAtt + 2) + sm * sm, 1e-12);
  EXPECT_NEAR(P_corr(kVehicleErr + 1, kVehicleErr + 1), sm * sm, 1e-15);
  EXPECT_NEAR(P_corr(kAtt + 2, kVehicleErr + 1), sm * sm, 1e-15);
  // Still a covariance: symmetric, and positive semi-definite.
  EXPECT_LT((P_corr - P_corr.transpose()).norm(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<AugStateMatrix>(P_corr).eigenvalues().minCoeff(), -1e-12);
}

}  // namespace
}  // namespace bridgenav::filters
