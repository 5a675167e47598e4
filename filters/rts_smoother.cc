#include "filters/rts_smoother.h"

#include <algorithm>

#include <Eigen/Cholesky>
#include <glog/logging.h>

namespace bridgenav::filters {

namespace {

using Dyn = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kAugStateDim, kAugStateDim>;
using DynCols = Eigen::Matrix<double, kAugStateDim, Eigen::Dynamic, 0, kAugStateDim, kAugStateDim>;

// C = P+ Phi^T (P-)^-1 on the states with a positive prior variance (the
// others' columns stay zero): C^T = (P-)^-1 Phi P+ there. Also returns
// C P- C^T.
void RtsGain(const AugStateMatrix& P_post, const AugStateMatrix& Phi,
             const AugStateMatrix& P_prior, AugStateMatrix* C, AugStateMatrix* CPC) {
  int active[kAugStateDim];
  int n = 0;
  for (int i = 0; i < kAugStateDim; ++i) {
    if (P_prior(i, i) > 0.0) active[n++] = i;
  }
  const AugStateMatrix PhiP = Phi * P_post;
  Dyn Pm(n, n);
  Dyn B(n, kAugStateDim);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) Pm(a, b) = P_prior(active[a], active[b]);
    B.row(a) = PhiP.row(active[a]);
  }
  const DynCols Cn = Eigen::LDLT<Dyn>(Pm).solve(B).transpose();
  C->setZero();
  for (int a = 0; a < n; ++a) C->col(active[a]) = Cn.col(a);
  // C P- C^T = C (Phi P+) restricted = Cn B.
  *CPC = Cn * B;
  *CPC = 0.5 * (*CPC + CPC->transpose()).eval();
}

}  // namespace

void RtsRecorder::BeginSegment(const AugStateMatrix& P_post) {
  G_.setIdentity();
  A_.setZero();
  g_.setZero();
  P_last_ = P_post;
}

void RtsRecorder::SetDimension(int n) {
  CHECK(n >= kGnssErr && n <= kAugStateDim) << "RtsRecorder dimension " << n;
  dim_ = n;
}

void RtsRecorder::Start(double t, const AugStateMatrix& P) {
  nodes_.clear();
  folded_.clear();
  finished_ = false;
  head_.setIdentity();
  tail_.setOnes();
  dense_ = false;
  dense_phi_.setIdentity();
  BeginSegment(P);
  RtsNode& n = nodes_.emplace_back();
  n.t = t;
  n.P = P.topLeftCorner(dim_, dim_);
  n.G = RtsMatrix::Zero(dim_, dim_);
  n.A = RtsMatrix::Zero(dim_, dim_);
}

void RtsRecorder::Keep(double t, const AugState& dx, const AugStateMatrix& P_post, bool reset) {
  RtsNode& prev = nodes_.back();
  if (!reset) {
    prev.G = G_.topLeftCorner(dim_, dim_);
    prev.g = g_;
    prev.A = A_.topLeftCorner(dim_, dim_);
  }
  RtsNode& n = nodes_.emplace_back();
  n.t = t;
  n.P = P_post.topLeftCorner(dim_, dim_);
  n.G = RtsMatrix::Zero(dim_, dim_);
  n.A = RtsMatrix::Zero(dim_, dim_);
  n.dx = dx;
  n.reset = reset;
  BeginSegment(P_post);
}

void RtsRecorder::CloseSegment() {
  // e_last = 0 and Ps_last = P+_last: e_kept = g_, Ps_kept = A_ + G_ P+ G_^T.
  RtsNode& prev = nodes_.back();
  prev.G.setZero();
  prev.g = g_;
  const AugStateMatrix A = A_ + G_ * P_last_ * G_.transpose();
  prev.A = A.topLeftCorner(dim_, dim_);
}

void RtsRecorder::Arrive(double t, const AugStateMatrix& P_prior, const AugState& dx,
                         const AugStateMatrix& P_post, bool keep) {
  AugStateMatrix Phi = AugStateMatrix::Zero();
  Phi.topLeftCorner<kGnssErr, kGnssErr>() = head_;
  Phi.bottomRightCorner<kAugStateDim - kGnssErr, kAugStateDim - kGnssErr>().diagonal() = tail_;
  if (dense_) Phi = (Phi * dense_phi_).eval();
  head_.setIdentity();
  tail_.setOnes();
  dense_ = false;
  dense_phi_.setIdentity();
  AugStateMatrix C, CPC;
  RtsGain(P_last_, Phi, P_prior, &C, &CPC);
  // e_last = C e-_new: Ps_last = P+_last - C P- C^T + C Ps_new C^T.
  A_ += G_ * (P_last_ - CPC) * G_.transpose();
  G_ = (G_ * C).eval();
  // e-_new = e_new + dx.
  g_ += G_ * dx;
  if (keep) {
    Keep(t, dx, P_post, false);  // a new segment from P_post
  } else {
    P_last_ = P_post;
    folded_.push_back({nodes_.size() - 1, t, dx});
  }
}

void RtsRecorder::Transition(const Eigen::Matrix<double, kGnssErr, kGnssErr>& head,
                             const Eigen::Matrix<double, kAugStateDim - kGnssErr, 1>& tail,
                             double t, const AugStateMatrix& P) {
  head_ = (head * head_).eval();
  tail_ = tail_.cwiseProduct(tail);
  // Strictly more than the interval (plus a covariance step's slack): with
  // GNSS every max_node_interval_s the correction nodes suffice.
  if (!nodes_.empty() && t - nodes_.back().t > 1.05 * max_node_interval_s_) {
    Arrive(t, P, AugState::Zero(), P, true);
  }
}

void RtsRecorder::Transition(const AugStateMatrix& Phi, double t, const AugStateMatrix& P) {
  AugStateMatrix pending = AugStateMatrix::Zero();
  pending.topLeftCorner<kGnssErr, kGnssErr>() = head_;
  pending.bottomRightCorner<kAugStateDim - kGnssErr, kAugStateDim - kGnssErr>().diagonal() =
      tail_;
  dense_phi_ = dense_ ? (Phi * pending * dense_phi_).eval() : (Phi * pending).eval();
  dense_ = true;
  head_.setIdentity();
  tail_.setOnes();
  if (!nodes_.empty() && t - nodes_.back().t > 1.05 * max_node_interval_s_) {
    Arrive(t, P, AugState::Zero(), P, true);
  }
}

void RtsRecorder::Correction(double t, const AugStateMatrix& P_prior, const AugState& dx,
                             const AugStateMatrix& P_post) {
  CHECK(!nodes_.empty()) << "RtsRecorder: Start() before the first correction";
  const bool keep = t - nodes_.back().t >= 0.95 * max_node_interval_s_;
  Arrive(t, P_prior, dx, P_post, keep);
}

void RtsRecorder::Reset(double t, const AugStateMatrix& P) {
  CHECK(!nodes_.empty()) << "RtsRecorder: Start() before a reset";
  CloseSegment();
  head_.setIdentity();
  tail_.setOnes();
  dense_ = false;
  dense_phi_.setIdentity();
  Keep(t, AugState::Zero(), P, true);
}

void RtsRecorder::Finish() {
  if (finished_ || nodes_.empty()) return;
  CloseSegment();
  finished_ = true;
}

int SmoothRts(RtsNodes* nodes) {
  RtsNodes& v = *nodes;
  int restarts = 0;
  for (size_t k = v.size(); k-- > 0;) {
    RtsNode& cur = v[k];
    if (k + 1 < v.size()) {
      const RtsNode& next = v[k + 1];
      if (next.reset) ++restarts;
      const int n = static_cast<int>(cur.G.rows());
      cur.e = cur.g;
      cur.e.head(n) += cur.G * next.e.head(n);
      cur.P = cur.A + cur.G * next.P * cur.G.transpose();
    } else {
      cur.e = cur.g;
      cur.P = cur.A;
    }
    cur.P = 0.5 * (cur.P + cur.P.transpose()).eval();
    cur.e_prior = cur.e + cur.dx;
  }
  return restarts;
}

bool SmoothedErrorAt(const RtsRecorder& record, double t, size_t* hint, size_t* folded_hint,
                     ErrorState* e, ErrorStateMatrix* P) {
  const RtsNodes& nodes = record.nodes();
  const std::deque<RtsFolded>& folded = record.folded();
  if (nodes.empty() || t < nodes.front().t - 1e-9) return false;
  size_t k = std::min(*hint, nodes.size() - 1);
  if (nodes[k].t > t + 1e-9) k = 0;
  // The last kept node at or before t.
  while (k + 1 < nodes.size() && nodes[k + 1].t <= t + 1e-9) ++k;
  *hint = k;
  // The folded corrections of segment k: D(t) up to t, and their total.
  size_t f = std::min(*folded_hint, folded.size());
  if (f > 0 && folded[f - 1].node >= k) f = 0;
  while (f < folded.size() && folded[f].node < k) ++f;
  *folded_hint = f;
  AugState D = AugState::Zero(), D_total = AugState::Zero();
  for (size_t i = f; i < folded.size() && folded[i].node == k; ++i) {
    D_total += folded[i].dx;
    if (folded[i].t <= t + 1e-9) D += folded[i].dx;
  }
  const RtsNode& a = nodes[k];
  // The node's leading block, zero-padded to the augmented state.
  auto padded = [](const RtsMatrix& M) {
    AugStateMatrix full = AugStateMatrix::Zero();
    full.topLeftCorner(M.rows(), M.cols()) = M;
    return full;
  };
  if (k + 1 == nodes.size() || nodes[k + 1].reset) {
    *e = TotalErrorVector(AugState(a.e - D));
    *P = TotalErrorCovariance(padded(a.P));
    return true;
  }
  const RtsNode& b = nodes[k + 1];
  const double w = (t - a.t) / (b.t - a.t);
  *e = TotalErrorVector(AugState((1.0 - w) * a.e + w * (b.e_prior + D_total) - D));
  *P = TotalErrorCovariance(padded(RtsMatrix((1.0 - w) * a.P + w * b.P)));
  return true;
}

StatusOr<RtsNavigationSummary> RunRtsNavigation(
    const NavigationOptions& options, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output) {
  RtsNavigationSummary summary;
  RtsRecorder recorder;
  NavigationOptions nav = options;
  nav.rts = &recorder;
  std::vector<TrajectoryPoint> points;
  BRIDGENAV_ASSIGN_OR_RETURN(summary.nav, RunNavigation(nav, imu, gnss, reference,
                                                        [&points](const TrajectoryPoint& p) {
                                                          points.push_back(p);
                                                          return Status::Ok();
                                                        }));
  recorder.Finish();
  summary.nodes = static_cast<int64_t>(recorder.nodes().size());
  summary.restarts = SmoothRts(&recorder.nodes());
  size_t hint = 0, folded_hint = 0;
  for (TrajectoryPoint& p : points) {
    ErrorState e;
    ErrorStateMatrix P;
    if (SmoothedErrorAt(recorder, p.state.t, &hint, &folded_hint, &e, &P)) {
      const double t = p.state.t;
      p.state = Plus(p.state, ErrorState(-e));
      p.state.t = t;
      SetStdFromCovariance(P, &p);
      if (p.source == SolutionSource::kFilter) p.source = SolutionSource::kSmoother;
      ++summary.smoothed_points;
    }
    BRIDGENAV_RETURN_IF_ERROR(on_output(p));
  }
  return summary;
}

}  // namespace bridgenav::filters
