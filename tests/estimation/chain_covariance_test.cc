// ComputeChainCovariance (estimation/chain_covariance.h) against
// ceres::Covariance on a small nonlinear chain: 25 stages of a Euclidean
// 3-vector and an Eigen quaternion (ceres::EigenQuaternionManifold, so the
// tangent-space handling is exercised), a 2-dimensional border touching
// every transition, a prior, unary measurements with a Huber loss (some
// outside its quadratic zone, so the loss's Jacobian correction is in play)
// and nonlinear transitions. Both invert the same J^T J, so they must agree
// to round-off: 1e-9 of the largest entry of each block (measured: 4e-14).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include "estimation/chain_covariance.h"
#include "sim/random.h"

namespace bridgenav::estimation {
namespace {

struct StagePrior {
  template <typename T>
  bool operator()(const T* x, const T* q, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (x[k] - T(0.1 * k)) / T(0.5);
    // 2 vec(q) of the identity prior, sigma 0.1 rad.
    for (int k = 0; k < 3; ++k) r[3 + k] = T(20.0) * q[k] * (q[3] < T(0) ? T(-1) : T(1));
    return true;
  }
};

struct Measurement {
  double z[3];
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (x[k] - T(z[k])) / T(0.2);
    return true;
  }
};

// x_{i+1} = x_i + R(q_i) u + [g0, g1, 0], q_{i+1} = q_i * dq (whitened).
struct Transition {
  double u[3];
  template <typename T>
  bool operator()(const T* x0, const T* q0, const T* x1, const T* q1, const T* g, T* r) const {
    const T q0w[4] = {q0[3], q0[0], q0[1], q0[2]};  // ceres rotation: w x y z
    const T uu[3] = {T(u[0]), T(u[1]), T(u[2])};
    T ru[3];
    ceres::QuaternionRotatePoint(q0w, uu, ru);
    r[0] = (x1[0] - x0[0] - ru[0] - g[0]) / T(0.05);
    r[1] = (x1[1] - x0[1] - ru[1] - g[1]) / T(0.05);
    r[2] = (x1[2] - x0[2] - ru[2]) / T(0.05);
    // Relative rotation conj(q0) q1 against a small constant turn (0.02 rad about z).
    const Eigen::Quaternion<T> a(q0[3], q0[0], q0[1], q0[2]), b(q1[3], q1[0], q1[1], q1[2]);
    const Eigen::Quaternion<T> turn(T(std::cos(0.01)), T(0), T(0), T(std::sin(0.01)));
    Eigen::Quaternion<T> d = turn.conjugate() * a.conjugate() * b;
    const T s = d.w() < T(0) ? T(-1) : T(1);
    for (int k = 0; k < 3; ++k) r[3 + k] = T(2.0 / 0.01) * s * d.vec()[k];
    return true;
  }
};

// A prior on the border through a block that touches a stage with an exactly
// zero derivative (a structural entry of J that is 0: the row belongs to the
// border, and must not be written into a stage's columns).
struct BorderPrior {
  template <typename T>
  bool operator()(const T* x, const T* g, T* r) const {
    r[0] = (g[0] - T(0.25)) / T(2.0) + T(0.0) * x[0];
    r[1] = (g[1] + T(0.15)) / T(2.0);
    return true;
  }
};

struct Chain {
  static constexpr int kStages = 25;
  std::vector<std::array<double, 3>> x;
  std::vector<std::array<double, 4>> q;
  double g[2] = {0.3, -0.2};
  ceres::Problem problem;
  ceres::EigenQuaternionManifold quaternion;

  Chain() : x(kStages), q(kStages), problem(Options()) {
    std::mt19937 gen(42);
    bridgenav::sim::Normal n01;
    for (int i = 0; i < kStages; ++i) {
      for (int k = 0; k < 3; ++k) x[i][k] = i + 0.3 * n01(gen);
      Eigen::Quaterniond qi(Eigen::AngleAxisd(0.02 * i + 0.05 * n01(gen),
                                              Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
      q[i] = {qi.x(), qi.y(), qi.z(), qi.w()};
      problem.AddParameterBlock(x[i].data(), 3);
      problem.AddParameterBlock(q[i].data(), 4, &quaternion);
    }
    problem.AddParameterBlock(g, 2);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<StagePrior, 6, 3, 4>(new StagePrior), nullptr,
        x[0].data(), q[0].data());
    for (int i = 0; i + 1 < kStages; ++i) {
      auto* t = new Transition{{1.0, 0.1 * std::sin(i), 0.05}};
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Transition, 6, 3, 4, 3, 4, 2>(t),
                               nullptr, x[i].data(), q[i].data(), x[i + 1].data(),
                               q[i + 1].data(), g);
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<BorderPrior, 2, 3, 2>(new BorderPrior),
                             nullptr, x[kStages - 1].data(), g);
    for (int i = 3; i < kStages; i += 4) {
      // Residuals of ~2-6 sigma: some beyond the Huber scale of 1.
      auto* m = new Measurement{{x[i][0] + 0.4, x[i][1] - 1.2, x[i][2] + 0.1 * i}};
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Measurement, 3, 3>(m),
                               new ceres::HuberLoss(1.0), x[i].data());
    }
  }
  static ceres::Problem::Options Options() {
    ceres::Problem::Options o;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }
  std::vector<std::vector<double*>> Stages() {
    std::vector<std::vector<double*>> s;
    for (int i = 0; i < kStages; ++i) s.push_back({x[i].data(), q[i].data()});
    return s;
  }
};

void ExpectBlockNear(const Eigen::MatrixXd& got, const Eigen::MatrixXd& want, const char* what,
                     int i) {
  ASSERT_EQ(got.rows(), want.rows());
  ASSERT_EQ(got.cols(), want.cols());
  const double scale = want.cwiseAbs().maxCoeff();
  EXPECT_LE((got - want).cwiseAbs().maxCoeff(), 1e-9 * scale) << what << " stage " << i;
}

TEST(ChainCovarianceTest, MatchesCeresCovarianceInTheTangentSpace) {
  Chain c;
  const StatusOr<ChainCovariance> chain = ComputeChainCovariance(&c.problem, c.Stages(), {c.g});
  ASSERT_TRUE(chain.ok()) << chain.status().message();
  ASSERT_EQ(chain->diagonal.size(), 25u);
  ASSERT_EQ(chain->next.size(), 24u);

  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;  // the reference: no sparsity assumptions
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (int i = 0; i < Chain::kStages; ++i) {
    const double* xi = c.x[i].data();
    const double* qi = c.q[i].data();
    blocks.emplace_back(xi, xi);
    blocks.emplace_back(xi, qi);
    blocks.emplace_back(qi, qi);
    if (i + 1 < Chain::kStages) {
      blocks.emplace_back(xi, c.x[i + 1].data());
      blocks.emplace_back(xi, c.q[i + 1].data());
      blocks.emplace_back(qi, c.x[i + 1].data());
      blocks.emplace_back(qi, c.q[i + 1].data());
    }
  }
  ASSERT_TRUE(cov.Compute(blocks, &c.problem));
  auto get = [&](const double* a, const double* b, int ra, int cb) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(ra, cb);
    EXPECT_TRUE(cov.GetCovarianceBlockInTangentSpace(a, b, m.data()));
    return Eigen::MatrixXd(m);
  };
  double worst = 0.0;
  for (int i = 0; i < Chain::kStages; ++i) {
    const double* xi = c.x[i].data();
    const double* qi = c.q[i].data();
    Eigen::MatrixXd want(6, 6);
    want.topLeftCorner(3, 3) = get(xi, xi, 3, 3);
    want.topRightCorner(3, 3) = get(xi, qi, 3, 3);
    want.bottomLeftCorner(3, 3) = want.topRightCorner(3, 3).transpose();
    want.bottomRightCorner(3, 3) = get(qi, qi, 3, 3);
    ExpectBlockNear(chain->diagonal[i], want, "diagonal", i);
    worst = std::max(worst, (chain->diagonal[i] - want).cwiseAbs().maxCoeff() /
                                want.cwiseAbs().maxCoeff());
    if (i + 1 < Chain::kStages) {
      const double* xj = c.x[i + 1].data();
      const double* qj = c.q[i + 1].data();
      Eigen::MatrixXd next(6, 6);
      next.topLeftCorner(3, 3) = get(xi, xj, 3, 3);
      next.topRightCorner(3, 3) = get(xi, qj, 3, 3);
      next.bottomLeftCorner(3, 3) = get(qi, xj, 3, 3);
      next.bottomRightCorner(3, 3) = get(qi, qj, 3, 3);
      ExpectBlockNear(chain->next[i], next, "next", i);
    }
  }
  std::printf("chain vs ceres::Covariance: largest relative difference %.2e\n", worst);
  // The border matters: without it (g held constant) the covariances shrink.
  c.problem.SetParameterBlockConstant(c.g);
  const StatusOr<ChainCovariance> fixed = ComputeChainCovariance(&c.problem, c.Stages(), {c.g});
  ASSERT_TRUE(fixed.ok());
  EXPECT_LT(fixed->diagonal[12](0, 0), 0.9 * chain->diagonal[12](0, 0));
}

// A residual between stages 2 and 4.
struct Skip {
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = a[k] - b[k];
    return true;
  }
};

TEST(ChainCovarianceTest, RejectsAProblemThatIsNotAChain) {
  Chain c;
  c.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Skip, 3, 3, 3>(new Skip), nullptr,
                             c.x[2].data(), c.x[4].data());
  const StatusOr<ChainCovariance> r = ComputeChainCovariance(&c.problem, c.Stages(), {c.g});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("not a chain"), std::string::npos) << r.status().message();
}

TEST(ChainCovarianceTest, RejectsAFreeBlockLeftOutOfTheLayout) {
  Chain c;
  const StatusOr<ChainCovariance> r = ComputeChainCovariance(&c.problem, c.Stages(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("free parameter blocks"), std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace bridgenav::estimation
