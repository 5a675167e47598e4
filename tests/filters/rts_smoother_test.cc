// The RTS pass (filters/rts_smoother.h) on a linear Gaussian model run in
// closed loop, as the filter runs: it equals the dense batch solution (the
// minimiser of the prior, process and measurement terms, and the inverse of
// its information matrix), to rounding.
#include "filters/rts_smoother.h"

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "filters/covariance.h"
#include "sim/random.h"

namespace bridgenav::filters {
namespace {

constexpr int kN = kAugStateDim;
constexpr int kHeadDim = kGnssErr;
constexpr int kTail = kN - kHeadDim;
constexpr int kMeas = 6;
using Head = Eigen::Matrix<double, kHeadDim, kHeadDim>;
using Tail = Eigen::Matrix<double, kTail, 1>;
using MatX = Eigen::MatrixXd;

struct Step {
  double t;
  double gap;  // since the previous step
  bool kept;   // the recorder keeps a node here (else the correction is folded)
  std::vector<Head> heads;  // covariance steps before the node (applied in order)
  std::vector<Tail> tails;
  std::vector<AugStateMatrix> Qs;
  bool measured;
  Eigen::Matrix<double, kMeas, 1> y;
};

struct Problem {
  AugState m0;
  AugStateMatrix P0;
  Eigen::Matrix<double, kMeas, kN> H;
  Eigen::Matrix<double, kMeas, kMeas> R;
  std::vector<Step> steps;
};

AugStateMatrix RandomSpd(std::mt19937* rng, double scale) {
  bridgenav::sim::Normal n(0.0, 1.0);
  AugStateMatrix A;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) A(i, j) = n(*rng);
  }
  return scale * (A * A.transpose() / kN + 0.1 * AugStateMatrix::Identity());
}

AugStateMatrix BlockDiag(const Head& h, const Tail& d) {
  AugStateMatrix Phi = AugStateMatrix::Zero();
  Phi.topLeftCorner<kHeadDim, kHeadDim>() = h;
  Phi.bottomRightCorner<kTail, kTail>().diagonal() = d;
  return Phi;
}

// Process noise with the transition's block structure (as the filter's).
AugStateMatrix BlockQ(std::mt19937* rng) {
  AugStateMatrix Q = RandomSpd(rng, 0.05);
  Q.topRightCorner<kHeadDim, kTail>().setZero();
  Q.bottomLeftCorner<kTail, kHeadDim>().setZero();
  return Q;
}

// Node times (recorder interval 1 s): a measured step 1 s after the
// previous kept node (kept; no periodic node before it), an unmeasured one
// 2 s after (the recorder's periodic node) and, with `folded`, measured
// steps 0.3 s apart between them (folded into the segment: 0.3, 0.6, then
// kept at 1.0).
Problem MakeProblem(unsigned seed, int steps, bool folded = false) {
  std::mt19937 rng(seed);
  bridgenav::sim::Normal n(0.0, 1.0);
  Problem p;
  for (int i = 0; i < kN; ++i) p.m0(i) = n(rng);
  p.P0 = RandomSpd(&rng, 1.0);
  for (int i = 0; i < kMeas; ++i) {
    for (int j = 0; j < kN; ++j) p.H(i, j) = n(rng);
  }
  p.R = RandomSpd(&rng, 0.2).topLeftCorner<kMeas, kMeas>();
  double t = 0.0;
  int in_segment = 0;  // folded steps since the last kept node
  for (int k = 0; k < steps; ++k) {
    Step s;
    if (folded && k % 4 != 3 && in_segment < 2) {
      s.measured = true;
      s.gap = 0.3;
      s.kept = false;
      ++in_segment;
    } else {
      s.measured = k % 3 != 1 || in_segment > 0;
      s.gap = in_segment > 0 ? 1.0 - 0.3 * in_segment : (s.measured ? 1.0 : 2.0);
      s.kept = true;
      in_segment = 0;
    }
    t += s.gap;
    s.t = t;
    const int substeps = 1 + k % 2;  // aggregated transitions too
    for (int j = 0; j < substeps; ++j) {
      Head h = Head::Identity();
      for (int a = 0; a < kHeadDim; ++a) {
        for (int b = 0; b < kHeadDim; ++b) h(a, b) += 0.08 * n(rng);
      }
      Tail d;
      for (int a = 0; a < kTail; ++a) d(a) = 0.9 + 0.05 * n(rng);
      s.heads.push_back(h);
      s.tails.push_back(d);
      s.Qs.push_back(BlockQ(&rng));
    }
    for (int i = 0; i < kMeas; ++i) s.y(i) = 3.0 * n(rng);
    p.steps.push_back(s);
  }
  return p;
}

// The closed-loop filter over the problem, recorded as InsGnssFilter does:
// the nominal x moves by the dynamics, the error estimate dx is fed back
// (x+ = x- - dx), z = y - H x- ~ (-H) dx. Returns the nominal after each node.
// `dense`: 1 reports every transition as a dense Phi (the filter's second
// 1GMP states), 2 alternates dense and head/tail ones.
std::vector<AugState> RunClosedLoop(const Problem& p, RtsRecorder* rec, int reset_at = -1,
                                    int dense = 0) {
  AugState x = p.m0;
  AugStateMatrix P = p.P0;
  rec->Start(0.0, P);
  std::vector<AugState> nominal{x};
  for (size_t k = 0; k < p.steps.size(); ++k) {
    const Step& s = p.steps[k];
    for (size_t j = 0; j < s.heads.size(); ++j) {
      const AugStateMatrix Phi = BlockDiag(s.heads[j], s.tails[j]);
      x = Phi * x;
      PropagateCovariance<kN>(Phi, s.Qs[j], &P);
      // Earlier covariance steps half-way (no periodic node there).
      const double tj = j + 1 < s.heads.size() ? s.t - 0.5 * s.gap : s.t;
      if (dense == 1 || (dense == 2 && (k + j) % 2 == 0)) {
        rec->Transition(Phi, tj, P);
      } else {
        rec->Transition(s.heads[j], s.tails[j], tj, P);
      }
    }
    if (static_cast<int>(k) == reset_at) {
      rec->Reset(s.t, P);
    } else if (s.measured) {
      const MeasVector z = s.y - p.H * x;
      const MeasJacobianN<kN> Hf = -p.H;
      const MeasMatrix R = p.R;
      const MeasMatrix S = InnovationCovariance<kN>(P, Hf, R);
      const AugStateMatrix prior = P;
      const AugState dx = KalmanUpdate<kN>(z, Hf, R, S, &P);
      x -= dx;
      rec->Correction(s.t, prior, dx, P);
    }
    nominal.push_back(x);
  }
  rec->Finish();
  return nominal;
}

// The dense batch problem over states x_0..x_K: its minimiser and the
// inverse of its information matrix.
void SolveBatch(const Problem& p, std::vector<AugState>* x, std::vector<AugStateMatrix>* cov) {
  const int K = static_cast<int>(p.steps.size());
  const int dim = kN * (K + 1);
  MatX A = MatX::Zero(dim, dim);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(dim);
  const AugStateMatrix I0 = p.P0.inverse();
  A.block<kN, kN>(0, 0) += I0;
  b.segment<kN>(0) += I0 * p.m0;
  const Eigen::Matrix<double, kMeas, kMeas> Ri = p.R.inverse();
  for (int k = 1; k <= K; ++k) {
    const Step& s = p.steps[k - 1];
    AugStateMatrix Phi = AugStateMatrix::Identity(), Q = AugStateMatrix::Zero();
    for (size_t j = 0; j < s.heads.size(); ++j) {
      const AugStateMatrix Pj = BlockDiag(s.heads[j], s.tails[j]);
      Phi = (Pj * Phi).eval();
      Q = (Pj * Q * Pj.transpose() + s.Qs[j]).eval();
    }
    // (x_k - Phi x_{k-1})^T Q^-1 (...)
    const AugStateMatrix Qi = Q.inverse();
    const int a = kN * (k - 1), c = kN * k;
    A.block<kN, kN>(a, a) += Phi.transpose() * Qi * Phi;
    A.block<kN, kN>(a, c) -= Phi.transpose() * Qi;
    A.block<kN, kN>(c, a) -= Qi * Phi;
    A.block<kN, kN>(c, c) += Qi;
    if (s.measured) {
      A.block<kN, kN>(c, c) += p.H.transpose() * Ri * p.H;
      b.segment<kN>(c) += p.H.transpose() * Ri * s.y;
    }
  }
  const Eigen::LDLT<MatX> ldlt(A);
  const Eigen::VectorXd sol = ldlt.solve(b);
  const MatX Ainv = ldlt.solve(MatX::Identity(dim, dim));
  for (int k = 0; k <= K; ++k) {
    x->push_back(sol.segment<kN>(kN * k));
    cov->push_back(Ainv.block<kN, kN>(kN * k, kN * k));
  }
}

// The kept nodes against the batch solution at their steps; `folded`
// corrections in between enter through the recorder's composition.
void ExpectEqualsBatch(const Problem& p) {
  RtsRecorder rec(1.0);
  const std::vector<AugState> nominal = RunClosedLoop(p, &rec);
  RtsNodes& nodes = rec.nodes();
  // The start, then one node per kept step (periodic ones at the unmeasured
  // steps); the other corrections folded.
  std::vector<size_t> at{0};  // nominal/batch index of each node
  size_t folded = 0;
  for (size_t k = 0; k < p.steps.size(); ++k) {
    if (p.steps[k].kept) {
      at.push_back(k + 1);
    } else {
      ++folded;
    }
  }
  ASSERT_EQ(nodes.size(), at.size());
  EXPECT_EQ(rec.folded().size(), folded);
  for (size_t i = 1; i < nodes.size(); ++i) {
    const Step& s = p.steps[at[i] - 1];
    EXPECT_NEAR(nodes[i].t, s.t, 1e-12);
    EXPECT_EQ(nodes[i].dx.isZero(), !s.measured) << i;
  }
  EXPECT_EQ(SmoothRts(&nodes), 0);
  std::vector<AugState> xb;
  std::vector<AugStateMatrix> Pb;
  SolveBatch(p, &xb, &Pb);
  double max_x = 0.0, max_p = 0.0;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const size_t k = at[i];
    const AugState xs = nominal[k] - nodes[i].e;  // truth = x+ - e
    max_x = std::max(max_x, (xs - xb[k]).cwiseAbs().maxCoeff() / xb[k].cwiseAbs().maxCoeff());
    max_p = std::max(max_p, (nodes[i].P - Pb[k]).cwiseAbs().maxCoeff() /
                                Pb[k].cwiseAbs().maxCoeff());
  }
  // Rounding of a 27 x 10 dense solve against the recursion: 1e-8 relative.
  EXPECT_LT(max_x, 1e-8);
  EXPECT_LT(max_p, 1e-8);
  // Not the filter's own answer: the pass moved the earlier nodes.
  EXPECT_GT(nodes[1].e.norm(), 1e-3);
}

TEST(RtsSmootherTest, EqualsTheDenseBatchSolutionOfALinearModel) {
  ExpectEqualsBatch(MakeProblem(7, 9));
}

TEST(RtsSmootherTest, FoldedCorrectionsKeepTheKeptNodesExact) {
  const Problem p = MakeProblem(5, 12, true);
  int folded = 0;
  for (const Step& s : p.steps) folded += s.kept ? 0 : 1;
  ASSERT_GE(folded, 4);
  ExpectEqualsBatch(p);
  // Between kept nodes the output takes the folded corrections off: the
  // smoothed state (nominal - e) does not jump where the nominal does, e
  // drops by the correction dx at its time (15 states, total biases).
  RtsRecorder rec(1.0);
  RunClosedLoop(p, &rec);
  SmoothRts(&rec.nodes());
  ASSERT_FALSE(rec.folded().empty());
  for (const RtsFolded& f : rec.folded()) {
    size_t hint = 0, folded_hint = 0;
    ErrorState before, after;
    ErrorStateMatrix P;
    ASSERT_TRUE(SmoothedErrorAt(rec, f.t - 1e-7, &hint, &folded_hint, &before, &P));
    ASSERT_TRUE(SmoothedErrorAt(rec, f.t, &hint, &folded_hint, &after, &P));
    const ErrorState dx15 = TotalErrorVector(f.dx);
    EXPECT_LT((before - after - dx15).norm(), 1e-5 * (1.0 + dx15.norm())) << f.t;
  }
}

TEST(RtsSmootherTest, InactiveStatesDropOut) {
  // The filter's unused augmented rows are zero: the pass works on the rest
  // and leaves them at zero.
  Problem p = MakeProblem(11, 5);
  constexpr int kUnused = kN - 3;
  p.P0.row(kUnused).setZero();
  p.P0.col(kUnused).setZero();
  p.m0(kUnused) = 0.0;
  for (Step& s : p.steps) {
    for (AugStateMatrix& Q : s.Qs) {
      Q.row(kUnused).setZero();
      Q.col(kUnused).setZero();
    }
  }
  p.H.col(kUnused).setZero();
  RtsRecorder rec(1.0);
  RunClosedLoop(p, &rec);
  SmoothRts(&rec.nodes());
  for (const RtsNode& n : rec.nodes()) {
    ASSERT_TRUE(n.e.allFinite());
    EXPECT_EQ(n.e(kUnused), 0.0);
    EXPECT_EQ(n.P(kUnused, kUnused), 0.0);
  }
}

// Dense transitions (and dense ones mixed with head/tail ones between two
// nodes) give the same smoothed errors and covariances as the head/tail form.
TEST(RtsSmootherTest, DenseTransitionsEqualTheBlockForm) {
  const Problem p = MakeProblem(4, 10, /*folded=*/true);
  RtsRecorder block(1.0), dense(1.0), mixed(1.0);
  RunClosedLoop(p, &block);
  RunClosedLoop(p, &dense, -1, 1);
  RunClosedLoop(p, &mixed, -1, 2);
  SmoothRts(&block.nodes());
  SmoothRts(&dense.nodes());
  SmoothRts(&mixed.nodes());
  ASSERT_EQ(block.nodes().size(), dense.nodes().size());
  ASSERT_EQ(block.nodes().size(), mixed.nodes().size());
  ASSERT_GT(block.nodes().size(), 3u);
  for (size_t k = 0; k < block.nodes().size(); ++k) {
    for (const RtsRecorder* r : {&dense, &mixed}) {
      EXPECT_LT((r->nodes()[k].e - block.nodes()[k].e).norm(), 1e-10) << k;
      EXPECT_LT((r->nodes()[k].P - block.nodes()[k].P).cwiseAbs().maxCoeff(), 1e-10) << k;
    }
  }
}

TEST(RtsSmootherTest, ARestartsTheChainAndInterpolatesBetweenNodes) {
  const Problem p = MakeProblem(3, 8);
  RtsRecorder whole(1.0), cut(1.0);
  RunClosedLoop(p, &whole, 3);  // step 3 (node 4) re-initialises
  EXPECT_EQ(SmoothRts(&whole.nodes()), 1);
  EXPECT_TRUE(whole.nodes()[3].e.isZero());  // the node before the reset: filtered
  EXPECT_FALSE(whole.nodes()[2].e.isZero());
  // The nodes before the reset equal a pass over them alone.
  Problem head = p;
  head.steps.resize(3);
  RunClosedLoop(head, &cut);
  SmoothRts(&cut.nodes());
  for (size_t k = 0; k < cut.nodes().size(); ++k) {
    EXPECT_LT((whole.nodes()[k].e - cut.nodes()[k].e).norm(), 1e-12) << k;
  }
  // Half-way between nodes 1 and 2: the mean of e after node 1 and e before
  // node 2, in the 15 states with the total biases.
  const RtsNodes& n = whole.nodes();
  size_t hint = 0, folded_hint = 0;
  ErrorState e;
  ErrorStateMatrix P;
  ASSERT_TRUE(SmoothedErrorAt(whole, 0.5 * (n[1].t + n[2].t), &hint, &folded_hint, &e, &P));
  const AugState mid = 0.5 * (n[1].e + n[2].e_prior);
  EXPECT_NEAR(e(kPos), mid(kPos), 1e-12);
  EXPECT_NEAR(e(kBg), mid(kBg) + mid(kTurnOnBg) + mid(kSecondGmBg), 1e-12);
  EXPECT_NEAR(P(kPos, kPos), 0.5 * (n[1].P(kPos, kPos) + n[2].P(kPos, kPos)), 1e-12);
  hint = folded_hint = 0;
  EXPECT_FALSE(SmoothedErrorAt(whole, -1.0, &hint, &folded_hint, &e, &P));
}

}  // namespace
}  // namespace bridgenav::filters
