// Fast tests of the IMU error model: determinism, components, quantisation,
// turn-on bias, profiles. The noise statistics are in noise_stat_test.cc.
#include "sim/imu_error_model.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "core/units.h"
#include "sim/gauss_markov.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::sim {
namespace {

std::vector<ImuSample> StaticIdeal(size_t n, double dt) {
  std::vector<ImuSample> v(n);
  for (size_t k = 0; k < n; ++k) {
    v[k].t = 1e9 + (k + 1) * dt;
    v[k].dt = dt;
    v[k].dtheta = Eigen::Vector3d(0.0, 5.2e-5, 5.2e-5) * dt;
    v[k].dvel = Eigen::Vector3d(0.0, 0.0, 9.806) * dt;
  }
  return v;
}

using ::bridgenav::testing::TempDir;

std::string TempFile(const TempDir& dir, const std::string& name,
                     const std::string& content) {
  const std::string path = dir.File(name);
  std::ofstream(path) << content;
  return path;
}

TEST(ImuErrorModel, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const ImuErrorModel model(MicroIbbLikeProfile());
  const auto ideal = StaticIdeal(2000, 0.005);
  const auto a = model.Corrupt(ideal, 7);
  const auto b = model.Corrupt(ideal, 7);
  const auto c = model.Corrupt(ideal, 8);
  ASSERT_EQ(a.size(), ideal.size());
  int same_ab = 0, same_ac = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    same_ab += a[k].dtheta == b[k].dtheta && a[k].dvel == b[k].dvel;
    same_ac += a[k].dtheta == c[k].dtheta && a[k].dvel == c[k].dvel;
    EXPECT_EQ(a[k].t, ideal[k].t);
    EXPECT_EQ(a[k].dt, ideal[k].dt);
  }
  EXPECT_EQ(same_ab, 2000);
  EXPECT_EQ(same_ac, 0);
}

TEST(ImuErrorModel, ZeroProfileIsIdentity) {
  const ImuErrorModel model(ZeroImuErrorProfile());
  const auto ideal = StaticIdeal(100, 0.005);
  const auto out = model.Corrupt(ideal, 3);
  for (size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].dtheta, ideal[k].dtheta);
    EXPECT_EQ(out[k].dvel, ideal[k].dvel);
  }
}

TEST(ImuErrorModel, OutputIsTheSumOfItsComponentsWithoutQuantisation) {
  ImuErrorProfile p = MicroIbbLikeProfile();
  p.quantization_mode = QuantizationMode::kNone;
  p.gyro.scale_factor = Eigen::Vector3d(1000e-6, -500e-6, 200e-6);
  p.gyro.misalignment << 1e-3, -2e-3, 0.5e-3, 0, 0, 1e-3;
  const ImuErrorModel model(p);
  const auto ideal = StaticIdeal(500, 0.005);
  ImuErrorComponents c;
  const auto out = model.Corrupt(ideal, 11, &c);
  ASSERT_EQ(c.gyro_gm.size(), ideal.size());
  const Eigen::Matrix3d S = p.gyro.SensitivityMatrix();
  EXPECT_DOUBLE_EQ(S(0, 0), 1.001);
  EXPECT_DOUBLE_EQ(S(0, 1), 1e-3);
  EXPECT_DOUBLE_EQ(S(2, 1), 1e-3);
  for (size_t k = 0; k < out.size(); ++k) {
    const double dt = ideal[k].dt;
    const Eigen::Vector3d g = S * ideal[k].dtheta +
                              (c.gyro_turn_on + c.gyro_gm[k] + c.gyro_gm2[k]) * dt +
                              c.gyro_white_dtheta[k];
    const Eigen::Vector3d a = ideal[k].dvel +
                              (c.accel_turn_on + c.accel_gm[k] + c.accel_gm2[k]) * dt +
                              c.accel_white_dvel[k];
    EXPECT_LT((out[k].dtheta - g).norm(), 1e-18);
    EXPECT_LT((out[k].dvel - a).norm(), 1e-15);
  }
}

TEST(ImuErrorModel, TurnOnBiasWithinBoundsAndVariesWithSeed) {
  const ImuErrorProfile p = MicroIbbLikeProfile();
  const ImuErrorModel model(p);
  const auto ideal = StaticIdeal(2, 0.005);
  Eigen::Vector3d first;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    ImuErrorComponents c;
    model.Corrupt(ideal, seed, &c);
    EXPECT_LE(c.gyro_turn_on.cwiseAbs().maxCoeff(), p.gyro.turn_on_bias_max);
    EXPECT_LE(c.accel_turn_on.cwiseAbs().maxCoeff(), p.accel.turn_on_bias_max);
    if (seed == 1) {
      first = c.gyro_turn_on;
    } else {
      EXPECT_NE(c.gyro_turn_on, first);
    }
  }
}

TEST(ImuErrorModel, AccumulatedQuantisationIsOnTheLsbGridAndDoesNotDrift) {
  ImuErrorProfile p = ZeroImuErrorProfile();
  p.quantization_mode = QuantizationMode::kAccumulated;
  p.gyro.quantization_lsb = 8.75e-3 * kDegToRad;
  p.accel.quantization_lsb = MilliGToMps2(2.0);
  const ImuErrorModel model(p);
  const double dt = 0.005;
  const auto ideal = StaticIdeal(20000, dt);
  const auto out = model.Corrupt(ideal, 1);
  const double lsb_g = p.gyro.quantization_lsb * dt, lsb_a = p.accel.quantization_lsb * dt;
  Eigen::Vector3d sum_err_g = Eigen::Vector3d::Zero(), sum_err_a = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < out.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double ng = out[k].dtheta[i] / lsb_g, na = out[k].dvel[i] / lsb_a;
      EXPECT_NEAR(ng, std::round(ng), 1e-6);
      EXPECT_NEAR(na, std::round(na), 1e-6);
    }
    sum_err_g += out[k].dtheta - ideal[k].dtheta;
    sum_err_a += out[k].dvel - ideal[k].dvel;
    // The carried residual bounds the summed error by half an LSB.
    EXPECT_LE(sum_err_g.cwiseAbs().maxCoeff(), 0.5 * lsb_g * (1 + 1e-9));
    EXPECT_LE(sum_err_a.cwiseAbs().maxCoeff(), 0.5 * lsb_a * (1 + 1e-9));
  }
  // Plain rounding of a constant sub-LSB rate loses it entirely: the gyro y
  // rate 5.2e-5 rad/s is 0.34 LSB, so every sample rounds to zero.
  p.quantization_mode = QuantizationMode::kRounding;
  const auto rounded = ImuErrorModel(p).Corrupt(ideal, 1);
  EXPECT_EQ(rounded[100].dtheta.y(), 0.0);
}

TEST(ImuErrorModel, IrregularSamplingScalesWhiteNoiseWithSqrtDt) {
  // Alternating dt of 5 ms and 20 ms (drop-outs): the white increment std is
  // N sqrt(dt), so the ratio of the two groups' std is 2. With 20000
  // samples per group the ratio has relative std sqrt(2 / (2 * 20000)) =
  // 0.7%; tolerance 3.5%.
  ImuErrorProfile p = ZeroImuErrorProfile();
  p.gyro.white_noise = MicroIbbLikeProfile().gyro.white_noise;
  std::vector<ImuSample> ideal(40000);
  double t = 0.0;
  for (size_t k = 0; k < ideal.size(); ++k) {
    ideal[k].dt = k % 2 ? 0.020 : 0.005;
    t += ideal[k].dt;
    ideal[k].t = t;
  }
  const auto out = ImuErrorModel(p).Corrupt(ideal, 12);
  double ss[2] = {0, 0};
  for (size_t k = 0; k < out.size(); ++k) ss[k % 2] += out[k].dtheta.squaredNorm();
  const double ratio = std::sqrt(ss[1] / ss[0]);
  EXPECT_NEAR(ratio, 2.0, 0.07);
}

TEST(GaussMarkov, DiscretisationMatchesTheClosedForm) {
  const GaussMarkovStep s = DiscretiseGaussMarkov(2.0, 100.0, 0.5);
  EXPECT_DOUBLE_EQ(s.phi, std::exp(-0.005));
  EXPECT_NEAR(s.w_std * s.w_std, 4.0 * (1.0 - std::exp(-0.01)), 1e-15);
}

TEST(ImuErrorProfile, DataFileEqualsTheBuiltInDefault) {
  const StatusOr<ImuErrorProfile> f =
      LoadImuErrorProfile(std::string(BRIDGENAV_SOURCE_DIR) + "/data/profiles/micro_ibb_like.yaml");
  ASSERT_TRUE(f.ok()) << f.status().message();
  const ImuErrorProfile d = MicroIbbLikeProfile();
  EXPECT_EQ(f->name, d.name);
  EXPECT_EQ(f->sample_rate_hz, d.sample_rate_hz);
  EXPECT_EQ(f->quantization_mode, d.quantization_mode);
  EXPECT_EQ(f->turn_on_bias_distribution, d.turn_on_bias_distribution);
  for (const auto& [a, b] : {std::make_pair(&f->gyro, &d.gyro), std::make_pair(&f->accel, &d.accel)}) {
    EXPECT_NEAR(a->white_noise, b->white_noise, 1e-15);
    EXPECT_NEAR(a->quantization_lsb, b->quantization_lsb, 1e-15);
    EXPECT_NEAR(a->turn_on_bias_max, b->turn_on_bias_max, 1e-15);
    EXPECT_LT((a->gm_sigma - b->gm_sigma).norm(), 1e-15);
    EXPECT_LT((a->gm_tc_s - b->gm_tc_s).norm(), 1e-12);
    EXPECT_LT((a->gm2_sigma - b->gm2_sigma).norm(), 1e-15);
    EXPECT_LT((a->gm2_tc_s - b->gm2_tc_s).norm(), 1e-12);
    EXPECT_EQ(a->scale_factor, b->scale_factor);
    EXPECT_EQ(a->misalignment, b->misalignment);
  }
}

TEST(ImuErrorProfile, YamlRoundTrip) {
  const TempDir temp_dir("bridgenav_sim");
  ImuErrorProfile p = MicroIbbLikeProfile();
  p.quantization_mode = QuantizationMode::kRounding;
  p.turn_on_bias_distribution = TurnOnBiasDistribution::kNormal;
  p.accel.scale_factor = Eigen::Vector3d(100e-6, 200e-6, -300e-6);
  p.accel.misalignment << 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3;
  const std::string path =
      TempFile(temp_dir, "roundtrip_imu.yaml", ImuErrorProfileToYaml(p));
  const StatusOr<ImuErrorProfile> q = LoadImuErrorProfile(path);
  ASSERT_TRUE(q.ok()) << q.status().message();
  EXPECT_EQ(q->quantization_mode, QuantizationMode::kRounding);
  EXPECT_EQ(q->turn_on_bias_distribution, TurnOnBiasDistribution::kNormal);
  EXPECT_NEAR(q->gyro.white_noise, p.gyro.white_noise, 1e-15);
  EXPECT_LT((q->accel.gm_sigma - p.accel.gm_sigma).norm(), 1e-15);
  EXPECT_LT((q->accel.scale_factor - p.accel.scale_factor).norm(), 1e-15);
  EXPECT_LT((q->accel.misalignment - p.accel.misalignment).norm(), 1e-15);
}

TEST(ImuErrorProfile, StrictErrorsNameFileLineAndKey) {
  const TempDir temp_dir("bridgenav_sim");
  const std::string unknown =
      TempFile(temp_dir, "unknown_key.yaml",
               "name: x\ngyro:\n  white_noise_dps_per_sqrt_hz: 0.03\n"
               "  white_noise_dps: 0.03\n");
  const StatusOr<ImuErrorProfile> a = LoadImuErrorProfile(unknown);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.status().message().find("unknown_key.yaml:4"), std::string::npos)
      << a.status().message();
  EXPECT_NE(a.status().message().find("gyro.white_noise_dps"), std::string::npos);

  const std::string negative = TempFile(temp_dir, "negative.yaml",
                                        "accel:\n  gm_correlation_time_s: [1, -2, 3]\n");
  const StatusOr<ImuErrorProfile> b = LoadImuErrorProfile(negative);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("accel.gm_correlation_time_s"), std::string::npos)
      << b.status().message();

  const std::string wrong_len =
      TempFile(temp_dir, "wrong_len.yaml", "accel:\n  gm_sigma_mg: [1, 2]\n");
  const StatusOr<ImuErrorProfile> c = LoadImuErrorProfile(wrong_len);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("wrong_len.yaml:2"), std::string::npos)
      << c.status().message();
}

}  // namespace
}  // namespace bridgenav::sim

namespace bridgenav::sim {
namespace {

// The profile -> noise-model conversion (sim::TrueNoiseModel): white noise as
// is, the two 1GMP components moment-matched (variance and ACF area), the
// file round-trips through the strict reader.
TEST(TrueNoiseModelTest, MicroIbbLikeProfileConvertsWithMomentMatching) {
  const ImuErrorProfile p = MicroIbbLikeProfile();
  const ImuNoiseModel m = TrueNoiseModel(p);
  EXPECT_EQ(m.rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(m.gyro[0].white_noise_density, DegToRad(0.03));
  EXPECT_NEAR(m.accel[0].white_noise_density, 220e-6 * 9.80665, 1e-9);
  // Gyro x: s1 = 0.010 dps, Tc1 = 1700 s; s2 = 0.006 dps, Tc2 = 20 s.
  const double v1 = std::pow(DegToRad(0.010), 2), v2 = std::pow(DegToRad(0.006), 2);
  EXPECT_NEAR(m.gyro[0].gm_sigma, std::sqrt(v1 + v2), 1e-15);
  const double tc = (v1 * 1700.0 + v2 * 20.0) / (v1 + v2);
  EXPECT_NEAR(1.0 / m.gyro[0].gm_beta_per_s, tc, 1e-9);
  EXPECT_NEAR(tc, 1255.3, 0.1);  // the value quoted in docs/simulator.md
  // Integral of the ACF (s^2 Tc summed) is preserved on every axis.
  for (int i = 0; i < 3; ++i) {
    const double area = p.accel.gm_sigma[i] * p.accel.gm_sigma[i] * p.accel.gm_tc_s[i] +
                        p.accel.gm2_sigma[i] * p.accel.gm2_sigma[i] * p.accel.gm2_tc_s[i];
    EXPECT_NEAR(m.accel[i].gm_sigma * m.accel[i].gm_sigma / m.accel[i].gm_beta_per_s, area,
                1e-12 * area);
  }
  EXPECT_EQ(m.axes, NoiseModelAxes::kSensor);
  ASSERT_TRUE(m.gyro[0].informative.quantization.has_value());
  EXPECT_NEAR(*m.gyro[0].informative.quantization, DegToRad(8.75e-3) * 0.005 / std::sqrt(12.0), 1e-15);
  EXPECT_EQ(m.gyro[2].method, "truth_moment_matched");
  EXPECT_NEAR(TurnOnBiasSigma(p, p.gyro), DegToRad(0.5) / std::sqrt(3.0), 1e-15);

  const ::bridgenav::testing::TempDir tmp("bridgenav_truenoise");
  ASSERT_TRUE(WriteNoiseModel(m, tmp.File("n.yaml")).ok());
  const StatusOr<ImuNoiseModel> back = ReadNoiseModel(tmp.File("n.yaml"));
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->gyro[1].gm_beta_per_s, m.gyro[1].gm_beta_per_s);
  EXPECT_EQ(back->accel[2].white_noise_density, m.accel[2].white_noise_density);
  // The ideal IMU converts to an all-zero model, which is still valid.
  EXPECT_TRUE(ValidateNoiseModel(TrueNoiseModel(ZeroImuErrorProfile())).ok());
}

}  // namespace
}  // namespace bridgenav::sim
