// The covariance helper (filters/covariance.h): the block propagation with a
// diagonal tail equals the full Phi P Phi^T + Qd.
#include <random>

#include <gtest/gtest.h>

#include "filters/covariance.h"
#include "sim/random.h"

namespace bridgenav::filters {
namespace {

TEST(CovarianceTest, DiagonalTailPropagationEqualsTheFullProduct) {
  constexpr int N = 27, M = 21, T = N - M;
  std::mt19937 gen(5);
  bridgenav::sim::Normal n01;
  Eigen::Matrix<double, N, N> G;
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) G(i, j) = n01(gen);
  }
  SquareMatrix<N> P = G * G.transpose() + SquareMatrix<N>::Identity();
  SquareMatrix<M> A, Q;
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < M; ++j) {
      A(i, j) = (i == j ? 1.0 : 0.0) + 0.05 * n01(gen);
      Q(i, j) = 0.0;
    }
  }
  Eigen::Matrix<double, M, M> L = Eigen::Matrix<double, M, M>::Random();
  Q = 0.01 * L * L.transpose();
  Eigen::Matrix<double, T, 1> d, q;
  for (int i = 0; i < T; ++i) {
    d(i) = 0.9 + 0.02 * i;
    q(i) = 0.003 * (i + 1);
  }
  SquareMatrix<N> Phi = SquareMatrix<N>::Zero(), Qd = SquareMatrix<N>::Zero();
  Phi.topLeftCorner<M, M>() = A;
  Phi.bottomRightCorner<T, T>() = d.asDiagonal();
  Qd.topLeftCorner<M, M>() = Q;
  Qd.bottomRightCorner<T, T>() = q.asDiagonal();
  SquareMatrix<N> full = P, blocks = P;
  PropagateCovariance(Phi, Qd, &full);
  PropagateCovarianceDiagonalTail<N, M>(A, Q, d, q, &blocks);
  // Entries O(10-100); the two orders of summation differ by round-off.
  EXPECT_LT((full - blocks).cwiseAbs().maxCoeff(), 1e-12 * full.cwiseAbs().maxCoeff());
  EXPECT_EQ((blocks - blocks.transpose()).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace bridgenav::filters
