#include "filters/rts_smoother.h"

#include <cmath>
#include <utility>

#include <Eigen/Cholesky>

namespace bridgenav::filters {

void RtsRecorder::Start(double t, const AugStateMatrix& P) {
  nodes_.clear();
  AddNode(t, P, AugState::Zero(), P, false);
}

void RtsRecorder::AddNode(double t, const AugStateMatrix& P_prior, const AugState& dx,
                          const AugStateMatrix& P_post, bool reset) {
  RtsNode& n = nodes_.emplace_back();
  n.t = t;
  n.Phi.setZero();
  n.Phi.topLeftCorner<kGnssErr, kGnssErr>() = head_;
  n.Phi.bottomRightCorner<kAugStateDim - kGnssErr, kAugStateDim - kGnssErr>().diagonal() = tail_;
  n.P_prior = P_prior;
  n.P = P_post;
  n.dx = dx;
  n.reset = reset;
  head_.setIdentity();
  tail_.setOnes();
}

void RtsRecorder::Transition(const Eigen::Matrix<double, kGnssErr, kGnssErr>& head,
                             const Eigen::Matrix<double, kAugStateDim - kGnssErr, 1>& tail,
                             double t, const AugStateMatrix& P) {
  head_ = (head * head_).eval();
  tail_ = tail_.cwiseProduct(tail);
  // Strictly more than the interval (plus a covariance step's slack): with
  // GNSS every max_node_interval_s the correction nodes suffice.
  if (!nodes_.empty() && t - nodes_.back().t > 1.05 * max_node_interval_s_) {
    AddNode(t, P, AugState::Zero(), P, false);
  }
}

void RtsRecorder::Correction(double t, const AugStateMatrix& P_prior, const AugState& dx,
                             const AugStateMatrix& P_post) {
  AddNode(t, P_prior, dx, P_post, false);
}

void RtsRecorder::Reset(double t, const AugStateMatrix& P) {
  AddNode(t, P, AugState::Zero(), P, true);
}

int SmoothRts(std::vector<RtsNode>* nodes) {
  std::vector<RtsNode>& v = *nodes;
  if (v.empty()) return 0;
  int restarts = 0;
  RtsNode& last = v.back();
  last.e.setZero();
  last.e_prior = last.reset ? AugState::Zero() : last.dx;
  using Dyn = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kAugStateDim, kAugStateDim>;
  using DynCols =
      Eigen::Matrix<double, kAugStateDim, Eigen::Dynamic, 0, kAugStateDim, kAugStateDim>;
  int active[kAugStateDim];
  for (size_t k = v.size() - 1; k-- > 0;) {
    RtsNode& cur = v[k];
    const RtsNode& next = v[k + 1];
    if (next.reset) {
      // The linear chain ends at a re-initialisation: restart (filtered).
      ++restarts;
      cur.e.setZero();
    } else {
      int n = 0;
      for (int i = 0; i < kAugStateDim; ++i) {
        if (next.P_prior(i, i) > 0.0) active[n++] = i;
      }
      // C = P+ Phi^T (P-)^-1 on the active states: C^T = (P-)^-1 Phi P+.
      const AugStateMatrix PhiP = next.Phi * cur.P;
      Dyn Pm(n, n), Ps_minus_Pm(n, n);
      Dyn B(n, kAugStateDim);
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kAugStateDim, 1> en(n);
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          Pm(a, b) = next.P_prior(active[a], active[b]);
          Ps_minus_Pm(a, b) = next.P(active[a], active[b]) - Pm(a, b);
        }
        B.row(a) = PhiP.row(active[a]);
        en(a) = next.e_prior(active[a]);
      }
      const DynCols C = Eigen::LDLT<Dyn>(Pm).solve(B).transpose();
      cur.e = C * en;
      cur.P += C * Ps_minus_Pm * C.transpose();
      cur.P = 0.5 * (cur.P + cur.P.transpose()).eval();
    }
    cur.e_prior = cur.reset ? AugState::Zero() : AugState(cur.e + cur.dx);
  }
  return restarts;
}

namespace {

ErrorState TotalBiasError(const AugState& e) {
  ErrorState e15 = e.head<kErrorStateDim>();
  e15.segment<6>(kBg) += e.segment<6>(kTurnOnBg);
  return e15;
}

}  // namespace

bool SmoothedErrorAt(const std::vector<RtsNode>& nodes, double t, size_t* hint, ErrorState* e,
                     ErrorStateMatrix* P) {
  if (nodes.empty() || t < nodes.front().t - 1e-9) return false;
  size_t k = std::min(*hint, nodes.size() - 1);
  if (nodes[k].t > t + 1e-9) k = 0;
  // The last node at or before t (an output after a correction at t is after it).
  while (k + 1 < nodes.size() && nodes[k + 1].t <= t + 1e-9) ++k;
  *hint = k;
  if (k + 1 == nodes.size() || nodes[k + 1].reset) {
    *e = TotalBiasError(nodes[k].e);
    *P = TotalErrorCovariance(nodes[k].P);
    return true;
  }
  const RtsNode& a = nodes[k];
  const RtsNode& b = nodes[k + 1];
  const double w = (t - a.t) / (b.t - a.t);
  *e = TotalBiasError((1.0 - w) * a.e + w * b.e_prior);
  *P = TotalErrorCovariance((1.0 - w) * a.P + w * b.P);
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
  std::vector<RtsNode>& nodes = recorder.nodes();
  summary.nodes = static_cast<int64_t>(nodes.size());
  summary.restarts = SmoothRts(&nodes);
  size_t hint = 0;
  for (TrajectoryPoint& p : points) {
    ErrorState e;
    ErrorStateMatrix P;
    if (SmoothedErrorAt(nodes, p.state.t, &hint, &e, &P)) {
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
