// A Rauch-Tung-Striebel pass over the closed-loop error-state filter: the
// "EKF + RTS" baseline of issue 9 (`--backend rts`, compare's "+rts" rows),
// against which the Ceres smoothers (estimation/) are measured. No Ceres:
// the filter's own linear model, recorded as it runs, smoothed backwards.
//
// RECORD. The filter (InsGnssFilter::SetRtsRecorder) reports every
// covariance transition Phi (the augmented one of FlushCovariance), every
// correction (GNSS update or pseudo-measurement: the prior P- before it, the
// estimate dx it fed back, x+ = Plus(x-, -dx), and P+ after it) and every
// re-initialisation. The prior is the model's: a fading factor after an
// outage (the filter's inflation, ins_gnss_filter.h) scales the P the
// filter's gain used, not the recorded prior, so the pass spreads the
// end-of-outage correction over the outage as the error model grows, not
// as the ad-hoc inflation says.
//
// PASS (closed loop: the filtered error after every correction is 0). With
// e_j the smoothed error after correction j (truth = Plus(x+_j, -e_j)) and
// e-_j = e_j + dx_j the one before it, the RTS recursion is
//   C_j = P+_j Phi_{j+1}^T (P-_{j+1})^-1,  e_j = C_j e-_{j+1},
//   Ps_j = P+_j + C_j (Ps_{j+1} - P-_{j+1}) C_j^T,
// on the states whose prior variance is positive (the unused augmented rows
// are zero and drop out). C_j needs only filtered quantities, so the
// recorder composes it forward: between two KEPT nodes a and b (about
// max_node_interval_s apart: a node is kept at a correction at least 0.95 of
// that after the previous one, at a re-initialisation, and, without a
// correction, at the first covariance step after 1.05 of it) the
// corrections in between are folded into
//   e_a = G e_b + g,   Ps_a = A + G Ps_b G^T
// (with G_j = C_a ... C_{j-1} the product up to correction j: G = G_b,
// g = sum G_j dx_j, A = sum G_j (P+_j - C_j P-_{j+1} C_j^T) G_j^T), so memory holds three 27 x 27 matrices (33 x 33 with the filter's second 1GMP states) per kept node (about one
// a second), whatever the correction rate (10 Hz with the aided NHC). The
// backward pass is then e_a = G e_b + g over the kept nodes. A
// re-initialisation breaks the linear chain: the pass restarts there (the
// error at the correction before it is 0, G = 0). Exact for a linear
// Gaussian model (tests/filters/rts_smoother_test.cc against a dense batch
// solution); for the filter, linearized once around its forward trajectory,
// which is where the Ceres smoother's re-linearization differs.
//
// OUTPUT between kept nodes a and b: the error relative to the nominal with
// the folded corrections undone, e + D(t) (D the sum of the folded dx up to
// t), is interpolated linearly from e_a to e-_b + D(t_b) and D(t) taken off
// again; Ps is interpolated linearly.
#ifndef BRIDGENAV_FILTERS_RTS_SMOOTHER_H_
#define BRIDGENAV_FILTERS_RTS_SMOOTHER_H_

#include <deque>
#include <functional>
#include <vector>

#include "core/imu_source.h"
#include "core/status.h"
#include "core/types.h"
#include "filters/ins_gnss_filter.h"
#include "filters/navigation.h"

namespace bridgenav::filters {

// The matrices of a node over the recorder's leading `dimension` states
// (RtsRecorder::SetDimension: 27 when the filter's second-1GMP rows are
// unused, whose rows of P, G and A are then zero), so that a node costs
// three 27 x 27 matrices, not 33 x 33.
using RtsMatrix = Eigen::MatrixXd;

struct RtsNode {
  double t = 0.0;
  // After the correction; after SmoothRts the smoothed covariance.
  RtsMatrix P;
  AugState dx = AugState::Zero();  // the correction fed back (0 at a periodic node)
  bool reset = false;              // the filter re-initialised here
  // To the next kept node: e = G e_next + g, Ps = A + G Ps_next G^T (G = 0
  // at the last node and before a reset).
  RtsMatrix G;
  RtsMatrix A;
  AugState g = AugState::Zero();
  // Filled by SmoothRts: the smoothed error after and before the correction.
  AugState e = AugState::Zero();
  AugState e_prior = AugState::Zero();
};

// A deque: no reallocation peak of twice the nodes as the drive grows.
using RtsNodes = std::deque<RtsNode>;

// A correction folded into the segment after kept node `node`.
struct RtsFolded {
  size_t node = 0;
  double t = 0.0;
  AugState dx = AugState::Zero();
};

class RtsRecorder {
 public:
  explicit RtsRecorder(double max_node_interval_s = 1.0)
      : max_node_interval_s_(max_node_interval_s) {}

  // The leading states the nodes keep (<= kAugStateDim; the rest must have
  // zero rows and columns in every P and correction); before Start. The
  // filter sets kSecondGmBg (27) when it has no second-1GMP states.
  void SetDimension(int n);
  int dimension() const { return dim_; }

  // The filter's initial covariance (the first node).
  void Start(double t, const AugStateMatrix& P);
  // One covariance step: Phi = blockdiag(head, diag(tail)) (the filter's
  // transition with its diagonal tail), then a periodic node at t with the
  // propagated P when the last kept node is more than 1.05
  // max_node_interval_s old.
  void Transition(const Eigen::Matrix<double, kGnssErr, kGnssErr>& head,
                  const Eigen::Matrix<double, kAugStateDim - kGnssErr, 1>& tail, double t,
                  const AugStateMatrix& P);
  // The same with a dense Phi (the filter's second 1GMP states).
  void Transition(const AugStateMatrix& Phi, double t, const AugStateMatrix& P);
  void Correction(double t, const AugStateMatrix& P_prior, const AugState& dx,
                  const AugStateMatrix& P_post);
  void Reset(double t, const AugStateMatrix& P);
  // Closes the last segment (its folded corrections); call once at the end.
  void Finish();

  RtsNodes& nodes() { return nodes_; }
  const RtsNodes& nodes() const { return nodes_; }
  const std::deque<RtsFolded>& folded() const { return folded_; }

 private:
  void Arrive(double t, const AugStateMatrix& P_prior, const AugState& dx,
              const AugStateMatrix& P_post, bool keep);
  void Keep(double t, const AugState& dx, const AugStateMatrix& P_post, bool reset);
  // An empty segment after a kept node whose P+ is P_post.
  void BeginSegment(const AugStateMatrix& P_post);
  // Ends the segment of the last kept node with the error after the last
  // correction at 0 (before a reset, at the end).
  void CloseSegment();
  double max_node_interval_s_;
  int dim_ = kAugStateDim;
  Eigen::Matrix<double, kGnssErr, kGnssErr> head_ =
      Eigen::Matrix<double, kGnssErr, kGnssErr>::Identity();
  Eigen::Matrix<double, kAugStateDim - kGnssErr, 1> tail_ =
      Eigen::Matrix<double, kAugStateDim - kGnssErr, 1>::Ones();
  // Since the last node, dense transitions composed here (then head_ and
  // tail_ are folded in and stay identity).
  bool dense_ = false;
  AugStateMatrix dense_phi_ = AugStateMatrix::Identity();
  // The segment since the last kept node, up to the last correction:
  // e_kept = G_ e_last + g_, Ps_kept = A_ + G_ Ps_last G_^T; P+ of the last
  // correction.
  AugStateMatrix G_ = AugStateMatrix::Identity();
  AugStateMatrix A_ = AugStateMatrix::Zero();
  AugState g_ = AugState::Zero();
  AugStateMatrix P_last_ = AugStateMatrix::Zero();
  bool finished_ = false;
  RtsNodes nodes_;
  std::deque<RtsFolded> folded_;
};

// The backward pass above over the kept nodes, in place (fills e and
// e_prior; P becomes the smoothed covariance). Returns the number of chain
// restarts (resets). Finish() must have been called.
int SmoothRts(RtsNodes* nodes);

// The smoothed error (15 states of nav_state.h, total biases) and its
// covariance at time t (after the corrections at t), interpolated between
// the kept nodes; false before the first node. `hint`, `folded_hint`: the
// search positions, for non-decreasing t.
bool SmoothedErrorAt(const RtsRecorder& record, double t, size_t* hint, size_t* folded_hint,
                     ErrorState* e, ErrorStateMatrix* P);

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
