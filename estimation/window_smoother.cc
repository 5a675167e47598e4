#include "estimation/window_smoother.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "core/earth.h"
#include "core/error_state_model.h"
#include "core/imu_propagator.h"
#include "core/imu_source.h"
#include "core/time.h"
#include "estimation/chain_covariance.h"
#include "factors/gm_bias_factor.h"
#include "factors/gnss_error_factor.h"
#include "factors/gnss_factor.h"
#include "factors/imu_factor.h"
#include "factors/nav_blocks.h"
#include "factors/nhc_factor.h"
#include "factors/odometer_factor.h"
#include "factors/zaru_factor.h"
#include "factors/zupt_factor.h"
#include "filters/constraints.h"
#include "factors/prior_factor.h"
#include "factors/stochastic_factors.h"
#include "filters/navigation.h"

namespace bridgenav::estimation {
namespace {

using factors::ImuSegment;
using factors::NodeBlocks;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Parameter bounds of the refined 1GMP around the identified values: a
// factor 100 either way (the log-det constant is built for the lower ones).
const double kLogParamRange = std::log(100.0);

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

struct Node {
  NodeBlocks b;
  double ge[3] = {0.0, 0.0, 0.0};  // GNSS position-error state g (when enabled)
  int epoch = -1;                  // index into input.epochs, -1 for a gap node
};

const AxisNoiseModel& Axis(const ImuNoiseModel& m, int a) {
  return a < 3 ? m.gyro[a] : m.accel[a - 3];
}

// The node times: epochs, gap nodes at IMU sample times, a last node at
// t_end.
std::vector<Node> MakeNodes(const SmootherOptions& o, const WindowInput& in) {
  std::vector<Node> nodes;
  const ImuSample* s = in.imu_begin;
  auto add_gap_nodes = [&](double from, double to) {
    // Gap nodes at the sample times closest after from + k spacing, at least
    // half a spacing before `to`.
    double next = from + o.node_spacing_s;
    while (next < to - 0.5 * o.node_spacing_s) {
      while (s < in.imu_end && s->t < next - 1e-9) ++s;
      if (s >= in.imu_end || s->t >= to - 0.5 * o.node_spacing_s) break;
      Node n;
      n.b.t = s->t;
      nodes.push_back(n);
      next = s->t + o.node_spacing_s;
    }
  };
  for (size_t e = 0; e < in.epochs.size(); ++e) {
    const double t = in.epochs[e].fix.t;
    if (!nodes.empty()) {
      const double prev = nodes.back().b.t;
      if (t - prev > 1.5 * o.node_spacing_s) add_gap_nodes(prev, t);
    }
    Node n;
    n.b.t = t;
    n.epoch = static_cast<int>(e);
    nodes.push_back(n);
  }
  if (in.t_end > nodes.back().b.t + 1e-6) {
    add_gap_nodes(nodes.back().b.t, in.t_end);
    Node n;
    n.b.t = in.t_end;
    nodes.push_back(n);
  }
  return nodes;
}

// The odometer's forward speed at time t: each sample is the mean over its
// interval (t_k - T_k, t_k], so it is time-stamped at the midpoint t_k -
// T_k / 2 and the two midpoints around t are interpolated linearly. False
// without two such samples (the first sample has no interval) or when their
// intervals or the midpoints' spacing exceed 1 s. The sigma is the larger
// of the two (or `default_std` for samples without one).
bool OdometerSpeedAt(const std::vector<OdometerSample>& odo, double t, double default_std,
                     double* speed, double* std) {
  constexpr double kMaxGapS = 1.0;
  auto it = std::lower_bound(odo.begin(), odo.end(), t,
                             [](const OdometerSample& s, double x) { return s.t < x; });
  size_t j = static_cast<size_t>(it - odo.begin());  // first sample ending at or after t
  auto mid = [&](size_t k, double* m) {
    if (k == 0 || k >= odo.size()) return false;
    const double T = odo[k].t - odo[k - 1].t;
    if (!(T > 0.0 && T <= kMaxGapS)) return false;
    *m = odo[k].t - 0.5 * T;
    return true;
  };
  // The midpoint of sample j is at or after t unless t is in its second half.
  for (size_t b = j; b <= j + 1 && b < odo.size(); ++b) {
    double mb, ma;
    if (!mid(b, &mb) || !mid(b - 1, &ma)) continue;
    if (!(ma <= t && t <= mb) || mb - ma > kMaxGapS) continue;
    const double u = mb > ma ? (t - ma) / (mb - ma) : 0.0;
    *speed = (1.0 - u) * odo[b - 1].speed_mps + u * odo[b].speed_mps;
    const double sa = std::isnan(odo[b - 1].std_mps) ? default_std : odo[b - 1].std_mps;
    const double sb = std::isnan(odo[b].std_mps) ? default_std : odo[b].std_mps;
    *std = std::max(sa, sb);
    return true;
  }
  return false;
}

// The speed that gates the stationary factors at a node: the filter's at
// the node time (within 1 ms) where the window has it, else the node's
// initial estimate. Inside an outage the initial values are a free IMU
// propagation, metres per second off after a minute, while the filter's
// trajectory carries its constraint updates (ZUPT at stops); the IMU-only
// detector alone cannot tell a stop from a steady cruise.
double NodeSpeed(const WindowInput& in, double t, const NavState<double>& initial) {
  const auto& fs = in.filter_speed;
  auto it = std::lower_bound(fs.begin(), fs.end(), t - 1e-3,
                             [](const std::pair<double, double>& p, double x) {
                               return p.first < x;
                             });
  if (it != fs.end() && std::abs(it->first - t) <= 1e-3) return it->second;
  return initial.v_n.norm();
}

}  // namespace

Status SmootherOptions::Validate() const {
  if (!(node_spacing_s > 0.0)) return Status::Error("smoother: node_spacing_s must be > 0");
  if (!(nhc_std_mps >= 0.0)) return Status::Error("smoother: nhc_std_mps must be >= 0");
  if (odometer != nullptr && !(odo_std_mps > 0.0)) {
    return Status::Error("smoother: odo_std_mps must be > 0");
  }
  if (!odo_lever_arm_b_m.allFinite()) {
    return Status::Error("smoother: odo_lever_arm_m must be finite");
  }
  if (!(zupt_std_mps >= 0.0)) return Status::Error("smoother: zupt_std_mps must be >= 0");
  if (!(zaru_std_scale >= 0.0)) return Status::Error("smoother: zaru_std_scale must be >= 0");
  if (!(covariance_interval_s >= 0.0)) {
    return Status::Error("smoother: covariance_interval_s must be >= 0");
  }
  if (!(loss_scale > 0.0)) return Status::Error("smoother: loss_scale must be > 0");
  if (max_iterations < 1) return Status::Error("smoother: max_iterations must be >= 1");
  if (!(max_solver_time_s > 0.0)) return Status::Error("smoother: max_solver_time_s must be > 0");
  if (num_threads < 1) return Status::Error("smoother: num_threads must be >= 1");
  if (max_relinearizations < 1) {
    return Status::Error("smoother: max_relinearizations must be >= 1");
  }
  if (!(log_beta_prior_sd > 0.0) || !(log_sigma_prior_sd > 0.0)) {
    return Status::Error("smoother: the log-parameter prior deviations must be > 0");
  }
  if (!(ar_weight >= 0.0)) return Status::Error("smoother: ar_weight must be >= 0");
  if (gnss_error.enabled) BRIDGENAV_RETURN_IF_ERROR(gnss_error.Validate());
  if (!(process_noise_scale > 0.0)) {
    return Status::Error("smoother: process_noise_scale must be > 0");
  }
  if (bias_model == SmootherBiasModel::kGaussMarkov) {
    for (int a = 0; a < 6; ++a) {
      const AxisNoiseModel& m = Axis(noise, a);
      if (!(m.gm_beta_per_s > 0.0) || !(m.gm_sigma > 0.0)) {
        return Status::Error(
            "smoother: the 1GMP bias model needs beta and sigma > 0 on every axis of the "
            "noise model (axis " +
            std::string(a < 3 ? "gyro " : "accel ") + "xyz"[a % 3] + " has none)");
      }
    }
  }
  return Status::Ok();
}

double GnssChi2(const NavState<double>& x, const Eigen::Vector3d& w_ib_b, const GnssSample& g,
                const SmootherOptions& o, const Eigen::Vector3d& gnss_error_m) {
  filters::GnssMeasurement m =
      filters::BuildGnssMeasurement(x, w_ib_b, g, o.lever_arm_b_m, o.gnss_std, o.use_velocity);
  if (o.gnss_error.enabled) {
    m.z.head<3>() -= o.gnss_error.Scale(m.R.diagonal().head<3>()).cwiseProduct(gnss_error_m);
  }
  double chi2 = 0.0;
  for (int i = 0; i < m.dim; ++i) chi2 += m.z[i] * m.z[i] / m.R(i, i);
  return chi2;
}

double InnovationChi2(const Eigen::VectorXd& z, const GnssSample& g, const SmootherOptions& o) {
  const NavState<double> x;  // R does not depend on the state
  const filters::GnssMeasurement m = filters::BuildGnssMeasurement(
      x, Eigen::Vector3d::Zero(), g, o.lever_arm_b_m, o.gnss_std, o.use_velocity);
  double chi2 = 0.0;
  for (int i = 0; i < std::min<int>(m.dim, static_cast<int>(z.size())); ++i) {
    chi2 += z[i] * z[i] / m.R(i, i);
  }
  return chi2;
}

std::string WindowSummaryCsvHeader() {
  std::string h =
      "window,t0_s,t_end_s,status,reason,nodes,gnss_epochs,imu_steps,iterations,"
      "relinearizations,relinearized_segments,zupt_nodes,initial_cost,final_cost,termination,solve_time_s,total_time_s,"
      "gnss_chi2_filter,gnss_chi2_smoother";
  for (const char* q : {"beta_id", "beta", "sigma_id", "sigma"}) {
    for (const char* a : {"gx", "gy", "gz", "ax", "ay", "az"}) {
      h += std::string(",") + q + "_" + a;
    }
  }
  return h + ",odometer_nodes,mount_pitch_deg,mount_yaw_deg,odo_scale\n";
}

std::string WindowSummaryCsvRow(int index, const WindowResult& r) {
  auto num = [](double v) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.9g", v);
    return std::string(buf);
  };
  std::string reason = r.reason;
  std::replace(reason.begin(), reason.end(), ',', ';');
  std::replace(reason.begin(), reason.end(), '\n', ' ');
  char t0[32], t1[32];
  std::snprintf(t0, sizeof(t0), "%.3f", r.t0);
  std::snprintf(t1, sizeof(t1), "%.3f", r.t_end);
  std::string row = std::to_string(index) + "," + t0 + "," + t1 + "," +
                    (r.ok ? "smoother" : "filter-fallback") + "," + reason + "," +
                    std::to_string(r.nodes) + "," + std::to_string(r.gnss_epochs) + "," +
                    std::to_string(r.imu_steps) + "," + std::to_string(r.iterations) + "," +
                    std::to_string(r.relinearizations) + "," +
                    std::to_string(r.relinearized_segments) + "," +
                    std::to_string(r.zupt_nodes) + "," + num(r.initial_cost) + "," +
                    num(r.final_cost) + "," + r.termination + "," + num(r.solve_time_s) + "," +
                    num(r.total_time_s) + "," + num(r.gnss_chi2_filter) + "," +
                    num(r.gnss_chi2_smoother);
  for (const auto* v : {&r.beta_identified, &r.beta_refined, &r.sigma_identified,
                        &r.sigma_refined}) {
    for (double x : *v) row += "," + num(x);
  }
  row += "," + std::to_string(r.odometer_nodes) + "," + num(r.vehicle[0] * 180.0 / M_PI) + "," +
         num(r.vehicle[1] * 180.0 / M_PI) + "," + num(r.vehicle[2]);
  return row + "\n";
}

StatusOr<WindowResult> SmoothWindow(const SmootherOptions& o, const WindowInput& in) {
  const auto t_start = std::chrono::steady_clock::now();
  BRIDGENAV_RETURN_IF_ERROR(o.Validate());
  if (in.epochs.empty()) return Status::Error("smoother window without a first node");
  if (in.imu_begin == nullptr || in.imu_end <= in.imu_begin) {
    return Status::Error("smoother window without IMU samples");
  }
  WindowResult res;
  res.t0 = in.epochs.front().fix.t;
  res.t_end = std::max(in.t_end, in.epochs.back().fix.t);
  auto fail = [&](std::string why) -> StatusOr<WindowResult> {
    res.ok = false;
    res.reason = std::move(why);
    res.total_time_s = Seconds(t_start);
    return res;
  };

  const bool gm = o.bias_model == SmootherBiasModel::kGaussMarkov;
  const bool constant_bias = o.bias_model == SmootherBiasModel::kConstant;
  NoisePsd qc = ContinuousNoisePsd(o.noise) * o.process_noise_scale;

  std::vector<Node> nodes = MakeNodes(o, in);
  const int n_nodes = static_cast<int>(nodes.size());
  res.nodes = n_nodes;
  // The white-noise PSDs of segment i (node i to i + 1): with fis_q_scales,
  // times the filter's eta over that interval, the one recorded at the
  // first GNSS epoch after it (after the last epoch: the last one's).
  std::vector<NoisePsd> qc_of(std::max(0, n_nodes - 1), qc);
  if (o.fis_q_scales) {
    double eta = in.epochs.back().fis_q_scale;
    for (int i = n_nodes - 2; i >= 0; --i) {
      if (nodes[i + 1].epoch >= 0) eta = in.epochs[nodes[i + 1].epoch].fis_q_scale;
      qc_of[i] = qc * eta;
    }
  }
  const FilterEpoch& first = in.epochs.front();
  double cg[3], ca[3];
  for (int k = 0; k < 3; ++k) {
    cg[k] = gm ? first.turn_on_bg[k] : 0.0;
    ca[k] = gm ? first.turn_on_ba[k] : 0.0;
  }

  // Initial values: filter states at epochs, propagation (with the mismatch
  // at the next epoch spread linearly) in gaps.
  std::vector<ImuSegment> segments(std::max(0, n_nodes - 1));
  {
    NavState<double> x = first.state;
    x.t = nodes[0].b.t;
    factors::SetNodeBlocks(x, &nodes[0].b);
    ImuIncrement<double> history = first.history;
    int gap_begin = -1;  // first gap node of the current gap
    for (int i = 1; i < n_nodes; ++i) {
      BRIDGENAV_ASSIGN_OR_RETURN(
          ImuSegment seg, factors::PropagateImuSegment(x, history, in.imu_begin, in.imu_end,
                                                       nodes[i].b.t, qc_of[i - 1],
                                                       o.covariance_interval_s));
      history = seg.history_j;
      x = seg.xhat_j;
      if (nodes[i].epoch < 0) {
        if (gap_begin < 0) gap_begin = i;
        factors::SetNodeBlocks(x, &nodes[i].b);
        continue;
      }
      NavState<double> f = in.epochs[nodes[i].epoch].state;
      f.t = nodes[i].b.t;
      if (gap_begin >= 0) {
        const ErrorState mismatch = Minus(f, x);
        const double ta = nodes[gap_begin - 1].b.t, tb = nodes[i].b.t;
        const double zero[3] = {0.0, 0.0, 0.0};
        for (int k = gap_begin; k < i; ++k) {
          const NavState<double> xk = factors::NodeState(nodes[k].b, zero, zero);
          const double alpha = (nodes[k].b.t - ta) / (tb - ta);
          NavState<double> y = Plus(xk, ErrorState(alpha * mismatch));
          y.t = nodes[k].b.t;
          factors::SetNodeBlocks(y, &nodes[k].b);
        }
        gap_begin = -1;
      }
      x = f;
      factors::SetNodeBlocks(x, &nodes[i].b);
    }
    // GNSS error states: the filter's estimate at epochs, its decay (the
    // filter's prediction) in gaps.
    if (o.gnss_error.enabled) {
      for (int i = 0; i < n_nodes; ++i) {
        Node& n = nodes[i];
        for (int k = 0; k < 3; ++k) {
          n.ge[k] = n.epoch >= 0 ? in.epochs[n.epoch].gnss_error[k]
                                 : nodes[i - 1].ge[k] * std::exp(-(n.b.t - nodes[i - 1].b.t) /
                                                                 o.gnss_error.gm_tc_s[k]);
        }
      }
    }
    // Node biases hold the 1GMP parts (the total minus the window's c).
    for (Node& n : nodes) {
      for (int k = 0; k < 3; ++k) {
        n.b.bg[k] -= cg[k];
        n.b.ba[k] -= ca[k];
      }
    }
  }

  // Stochastic parameters.
  double log_beta[6], log_sigma[6];
  for (int a = 0; a < 6; ++a) {
    const AxisNoiseModel& m = Axis(o.noise, a);
    res.beta_identified[a] = gm ? m.gm_beta_per_s : kNaN;
    res.sigma_identified[a] = gm ? m.gm_sigma : kNaN;
    log_beta[a] = gm ? std::log(m.gm_beta_per_s) : 0.0;
    log_sigma[a] = gm ? std::log(m.gm_sigma) : 0.0;
  }

  auto node_state = [&](int i) {
    const NodeBlocks& b = constant_bias ? nodes[0].b : nodes[i].b;
    NavState<double> s = factors::NodeState(nodes[i].b, cg, ca);
    for (int k = 0; k < 3; ++k) {
      s.bg[k] = b.bg[k] + cg[k];
      s.ba[k] = b.ba[k] + ca[k];
    }
    return s;
  };
  auto history_of = [&](int i) {
    return i == 0 ? first.history : segments[i - 1].history_j;
  };
  // Re-propagates the segments whose start moved from their linearization
  // point by more than the thresholds (all with relinearize_scale 0);
  // counts them in *n.
  const RelinearizeThresholds th;
  const double scale = o.relinearize_scale;
  auto needs_relinearization = [&](int i) {
    if (scale <= 0.0) return true;
    const ErrorState d = Minus(node_state(i), segments[i].xbar_i);
    return d.segment<3>(kPos).norm() > scale * th.position_m ||
           d.segment<3>(kVel).norm() > scale * th.velocity_mps ||
           d.segment<3>(kAtt).norm() > scale * th.attitude_rad ||
           d.segment<3>(kBg).norm() > scale * th.gyro_bias_radps ||
           d.segment<3>(kBa).norm() > scale * th.accel_bias_mps2;
  };
  auto relinearize_moved = [&](int* n) -> Status {
    *n = 0;
    if (VLOG_IS_ON(2)) {
      ErrorState worst = ErrorState::Zero();
      for (int i = 0; i + 1 < n_nodes; ++i) {
        worst = worst.cwiseMax(Minus(node_state(i), segments[i].xbar_i).cwiseAbs());
      }
      VLOG(2) << "window " << in.index << ": largest move from the linearization points "
              << worst.transpose();
    }
    for (int i = 0; i + 1 < n_nodes; ++i) {
      if (!needs_relinearization(i)) continue;
      ++*n;
      BRIDGENAV_ASSIGN_OR_RETURN(
          segments[i], factors::PropagateImuSegment(node_state(i), history_of(i), in.imu_begin,
                                                    in.imu_end, nodes[i + 1].b.t, qc_of[i],
                                                    o.covariance_interval_s));
    }
    return Status::Ok();
  };
  auto relinearize = [&]() -> Status {
    for (int i = 0; i + 1 < n_nodes; ++i) {
      BRIDGENAV_ASSIGN_OR_RETURN(
          segments[i], factors::PropagateImuSegment(node_state(i), history_of(i), in.imu_begin,
                                                    in.imu_end, nodes[i + 1].b.t, qc_of[i],
                                                    o.covariance_interval_s));
    }
    return Status::Ok();
  };
  if (Status s = relinearize(); !s.ok()) return fail("IMU propagation: " + s.message());
  for (const ImuSegment& s : segments) res.imu_steps += s.steps;

  // The problem.
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  std::unique_ptr<ceres::Manifold> vehicle_manifold;  // outlives the problem
  ceres::Problem problem(po);
  factors::LlaManifold lla_manifold;
  factors::AttitudeManifold att_manifold;
  for (Node& n : nodes) {
    problem.AddParameterBlock(n.b.lla, 3, &lla_manifold);
    problem.AddParameterBlock(n.b.v, 3);
    problem.AddParameterBlock(n.b.q, 4, &att_manifold);
    if (o.gnss_error.enabled) problem.AddParameterBlock(n.ge, 3);
  }
  problem.AddParameterBlock(cg, 3);
  problem.AddParameterBlock(ca, 3);
  auto bg_of = [&](int i) { return constant_bias ? nodes[0].b.bg : nodes[i].b.bg; };
  auto ba_of = [&](int i) { return constant_bias ? nodes[0].b.ba : nodes[i].b.ba; };

  // Prior on node 0.
  {
    // The filter's [dr dv psi dg c | g_gnss] block (the GNSS position-error
    // states follow the 21 in the augmented state: kGnssErr).
    static_assert(filters::kGnssErr == factors::kPriorDim);
    constexpr int kPriorDimG = factors::kPriorDim;  // the first g row
    factors::GnssErrorJointCovariance Pj =
        first.P.topLeftCorner<factors::kPriorDim + 3, factors::kPriorDim + 3>();
    // The filter takes the GNSS error as white: its position carries it
    // (NodePriorOfWhiteFilterFactor).
    const bool white_filter = o.gnss_error.enabled && !(Pj(kPriorDimG, kPriorDimG) > 0.0);
    if (white_filter) {
      // The filter has no GNSS error states: the 1GMP's stationary prior,
      // independent of the rest (WindowInput's gnss_error is then 0).
      Pj.middleRows<3>(kPriorDimG).setZero();
      Pj.middleCols<3>(kPriorDimG).setZero();
      for (int k = 0; k < 3; ++k) {
        Pj(kPriorDimG + k, kPriorDimG + k) =
            o.gnss_error.gm_sigma_m[k] * o.gnss_error.gm_sigma_m[k];
      }
    }
    if (!gm) {
      Pj.middleRows<6>(15).setZero();
      Pj.middleCols<6>(15).setZero();
      Pj.block<6, 6>(15, 15).setIdentity();
    }
    const factors::PriorMatrix P = Pj.topLeftCorner<factors::kPriorDim, factors::kPriorDim>();
    StatusOr<factors::PriorMatrix> S = factors::PriorSqrtInformation(P);
    if (!S.ok()) return fail(S.status().message());
    NavState<double> xbar = first.state;
    for (int k = 0; k < 3; ++k) {
      xbar.bg[k] -= cg[k];
      xbar.ba[k] -= ca[k];
    }
    Eigen::Matrix<double, 6, 1> cbar;
    cbar << cg[0], cg[1], cg[2], ca[0], ca[1], ca[2];
    if (white_filter && o.white_filter_prior_shift) {
      const filters::GnssMeasurement m = filters::BuildGnssMeasurement(
          first.state, Eigen::Vector3d::Zero(), first.fix, o.lever_arm_b_m, o.gnss_std, false);
      const Eigen::Vector3d s0 = o.gnss_error.Scale(m.R.diagonal().head<3>());
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::NodePriorOfWhiteFilterFactor,
                                          factors::kPriorDim, 3, 3, 4, 3, 3, 3, 3, 3>(
              new factors::NodePriorOfWhiteFilterFactor(xbar, cbar, *S, s0)),
          nullptr, nodes[0].b.lla, nodes[0].b.v, nodes[0].b.q, bg_of(0), ba_of(0), cg, ca,
          nodes[0].ge);
    } else {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::NodePriorFactor, factors::kPriorDim, 3, 3, 4,
                                          3, 3, 3, 3>(new factors::NodePriorFactor(xbar, cbar, *S)),
          nullptr, nodes[0].b.lla, nodes[0].b.v, nodes[0].b.q, bg_of(0), ba_of(0), cg, ca);
    }
    if (o.gnss_error.enabled) {
      Eigen::Matrix<double, 3, factors::kPriorDim> K;
      Eigen::Matrix3d Sg;
      if (Status st = factors::GnssErrorPriorFactor::Conditional(Pj, *S, &K, &Sg); !st.ok()) {
        return fail(st.message());
      }
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::GnssErrorPriorFactor, 3, 3, 3, 4, 3, 3, 3, 3,
                                          3>(
              new factors::GnssErrorPriorFactor(xbar, cbar, first.gnss_error, K, Sg)),
          nullptr, nodes[0].b.lla, nodes[0].b.v, nodes[0].b.q, bg_of(0), ba_of(0), cg, ca,
          nodes[0].ge);
    }
  }
  if (!gm) {
    problem.SetParameterBlockConstant(cg);
    problem.SetParameterBlockConstant(ca);
  }
  // IMU factors.
  for (int i = 0; i + 1 < n_nodes; ++i) {
    problem.AddResidualBlock(
        new factors::ImuCostFunction(&segments[i]), nullptr, nodes[i].b.lla, nodes[i].b.v, nodes[i].b.q, bg_of(i), ba_of(i), cg, ca,
        nodes[i + 1].b.lla, nodes[i + 1].b.v, nodes[i + 1].b.q);
  }
  // GNSS factors (not at node 0: its fix is in the prior).
  auto make_loss = [&]() -> ceres::LossFunction* {
    switch (o.robust_loss) {
      case RobustLoss::kNone: return nullptr;
      case RobustLoss::kHuber: return new ceres::HuberLoss(o.loss_scale);
      case RobustLoss::kCauchy: return new ceres::CauchyLoss(o.loss_scale);
    }
    return nullptr;
  };
  std::vector<int> gnss_nodes;
  for (int i = 1; i < n_nodes; ++i) {
    if (nodes[i].epoch < 0 || !in.epochs[nodes[i].epoch].used) continue;
    const GnssSample& g = in.epochs[nodes[i].epoch].fix;
    const NavState<double> x = node_state(i);
    const Eigen::Vector3d w_ib = segments[i - 1].rate_j;
    const filters::GnssMeasurement m = filters::BuildGnssMeasurement(
        x, w_ib, g, o.lever_arm_b_m, o.gnss_std, o.use_velocity);
    // With fis_r_scales, the standard deviations times sqrt(mu) per row.
    Eigen::Matrix<double, 6, 1> mu_sd = Eigen::Matrix<double, 6, 1>::Ones();
    const filters::MeasVector& mu = in.epochs[nodes[i].epoch].fis_r_scale;
    if (o.fis_r_scales && mu.size() == m.dim) {
      for (int r = 0; r < m.dim; ++r) mu_sd[r] = std::sqrt(mu[r]);
    }
    if (o.gnss_error.enabled) {
      const Eigen::Vector3d s = o.gnss_error.Scale(m.R.diagonal().head<3>());
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::GnssErrorPositionFactor, 3, 3, 4, 3>(
              new factors::GnssErrorPositionFactor(
                  g.lla, s,
                  s.cwiseProduct(o.gnss_error.white_sigma_m).cwiseProduct(mu_sd.head<3>()),
                  o.lever_arm_b_m)),
          make_loss(), nodes[i].b.lla, nodes[i].b.q, nodes[i].ge);
    } else {
      const Eigen::Vector3d pos_std =
          m.R.diagonal().head<3>().cwiseSqrt().cwiseProduct(mu_sd.head<3>());
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::GnssPositionFactor, 3, 3, 4>(
              new factors::GnssPositionFactor(g.lla, pos_std, o.lever_arm_b_m)),
          make_loss(), nodes[i].b.lla, nodes[i].b.q);
    }
    if (m.has_velocity) {
      const Eigen::Vector3d vel_std =
          Eigen::Vector3d(std::sqrt(m.R(3, 3)), std::sqrt(m.R(4, 4)), std::sqrt(m.R(5, 5)))
              .cwiseProduct(mu_sd.tail<3>());
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::GnssVelocityFactor, 3, 3, 4>(
              new factors::GnssVelocityFactor(g.v_n, vel_std, o.lever_arm_b_m, w_ib,
                                              filters::NavFrameRate(x))),
          make_loss(), nodes[i].b.v, nodes[i].b.q);
    }
    gnss_nodes.push_back(i);
    res.gnss_epochs++;
  }
  // The GNSS error states' 1GMP chain over all nodes.
  if (o.gnss_error.enabled) {
    for (int i = 0; i + 1 < n_nodes; ++i) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::GnssErrorGmFactor, 3, 3, 3>(
              new factors::GnssErrorGmFactor(nodes[i + 1].b.t - nodes[i].b.t,
                                             o.gnss_error.gm_tc_s, o.gnss_error.gm_sigma_m)),
          nullptr, nodes[i].ge, nodes[i + 1].ge);
    }
  }
  // Non-holonomic constraint at every node (the body rate of the segment
  // ending there; node 0: the filter's last increment), in the filter's
  // vehicle frame at the window start.
  auto node_rate = [&](int i) -> Eigen::Vector3d {
    if (i > 0) return segments[i - 1].rate_j;
    if (first.history.dt > 0.0) return first.history.dtheta / first.history.dt;
    return Eigen::Vector3d::Zero();
  };
  // The window's vehicle block (m_pitch, m_yaw, k): residual mounting and
  // odometer scale factor, started at the filter's estimate with its
  // covariance as prior; the states the filter does not estimate (zero
  // variance) are held constant (SubsetManifold).
  double vehicle[3] = {first.frame.estimate.mount_pitch, first.frame.estimate.mount_yaw,
                       first.frame.estimate.odo_scale};
  bool vehicle_block = false;
  auto add_vehicle_block = [&]() {
    if (vehicle_block) return;
    vehicle_block = true;
    const Eigen::Matrix3d Pv = first.P.block<3, 3>(filters::kVehicleErr, filters::kVehicleErr);
    std::vector<int> fixed, free;
    for (int k = 0; k < 3; ++k) (Pv(k, k) > 0.0 ? free : fixed).push_back(k);
    if (free.empty()) {
      problem.AddParameterBlock(vehicle, 3);
      problem.SetParameterBlockConstant(vehicle);
      return;
    }
    if (!fixed.empty()) vehicle_manifold = std::make_unique<ceres::SubsetManifold>(3, fixed);
    problem.AddParameterBlock(vehicle, 3, vehicle_manifold.get());
    // W = L^-1 on the free states, L L^T their covariance.
    const int n = static_cast<int>(free.size());
    Eigen::MatrixXd Pf(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) Pf(i, j) = Pv(free[i], free[j]);
    }
    const Eigen::MatrixXd L = Pf.llt().matrixL();
    const Eigen::MatrixXd Wf = L.triangularView<Eigen::Lower>().solve(
        Eigen::MatrixXd::Identity(n, n));
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) W(free[i], free[j]) = Wf(i, j);
    }
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<factors::VehiclePriorFactor, 3, 3>(
            new factors::VehiclePriorFactor(Eigen::Vector3d(vehicle[0], vehicle[1], vehicle[2]),
                                            W)),
        nullptr, vehicle);
  };
  if (o.nhc_std_mps > 0.0 && first.frame_known) {
    add_vehicle_block();
    for (int i = 0; i < n_nodes; ++i) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::NhcFactor, 2, 3, 4, 3>(
              new factors::NhcFactor(o.nhc_std_mps, o.nhc_lever_arm_b_m, node_rate(i),
                                     first.frame.C_vb)),
          nullptr, nodes[i].b.v, nodes[i].b.q, vehicle);
    }
  }
  // Odometer factors at the nodes with a reading.
  if (o.odometer != nullptr && first.frame_known) {
    for (int i = 0; i < n_nodes; ++i) {
      double speed = 0.0, sd = 0.0;
      if (!OdometerSpeedAt(*o.odometer, nodes[i].b.t, o.odo_std_mps, &speed, &sd)) continue;
      add_vehicle_block();
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::OdometerFactor, 1, 3, 4, 3>(
              new factors::OdometerFactor(speed, sd, o.odo_lever_arm_b_m, node_rate(i),
                                          first.frame.C_vb)),
          nullptr, nodes[i].b.v, nodes[i].b.q, vehicle);
      ++res.odometer_nodes;
    }
  }
  // Zero-velocity and zero-rate factors at the nodes found at rest.
  if (o.zupt_std_mps > 0.0 || o.zaru_std_scale > 0.0) {
    for (int i = 0; i < n_nodes; ++i) {
      const NavState<double> x = node_state(i);
      if (!(NodeSpeed(in, nodes[i].b.t, x) < o.zupt_max_speed_mps)) continue;
      const double t = nodes[i].b.t;
      const ImuSample* end = std::upper_bound(
          in.imu_begin, in.imu_end, t, [](double a, const ImuSample& s) { return a < s.t; });
      if (end == in.imu_begin) continue;
      const double dt = (end - 1)->dt;
      if (!(dt > 0.0)) continue;
      filters::StationaryDetector detector(o.noise, std::round(1.0 / dt), o.zupt_window_s,
                                           o.zupt_threshold_scale);
      detector.SetGravity(NormalGravity<double>(x.lla.x(), x.lla.z()));
      const ImuSample* begin = std::max(in.imu_begin, end - detector.window_samples());
      Eigen::Vector3d rate_sum = Eigen::Vector3d::Zero();
      for (const ImuSample* s = begin; s < end; ++s) {
        detector.Push(s->dvel / s->dt - x.ba, s->dtheta / s->dt - x.bg);
        rate_sum += s->dtheta / s->dt;
      }
      if (!detector.stationary()) continue;
      if (o.zupt_std_mps > 0.0) {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<factors::ZuptFactor, 3, 3>(
                                     new factors::ZuptFactor(o.zupt_std_mps)),
                                 nullptr, nodes[i].b.v);
      }
      const int n_samples = static_cast<int>(end - begin);
      if (o.zaru_std_scale > 0.0 && n_samples == detector.window_samples()) {
        const double sd = o.zaru_std_scale * detector.rate_sigma() / std::sqrt(n_samples);
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<factors::ZaruFactor, 3, 4, 3, 3>(
                new factors::ZaruFactor(rate_sum / n_samples, EarthRateEnu<double>(x.lla.x()),
                                        sd)),
            nullptr, nodes[i].b.q, bg_of(i), cg);
      }
      ++res.zupt_nodes;
    }
  }
  // Bias models. The 1GMP parameters are constant blocks of the state
  // problem; the EM step below re-estimates them between solves.
  if (gm && n_nodes > 1) {
    for (int a = 0; a < 6; ++a) {
      problem.AddParameterBlock(&log_beta[a], 1);
      problem.AddParameterBlock(&log_sigma[a], 1);
      problem.SetParameterBlockConstant(&log_beta[a]);
      problem.SetParameterBlockConstant(&log_sigma[a]);
      for (int i = 0; i + 1 < n_nodes; ++i) {
        const double dt = nodes[i + 1].b.t - nodes[i].b.t;
        double* b0 = a < 3 ? nodes[i].b.bg : nodes[i].b.ba;
        double* b1 = a < 3 ? nodes[i + 1].b.bg : nodes[i + 1].b.ba;
        problem.AddResidualBlock(new factors::GmBiasFactor(a % 3, dt), nullptr, b0, b1,
                                 &log_beta[a], &log_sigma[a]);
      }
    }
  } else if (o.bias_model == SmootherBiasModel::kRandomWalk) {
    Eigen::Vector3d psd_g, psd_a;
    for (int k = 0; k < 3; ++k) {
      // The filter's kRandomWalk: PSD 2 beta sigma^2 of the model's 1GMP; a
      // floor keeps an axis without one finite (and practically constant).
      psd_g[k] = std::max(qc(kNoiseGyroBias + k), 1e-30);
      psd_a[k] = std::max(qc(kNoiseAccelBias + k), 1e-30);
    }
    for (int i = 0; i + 1 < n_nodes; ++i) {
      const double dt = nodes[i + 1].b.t - nodes[i].b.t;
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::RandomWalkBiasFactor, 3, 3, 3>(
              new factors::RandomWalkBiasFactor(psd_g, dt)),
          nullptr, nodes[i].b.bg, nodes[i + 1].b.bg);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<factors::RandomWalkBiasFactor, 3, 3, 3>(
              new factors::RandomWalkBiasFactor(psd_a, dt)),
          nullptr, nodes[i].b.ba, nodes[i + 1].b.ba);
    }
  }

  // The filter's fit to the same GNSS: its pre-update innovations.
  for (int i : gnss_nodes) res.gnss_chi2_filter += in.epochs[nodes[i].epoch].innovation_chi2;

  if (o.inject_failure && o.inject_failure(in.index)) return fail("forced failure (test hook)");

  // EM step for the 1GMP parameters (docs/smoother.md): the posterior
  // covariance of the bias states at the current solution (E-step), then per
  // axis a small problem over (log beta, log sigma): ExpectedGmFactor per
  // transition, GmLogDetFactor, the AR(1) noise-fit residuals on the
  // smoothed bias means (ArFitFactor) and the identification priors.
  // The posterior covariance of the nodes at the current solution: the
  // problem is a chain of nodes with the turn-on constants (or the constant
  // bias) as border (chain_covariance.h); stage i = [dr dv psi dbg dba] of
  // node i (without the bias blocks for kConstant).
  auto node_covariance = [&]() -> StatusOr<ChainCovariance> {
    std::vector<std::vector<double*>> stages;
    std::vector<double*> border = {cg, ca};
    if (vehicle_block && !problem.IsParameterBlockConstant(vehicle)) border.push_back(vehicle);
    for (Node& n : nodes) {
      stages.push_back({n.b.lla, n.b.v, n.b.q});
      if (!constant_bias) {
        stages.back().push_back(n.b.bg);
        stages.back().push_back(n.b.ba);
      }
      if (o.gnss_error.enabled) stages.back().push_back(n.ge);
    }
    if (constant_bias) {
      border.push_back(nodes[0].b.bg);
      border.push_back(nodes[0].b.ba);
    }
    return ComputeChainCovariance(&problem, stages, border);
  };

  auto em_step = [&]() -> Status {
    const StatusOr<ChainCovariance> cov = node_covariance();
    if (!cov.ok()) return cov.status();
    for (int a = 0; a < 6; ++a) {
      const AxisNoiseModel& m = Axis(o.noise, a);
      const double lb0 = std::log(m.gm_beta_per_s), ls0 = std::log(m.gm_sigma);
      const int c = a % 3;
      ceres::Problem::Options mo;
      mo.cost_function_ownership = ceres::TAKE_OWNERSHIP;
      ceres::Problem mstep(mo);
      std::vector<double> dts;
      const int k = (a < 3 ? kBg : kBa) + c;  // the axis in the node's stage
      for (int i = 0; i + 1 < n_nodes; ++i) {
        const double dt = nodes[i + 1].b.t - nodes[i].b.t;
        const double* b0 = a < 3 ? nodes[i].b.bg : nodes[i].b.ba;
        const double* b1 = a < 3 ? nodes[i + 1].b.bg : nodes[i + 1].b.ba;
        mstep.AddResidualBlock(
            new ceres::AutoDiffCostFunction<factors::ExpectedGmFactor, 1, 1, 1>(
                new factors::ExpectedGmFactor(b0[c], b1[c], cov->diagonal[i](k, k),
                                              cov->next[i](k, k), cov->diagonal[i + 1](k, k),
                                              dt, 1.0)),
            nullptr, &log_beta[a], &log_sigma[a]);
      }
      for (int i = 0; i + 1 < n_nodes; ++i) {
        const double dt = nodes[i + 1].b.t - nodes[i].b.t;
        dts.push_back(dt);
        double* b0 = a < 3 ? nodes[i].b.bg : nodes[i].b.ba;
        double* b1 = a < 3 ? nodes[i + 1].b.bg : nodes[i + 1].b.ba;
        if (o.ar_weight > 0.0) {
          const double s_ar = m.gm_sigma * std::sqrt(-std::expm1(-2.0 * m.gm_beta_per_s * dt));
          mstep.AddResidualBlock(
              new ceres::AutoDiffCostFunction<factors::ArFitFactor, 1, 3, 3, 1>(
                  new factors::ArFitFactor(c, dt, s_ar, o.ar_weight)),
              nullptr, b0, b1, &log_beta[a]);
          mstep.SetParameterBlockConstant(b0);
          mstep.SetParameterBlockConstant(b1);
        }
      }
      mstep.AddResidualBlock(
          new factors::GmLogDetFactor(dts, lb0 - kLogParamRange, ls0 - kLogParamRange), nullptr,
          &log_beta[a], &log_sigma[a]);
      const std::optional<GmLogJointWidth> joint =
          o.joint_stochastic_prior ? GmLogJointStdDev(m) : std::nullopt;
      if (joint) {
        mstep.AddResidualBlock(
            new ceres::AutoDiffCostFunction<factors::LogParameterJointPrior, 2, 1, 1>(
                new factors::LogParameterJointPrior(lb0, ls0, joint->log_beta_sd,
                                                    joint->log_sigma_sd, joint->corr)),
            nullptr, &log_beta[a], &log_sigma[a]);
      } else {
        mstep.AddResidualBlock(new ceres::AutoDiffCostFunction<factors::LogParameterPrior, 1, 1>(
                                   new factors::LogParameterPrior(
                                       lb0, GmLogBetaStdDev(m).value_or(o.log_beta_prior_sd))),
                               nullptr, &log_beta[a]);
        mstep.AddResidualBlock(new ceres::AutoDiffCostFunction<factors::LogParameterPrior, 1, 1>(
                                   new factors::LogParameterPrior(ls0, o.log_sigma_prior_sd)),
                               nullptr, &log_sigma[a]);
      }
      for (double* p : {&log_beta[a], &log_sigma[a]}) {
        const double c0 = p == &log_beta[a] ? lb0 : ls0;
        mstep.SetParameterLowerBound(p, 0, c0 - kLogParamRange);
        mstep.SetParameterUpperBound(p, 0, c0 + kLogParamRange);
      }
      ceres::Solver::Options mso;
      mso.linear_solver_type = ceres::DENSE_QR;
      mso.logging_type = ceres::SILENT;
      mso.max_num_iterations = 200;
      // The log-det constant dominates the cost: tolerances relative to it
      // must be tiny, or the first step already "converges".
      mso.function_tolerance = 1e-15;
      mso.gradient_tolerance = 1e-15;
      mso.parameter_tolerance = 1e-12;
      ceres::Solver::Summary ms;
      const double keep_b = log_beta[a], keep_s = log_sigma[a];
      ceres::Solve(mso, &mstep, &ms);
      VLOG(2) << "window " << in.index << " EM axis " << a << ": " << ms.BriefReport()
              << " beta " << std::exp(keep_b) << " -> " << std::exp(log_beta[a]) << ", sigma "
              << std::exp(keep_s) << " -> " << std::exp(log_sigma[a]);
      if (!ms.IsSolutionUsable()) {
        log_beta[a] = keep_b;
        log_sigma[a] = keep_s;
      }
    }
    ++res.em_steps;
    return Status::Ok();
  };

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = o.linear_solver == LinearSolver::kDenseSchur
                              ? ceres::DENSE_SCHUR
                              : ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = o.num_threads;
  so.logging_type = ceres::SILENT;
  // The problem is close to linear in the error state once the attitude is
  // near: start as Gauss-Newton (a large trust region) instead of Ceres's
  // cautious default of 1e4, which took 100+ iterations from the filter's
  // initial values.
  so.initial_trust_region_radius = 1e12;
  so.max_trust_region_radius = 1e16;
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  double time_left = o.max_solver_time_s;
  for (int r = 0; r < o.max_relinearizations; ++r) {
    so.max_solver_time_in_seconds = std::max(time_left, 1e-3);
    ceres::Solve(so, &problem, &summary);
    time_left -= summary.total_time_in_seconds;
    res.solve_time_s += summary.total_time_in_seconds;
    res.iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (r == 0) res.initial_cost = summary.initial_cost;
    res.final_cost = summary.final_cost;
    res.relinearizations = r + 1;
    if (!summary.IsSolutionUsable()) break;
    const bool em = gm && o.estimate_stochastic && r < o.em_iterations;
    if (em) {
      if (Status s = em_step(); !s.ok()) {
        LOG(WARNING) << "smoother window " << in.index << ": EM step skipped (" << s.message()
                     << ")";
      }
    }
    int moved = 0;
    if (Status s = relinearize_moved(&moved); !s.ok()) {
      return fail("IMU propagation: " + s.message());
    }
    res.relinearized_segments += moved;
    if (!em && moved == 0) break;
    if (time_left <= 0.0) break;
  }
  res.termination = ceres::TerminationTypeToString(summary.termination_type);
  res.full_report = summary.FullReport();
  if (!summary.IsSolutionUsable()) return fail("the solver failed: " + summary.message);
  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    return fail("the solver did not converge (" + summary.message + ")");
  }
  for (int a = 0; a < 6; ++a) {
    res.beta_refined[a] = gm ? std::exp(log_beta[a]) : kNaN;
    res.sigma_refined[a] = gm ? std::exp(log_sigma[a]) : kNaN;
  }
  for (int i : gnss_nodes) {
    res.gnss_chi2_smoother +=
        GnssChi2(node_state(i), segments[i - 1].rate_j, in.epochs[nodes[i].epoch].fix, o,
                 Eigen::Vector3d(nodes[i].ge[0], nodes[i].ge[1], nodes[i].ge[2]));
  }
  if (!std::isfinite(res.final_cost)) return fail("the solution is not finite");
  if (res.gnss_chi2_smoother > res.gnss_chi2_filter) {
    return fail("the smoothed trajectory fits the GNSS worse than the filter (chi2 " +
                std::to_string(res.gnss_chi2_smoother) + " > " +
                std::to_string(res.gnss_chi2_filter) + ")");
  }

  // Marginal covariances of the nodes (tangent space = error-state units).
  std::vector<ErrorStateMatrix> node_cov(n_nodes, ErrorStateMatrix::Constant(kNaN));
  if (o.compute_covariance) {
    const StatusOr<ChainCovariance> cov = node_covariance();
    if (cov.ok()) {
      res.covariance_ok = true;
      for (int i = 0; i < n_nodes; ++i) {
        // Navigation block (the bias rows stay NaN for kConstant; the GNSS
        // error states, after it, are not output).
        const Eigen::MatrixXd& S = cov->diagonal[i];
        const int nav_dim = constant_bias ? 9 : 15;
        node_cov[i].topLeftCorner(nav_dim, nav_dim) = S.topLeftCorner(nav_dim, nav_dim);
      }
    } else {
      LOG(WARNING) << "smoother window " << in.index
                   << ": covariance not computed: " << cov.status().message();
    }
  }

  // The refined trajectory at IMU rate: each segment re-propagated from its
  // refined start, with the mismatch at its end spread linearly in time.
  for (int i = 0; i + 1 < n_nodes; ++i) {
    const NavState<double> xi = node_state(i);
    const double ti = nodes[i].b.t, tj = nodes[i + 1].b.t;
    const ImuSample* begin = std::upper_bound(
        in.imu_begin, in.imu_end, ti, [](double t, const ImuSample& s) { return t < s.t; });
    SpanImuSource source(begin, in.imu_end);
    ImuPropagator propagator(xi, &source);
    propagator.SetHistory(history_of(i));
    std::vector<NavState<double>> states;
    while (propagator.state().t < tj - 1e-9) {
      StatusOr<bool> more = propagator.StepUntil(tj);
      if (!more.ok() || !*more) return fail("IMU re-propagation ended early");
      states.push_back(propagator.state());
    }
    states.back().t = tj;
    NavState<double> xj = node_state(i + 1);
    const ErrorState mismatch = Minus(xj, states.back());
    for (NavState<double>& s : states) {
      const double alpha = (s.t - ti) / (tj - ti);
      const double t = s.t;
      s = Plus(s, ErrorState(alpha * mismatch));
      s.t = t;
      TrajectoryPoint p;
      p.state = s;
      p.source = SolutionSource::kSmoother;
      const ErrorStateMatrix P = (1.0 - alpha) * node_cov[i] + alpha * node_cov[i + 1];
      filters::SetStdFromCovariance(P, &p);
      res.trajectory.push_back(p);
    }
  }
  res.vehicle = Eigen::Vector3d(vehicle[0], vehicle[1], vehicle[2]);
  if (o.gnss_error.enabled) {
    const double* g = nodes.back().ge;
    res.end_gnss_error_m = Eigen::Vector3d(g[0], g[1], g[2]);
  }
  res.ok = true;
  res.total_time_s = Seconds(t_start);
  return res;
}

}  // namespace bridgenav::estimation
