// A Rauch-Tung-Striebel pass over the closed-loop error-state filter: the
// "EKF + RTS" baseline of issue 9 (`--backend rts`, compare's "+rts" rows),
// against which the Ceres smoothers (estimation/) are measured. No Ceres:
// the filter's own linear model, recorded as it runs, smoothed backwards.
//
// RECORD. The filter (InsGnssFilter::SetRtsRecorder) reports every
// covariance transition Phi (the augmented one of FlushCovariance), every
// correction (GNSS update or pseudo-measurement: the prior P before it, the
// estimate dx it fed back, x+ = Plus(x-, -dx), and P after it) and every
// re-initialisation; a node is made at each correction and, without one,
// every max_node_interval_s (inside outages). Node k holds the transition
// from node k-1 (after its correction) to itself (before it). The prior is
// the model's: a fading factor after an outage (the filter's inflation,
// ins_gnss_filter.h) scales the P the filter's gain used, not the recorded
// prior, so the pass spreads the end-of-outage correction over the outage as
// the error model grows, not as the ad-hoc inflation says.
//
// PASS (closed loop: the filtered error after every correction is 0). With
// e_k the smoothed error after node k's correction (truth = Plus(x+_k, -e_k))
// and e-_k = e_k + dx_k the one before it:
//   e_N = 0,  C_k = P+_k Phi_{k+1}^T (P-_{k+1})^-1,  e_k = C_k e-_{k+1},
//   Ps_k = P+_k + C_k (Ps_{k+1} - P-_{k+1}) C_k^T,
// on the states whose prior variance is positive (the unused augmented rows
// are zero and drop out). A re-initialisation breaks the linear chain: the
// pass restarts there (e = 0 at the node before it), so a reset's segment
// keeps the filter's values near its end. Between two nodes the output takes
// e and Ps linearly interpolated in time (nodes are at most ~1 s apart).
// Exact for a linear Gaussian model (tests/filters/rts_smoother_test.cc
// against a dense batch solution); for the filter, linearized once around its
// forward trajectory, which is where the Ceres smoother's re-linearization
// differs.
//
// Memory: three 27 x 27 matrices per node (17 KB): 10-60 MB for the simulated
// drives with 1 Hz GNSS; ten times that with the 10 Hz aided NHC.
#ifndef BRIDGENAV_FILTERS_RTS_SMOOTHER_H_
#define BRIDGENAV_FILTERS_RTS_SMOOTHER_H_

#include <functional>
#include <vector>

#include "core/imu_source.h"
#include "core/status.h"
#include "core/types.h"
#include "filters/ins_gnss_filter.h"
#include "filters/navigation.h"

namespace bridgenav::filters {

struct RtsNode {
  double t = 0.0;
  AugStateMatrix Phi = AugStateMatrix::Identity();  // node k-1 (after) -> k (before)
  AugStateMatrix P_prior = AugStateMatrix::Zero();  // before the correction
  // After the correction; after SmoothRts the smoothed covariance.
  AugStateMatrix P = AugStateMatrix::Zero();
  AugState dx = AugState::Zero();  // the correction fed back (0 at a periodic node)
  bool reset = false;              // the filter re-initialised here
  // Filled by SmoothRts: the smoothed error after and before the correction.
  AugState e = AugState::Zero();
  AugState e_prior = AugState::Zero();
};

class RtsRecorder {
 public:
  explicit RtsRecorder(double max_node_interval_s = 1.0)
      : max_node_interval_s_(max_node_interval_s) {}

  // The filter's initial covariance (the first node).
  void Start(double t, const AugStateMatrix& P);
  // One covariance step: Phi = blockdiag(head, diag(tail)) (the filter's
  // transition with its diagonal tail), then a periodic node at t with the
  // propagated P when the last node is more than max_node_interval_s old.
  void Transition(const Eigen::Matrix<double, kGnssErr, kGnssErr>& head,
                  const Eigen::Matrix<double, kAugStateDim - kGnssErr, 1>& tail, double t,
                  const AugStateMatrix& P);
  void Correction(double t, const AugStateMatrix& P_prior, const AugState& dx,
                  const AugStateMatrix& P_post);
  void Reset(double t, const AugStateMatrix& P);

  std::vector<RtsNode>& nodes() { return nodes_; }
  const std::vector<RtsNode>& nodes() const { return nodes_; }

 private:
  void AddNode(double t, const AugStateMatrix& P_prior, const AugState& dx,
               const AugStateMatrix& P_post, bool reset);
  double max_node_interval_s_;
  Eigen::Matrix<double, kGnssErr, kGnssErr> head_ =
      Eigen::Matrix<double, kGnssErr, kGnssErr>::Identity();
  Eigen::Matrix<double, kAugStateDim - kGnssErr, 1> tail_ =
      Eigen::Matrix<double, kAugStateDim - kGnssErr, 1>::Ones();
  std::vector<RtsNode> nodes_;
};

// The backward pass above, in place (fills e and e_prior; P becomes the
// smoothed covariance). Returns the number of chain restarts (resets).
int SmoothRts(std::vector<RtsNode>* nodes);

// The smoothed error (15 states of nav_state.h, total biases) and its
// covariance at time t, interpolated between the nodes; false before the
// first node.
bool SmoothedErrorAt(const std::vector<RtsNode>& nodes, double t, size_t* hint, ErrorState* e,
                     ErrorStateMatrix* P);

struct RtsNavigationSummary {
  NavigationSummary nav;
  int64_t nodes = 0;
  int restarts = 0;  // chain restarts at filter re-initialisations
  int64_t smoothed_points = 0;
};

// The filter through the drive with a recorder, the pass, and every output
// point corrected (source `smoother`; a reset epoch keeps `filter-reset`)
// with its std from the smoothed covariance. Holds the drive's output
// points in memory and emits them at the end.
StatusOr<RtsNavigationSummary> RunRtsNavigation(
    const NavigationOptions& options, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output);

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_RTS_SMOOTHER_H_
