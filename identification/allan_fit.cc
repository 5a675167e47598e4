#include "identification/allan_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "core/units.h"
#include "identification/golden_section.h"

namespace bridgenav::identification {
namespace {

// Column order of the linear coefficients (all are AVAR coefficients,
// i.e. squares of the terms).
enum Column { kQ = 0, kN, kB, kK, kGm, kColumns };

const double kBiasFactor = 2.0 * std::log(2.0) / kPi;  // IEEE 952 C.2

// Basis function of column c at tau (coefficient = squared term).
double Basis(int c, double tau, double tc) {
  switch (c) {
    case kQ:
      return 3.0 / (tau * tau);
    case kN:
      return 1.0 / tau;
    case kB:
      return kBiasFactor;
    case kK:
      return tau / 3.0;
    case kGm:
      return GaussMarkovAvar(1.0, tc, tau);
  }
  return 0.0;
}

// Lawson & Hanson (1974, ch. 23) active-set NNLS: min |A x - b|, x >= 0.
// Columns are pre-scaled to unit norm by the caller's design for
// conditioning; sizes here are <= 5 columns.
Eigen::VectorXd Nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(a.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  const double tol = 1e-12 * a.norm() * b.norm();
  for (int outer = 0; outer < 3 * n + 10; ++outer) {
    const Eigen::VectorXd w = a.transpose() * (b - a * x);
    int best = -1;
    double best_w = tol;
    for (int j = 0; j < n; ++j) {
      if (!passive[j] && w[j] > best_w) {
        best_w = w[j];
        best = j;
      }
    }
    if (best < 0) break;
    passive[best] = true;
    for (int inner = 0; inner < 3 * n + 10; ++inner) {
      std::vector<int> p;
      for (int j = 0; j < n; ++j) {
        if (passive[j]) p.push_back(j);
      }
      Eigen::MatrixXd ap(a.rows(), p.size());
      for (size_t k = 0; k < p.size(); ++k) ap.col(k) = a.col(p[k]);
      const Eigen::VectorXd zp = ap.colPivHouseholderQr().solve(b);
      Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
      for (size_t k = 0; k < p.size(); ++k) z[p[k]] = zp[k];
      bool feasible = true;
      for (int j : p) feasible = feasible && z[j] > 0.0;
      if (feasible) {
        x = z;
        break;
      }
      // Step from x toward z until the first passive coefficient hits 0.
      double alpha = 1.0;
      for (int j : p) {
        if (z[j] <= 0.0) alpha = std::min(alpha, x[j] / (x[j] - z[j]));
      }
      x += alpha * (z - x);
      for (int j : p) {
        if (x[j] <= 1e-300) {
          x[j] = 0.0;
          passive[j] = false;
        }
      }
    }
  }
  return x;
}

struct Usable {
  std::vector<double> tau, avar, edf;
};

struct LinearFit {
  Eigen::Matrix<double, kColumns, 1> coef =
      Eigen::Matrix<double, kColumns, 1>::Zero();
  Eigen::Matrix<double, kColumns, 1> coef_sigma =
      Eigen::Matrix<double, kColumns, 1>::Zero();
  double chi2 = std::numeric_limits<double>::infinity();
};

// Weighted NNLS for fixed Tc, iteratively re-weighted with the model.
LinearFit FitLinear(const Usable& u, const std::vector<int>& columns,
                    double tc, int reweight_iterations) {
  const int rows = static_cast<int>(u.tau.size());
  const int cols = static_cast<int>(columns.size());
  std::vector<double> sd(rows);
  for (int i = 0; i < rows; ++i) sd[i] = u.avar[i] * std::sqrt(2.0 / u.edf[i]);
  LinearFit fit;
  Eigen::MatrixXd a(rows, cols);
  Eigen::VectorXd b(rows);
  Eigen::VectorXd scale(cols);
  for (int iter = 0; iter <= reweight_iterations; ++iter) {
    for (int i = 0; i < rows; ++i) {
      for (int k = 0; k < cols; ++k) {
        a(i, k) = Basis(columns[k], u.tau[i], tc) / sd[i];
      }
      b[i] = u.avar[i] / sd[i];
    }
    for (int k = 0; k < cols; ++k) {
      scale[k] = a.col(k).norm();
      if (scale[k] > 0.0) a.col(k) /= scale[k];
    }
    const Eigen::VectorXd xs = Nnls(a, b);
    fit.coef.setZero();
    for (int k = 0; k < cols; ++k) {
      fit.coef[columns[k]] = scale[k] > 0.0 ? xs[k] / scale[k] : 0.0;
    }
    fit.chi2 = (a * xs - b).squaredNorm();
    // Covariance of the active (strictly positive) coefficients.
    std::vector<int> active;
    for (int k = 0; k < cols; ++k) {
      if (xs[k] > 0.0) active.push_back(k);
    }
    fit.coef_sigma.setZero();
    if (!active.empty()) {
      Eigen::MatrixXd aa(rows, active.size());
      for (size_t k = 0; k < active.size(); ++k) aa.col(k) = a.col(active[k]);
      const Eigen::MatrixXd cov =
          (aa.transpose() * aa)
              .ldlt()
              .solve(Eigen::MatrixXd::Identity(active.size(), active.size()));
      for (size_t k = 0; k < active.size(); ++k) {
        fit.coef_sigma[columns[active[k]]] =
            std::sqrt(std::max(cov(k, k), 0.0)) / scale[active[k]];
      }
    }
    if (iter == reweight_iterations) break;
    // Re-weight with the model values.
    for (int i = 0; i < rows; ++i) {
      double model = 0.0;
      for (int c = 0; c < kColumns; ++c) {
        model += fit.coef[c] * Basis(c, u.tau[i], tc);
      }
      if (model > 0.0) sd[i] = model * std::sqrt(2.0 / u.edf[i]);
    }
  }
  return fit;
}

// Weighted fit of `columns`, with the profile search over Tc in
// [tc_lo, tc_hi] when the 1GMP column is among them.
struct ColumnsFit {
  LinearFit lin;
  double tc = 0.0;
  double log_tc_sigma = 0.0;
};

ColumnsFit FitColumns(const Usable& u, const std::vector<int>& columns,
                      const AllanFitOptions& options, double tc_lo, double tc_hi) {
  ColumnsFit out;
  const int reweight = options.reweight_iterations;
  const bool with_gm = std::find(columns.begin(), columns.end(), kGm) != columns.end();
  if (!with_gm) {
    out.lin = FitLinear(u, columns, 1.0, reweight);
    return out;
  }
  const double lo = std::log(tc_lo), hi = std::log(tc_hi);
  auto chi2_at = [&](double log_tc) {
    return FitLinear(u, columns, std::exp(log_tc), reweight).chi2;
  };
  const int g = options.gm_grid_points;
  int best_i = 0;
  double best_chi2 = std::numeric_limits<double>::infinity();
  const double step = (hi - lo) / (g - 1);
  for (int i = 0; i < g; ++i) {
    const double c = chi2_at(lo + i * step);
    if (c < best_chi2) {
      best_chi2 = c;
      best_i = i;
    }
  }
  // Golden-section refinement on the bracketing grid interval.
  const double a0 = lo + std::max(best_i - 1, 0) * step;
  const double b0 = lo + std::min(best_i + 1, g - 1) * step;
  const GoldenSectionResult gs = GoldenSectionMinimize(chi2_at, a0, b0, 1e-7, 60);
  const double log_tc = 0.5 * (gs.bracket_lo + gs.bracket_hi);
  out.tc = std::exp(log_tc);
  out.lin = FitLinear(u, columns, out.tc, reweight);
  // Profile curvature: chi2(log Tc) ~ chi2_min + (dlog / s)^2, so
  // s = sqrt(2 / chi2''), central difference with h = 0.05.
  const double h = 0.05;
  const double d2 =
      (chi2_at(log_tc + h) - 2.0 * out.lin.chi2 + chi2_at(log_tc - h)) / (h * h);
  out.log_tc_sigma = d2 > 0.0 ? std::sqrt(2.0 / d2) : 0.0;
  return out;
}

// Term = sqrt(coefficient / factor); sigma by first-order propagation
// d sqrt(c) = dc / (2 sqrt(c)).
void SetTerm(double coef, double coef_sigma, double* value, double* sigma) {
  *value = coef > 0.0 ? std::sqrt(coef) : 0.0;
  *sigma = coef > 0.0 ? coef_sigma / (2.0 * std::sqrt(coef)) : 0.0;
}

}  // namespace

double GaussMarkovAvar(double sigma, double tc_s, double tau_s) {
  const double x = tau_s / tc_s;
  const double s2 = sigma * sigma;
  if (x < 0.5) {
    // The bracket 2x - 3 + 4e^{-x} - e^{-2x} = sum_{k>=3} c_k x^k with
    // c_k = (-1)^k (4 - 2^k) / k! (Taylor series of the exponentials); the
    // closed form loses its digits to cancellation for tau << Tc. 24 terms
    // leave a remainder below (2 x)^24 / 24! < 1e-23 of the leading term.
    double bracket_over_x2 = 0.0;  // sum_k c_k x^(k-2)
    double xk = x;                 // x^(k-2)
    double fact = 6.0;             // k!
    double pow2 = 8.0;             // 2^k
    for (int k = 3; k <= 26; ++k) {
      const double sign = (k % 2 == 0) ? 1.0 : -1.0;
      bracket_over_x2 += sign * (4.0 - pow2) / fact * xk;
      xk *= x;
      fact *= (k + 1);
      pow2 *= 2.0;
    }
    return s2 * bracket_over_x2;
  }
  return s2 / (x * x) *
         (2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x));
}

Status AllanFitOptions::Validate() const {
  if (!(fit_quantization || fit_white || fit_bias_instability ||
        fit_rate_random_walk || fit_gauss_markov)) {
    return Status::Error("AllanFitOptions: no term enabled");
  }
  if (fit_gauss_markov && gm_grid_points < 3) {
    return Status::Error("AllanFitOptions.gm_grid_points must be >= 3");
  }
  if (gm_tc_min_s > 0.0 && gm_tc_max_s > 0.0 && gm_tc_max_s <= gm_tc_min_s) {
    return Status::Error("AllanFitOptions: gm_tc_max_s must exceed gm_tc_min_s");
  }
  if (!(select_chi2 >= 0.0) || !(select_z >= 0.0)) {
    return Status::Error("AllanFitOptions: select_chi2 and select_z must be >= 0");
  }
  if (reweight_iterations < 0 || min_clusters < 2.0) {
    return Status::Error("AllanFitOptions: reweight_iterations >= 0, min_clusters >= 2");
  }
  return Status::Ok();
}

double AllanModelAvar(const AllanNoiseTerms& t, double tau_s) {
  double avar = 3.0 * t.quantization * t.quantization / (tau_s * tau_s) +
                t.white * t.white / tau_s +
                kBiasFactor * t.bias_instability * t.bias_instability +
                t.rate_random_walk * t.rate_random_walk * tau_s / 3.0;
  if (t.gm_sigma > 0.0 && t.gm_tc_s > 0.0) {
    avar += GaussMarkovAvar(t.gm_sigma, t.gm_tc_s, tau_s);
  }
  return avar;
}

double NoiseModelAvar(const AxisNoiseModel& axis, double tau_s) {
  double avar = axis.white_noise_density * axis.white_noise_density / tau_s;
  if (axis.gm_sigma > 0.0 && axis.gm_beta_per_s > 0.0) {
    avar += GaussMarkovAvar(axis.gm_sigma, 1.0 / axis.gm_beta_per_s, tau_s);
  }
  return avar;
}

StatusOr<AllanNoiseTerms> FitAllanNoiseTerms(
    const std::vector<AllanPoint>& curve, const AllanFitOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  Usable u;
  for (const AllanPoint& p : curve) {
    if (p.clusters >= options.min_clusters && p.avar > 0.0 && p.tau_s > 0.0) {
      u.tau.push_back(p.tau_s);
      u.avar.push_back(p.avar);
      double edf = p.edf;
      if (options.decorrelate_dense) {
        // The fit's EDF model (e.g. the overlapping estimator's, NIST SP
        // 1065 Table 12), not the one the curve was printed with.
        const int64_t n = std::llround(p.clusters * static_cast<double>(p.m));
        if (p.m >= 1 && n > 2 * p.m) edf = AllanEdf(options.edf_model, n, p.m);
      }
      u.edf.push_back(std::max(edf, 1.0));
    }
  }
  if (options.decorrelate_dense && u.tau.size() >= 2) {
    // Spacing of each point in octaves (header comment); the chi-square
    // weight 1 / var = edf / (2 model^2) is scaled by it through the edf.
    const size_t n = u.tau.size();
    std::vector<double> l2(n);
    for (size_t i = 0; i < n; ++i) l2[i] = std::log2(u.tau[i]);
    for (size_t i = 0; i < n; ++i) {
      const double left = i > 0 ? l2[i] - l2[i - 1] : l2[1] - l2[0];
      const double right = i + 1 < n ? l2[i + 1] - l2[i] : l2[n - 1] - l2[n - 2];
      u.edf[i] *= std::min(1.0, 0.5 * (left + right));
      u.edf[i] = std::max(u.edf[i], 1e-3);
    }
  }
  std::vector<int> columns;
  if (options.fit_quantization) columns.push_back(kQ);
  if (options.fit_white) columns.push_back(kN);
  if (options.fit_bias_instability) columns.push_back(kB);
  if (options.fit_rate_random_walk) columns.push_back(kK);
  if (options.fit_gauss_markov) columns.push_back(kGm);
  const int extra = options.fit_gauss_markov ? 1 : 0;
  if (static_cast<int>(u.tau.size()) <
      static_cast<int>(columns.size()) + extra + 1) {
    return DataError("", 0, "curve",
                     "only " + std::to_string(u.tau.size()) +
                         " usable Allan points for " +
                         std::to_string(columns.size() + extra) +
                         " parameters");
  }
  const double tau_min = *std::min_element(u.tau.begin(), u.tau.end());
  const double tau_max = *std::max_element(u.tau.begin(), u.tau.end());
  double tc_lo = options.gm_tc_min_s > 0.0 ? options.gm_tc_min_s : 3.0 * tau_min;
  double tc_hi = options.gm_tc_max_s > 0.0 ? options.gm_tc_max_s : 10.0 * tau_max;
  if (options.select_terms) tc_hi = std::min(tc_hi, 0.5 * tau_max);  // hump inside the curve
  if (options.fit_gauss_markov && !(tc_hi > tc_lo)) {
    return DataError("", 0, "curve",
                     "the 1GMP Tc range is empty (tau_max / 2 = " + std::to_string(tc_hi) +
                         " s <= Tc min " + std::to_string(tc_lo) + " s)");
  }
  ColumnsFit fit;
  if (!options.select_terms) {
    fit = FitColumns(u, columns, options, tc_lo, tc_hi);
  } else {
    std::vector<int> current;
    std::vector<int> candidates;
    for (int c : columns) (c == kN ? current : candidates).push_back(c);
    if (current.empty()) {  // no white term: start from the first enabled one
      current.push_back(candidates.front());
      candidates.erase(candidates.begin());
    }
    fit = FitColumns(u, current, options, tc_lo, tc_hi);
    auto significant = [&](const ColumnsFit& f, int c) {
      return f.lin.coef[c] > options.select_z * f.lin.coef_sigma[c];
    };
    while (!candidates.empty()) {
      int best_k = -1;
      double best_drop = options.select_chi2;
      ColumnsFit best_fit;
      for (size_t k = 0; k < candidates.size(); ++k) {
        std::vector<int> trial = current;
        trial.push_back(candidates[k]);
        std::sort(trial.begin(), trial.end());
        const ColumnsFit f = FitColumns(u, trial, options, tc_lo, tc_hi);
        const double drop = fit.lin.chi2 - f.lin.chi2;
        if (drop > best_drop && significant(f, candidates[k])) {
          best_drop = drop;
          best_k = static_cast<int>(k);
          best_fit = f;
        }
      }
      if (best_k < 0) break;
      current.push_back(candidates[best_k]);
      std::sort(current.begin(), current.end());
      candidates.erase(candidates.begin() + best_k);
      fit = best_fit;
    }
    // Backward: drop terms that lost their significance (never the first).
    for (bool changed = true; changed && current.size() > 1;) {
      changed = false;
      for (size_t k = 0; k < current.size(); ++k) {
        if (current[k] == kN || significant(fit, current[k])) continue;
        current.erase(current.begin() + k);
        fit = FitColumns(u, current, options, tc_lo, tc_hi);
        changed = true;
        break;
      }
    }
  }
  const LinearFit& best = fit.lin;
  const double best_tc = fit.tc;
  const double log_tc_sigma = fit.log_tc_sigma;
  AllanNoiseTerms t;
  SetTerm(best.coef[kQ] , best.coef_sigma[kQ], &t.quantization,
          &t.quantization_sigma);
  SetTerm(best.coef[kN], best.coef_sigma[kN], &t.white, &t.white_sigma);
  SetTerm(best.coef[kB], best.coef_sigma[kB], &t.bias_instability,
          &t.bias_instability_sigma);
  SetTerm(best.coef[kK], best.coef_sigma[kK], &t.rate_random_walk,
          &t.rate_random_walk_sigma);
  SetTerm(best.coef[kGm], best.coef_sigma[kGm], &t.gm_sigma, &t.gm_sigma_sigma);
  if (t.gm_sigma > 0.0) {
    t.gm_tc_s = best_tc;
    t.gm_tc_sigma_s = best_tc * log_tc_sigma;
  }
  t.chi2 = best.chi2;
  t.points_used = static_cast<int>(u.tau.size());
  return t;
}

StatusOr<AllanSlopeReadings> ReadAllanSlopes(
    const std::vector<AllanPoint>& curve) {
  if (curve.size() < 3) {
    return DataError("", 0, "curve", "need >= 3 Allan points for slopes");
  }
  for (const AllanPoint& p : curve) {
    if (!(p.adev > 0.0 && p.tau_s > 0.0)) {
      return DataError("", 0, "curve", "non-positive ADEV or tau");
    }
  }
  // Index of the segment whose slope is closest to `target`.
  auto closest = [&](double target) {
    size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < curve.size(); ++i) {
      const double slope =
          (std::log10(curve[i + 1].adev) - std::log10(curve[i].adev)) /
          (std::log10(curve[i + 1].tau_s) - std::log10(curve[i].tau_s));
      if (std::fabs(slope - target) < best_d) {
        best_d = std::fabs(slope - target);
        best = i;
      }
    }
    return best;
  };
  AllanSlopeReadings r;
  const size_t iw = closest(-0.5);
  r.white = curve[iw].adev * std::sqrt(curve[iw].tau_s);
  r.white_tau_s = curve[iw].tau_s;
  const size_t ib = closest(0.0);
  r.bias_instability = curve[ib].adev / std::sqrt(kBiasFactor);
  r.bias_instability_tau_s = curve[ib].tau_s;
  const size_t ik = closest(0.5);
  r.rate_random_walk = curve[ik].adev * std::sqrt(3.0 / curve[ik].tau_s);
  r.rate_random_walk_tau_s = curve[ik].tau_s;
  size_t imax = 0;
  for (size_t i = 1; i < curve.size(); ++i) {
    if (curve[i].adev > curve[imax].adev) imax = i;
  }
  r.adev_max = curve[imax].adev;
  r.adev_max_tau_s = curve[imax].tau_s;
  // IEEE 952 Fig. C.5: the 1GMP ADEV peaks at tau = 1.89 Tc with value
  // 0.618 sigma.
  r.gm_tc_s = r.adev_max_tau_s / 1.89;
  r.gm_sigma = r.adev_max / 0.618;
  return r;
}

GyroNoiseTermsPhysical GyroTermsToPhysical(const AllanNoiseTerms& t) {
  GyroNoiseTermsPhysical g;
  g.quantization_deg = RadToDeg(t.quantization);
  g.arw_deg_per_sqrt_h = RadPerSqrtSToDegPerSqrtHour(t.white);
  g.bias_instability_deg_per_h = RadPerSToDegPerHour(t.bias_instability);
  // rad/s/sqrt(s) -> deg/h/sqrt(h): 1/s = 3600/h, 1/sqrt(s) = 60/sqrt(h).
  g.rrw_deg_per_h_per_sqrt_h =
      RadPerSToDegPerHour(t.rate_random_walk) * std::sqrt(kSecondsPerHour);
  g.gm_sigma_deg_per_h = RadPerSToDegPerHour(t.gm_sigma);
  g.gm_tc_s = t.gm_tc_s;
  return g;
}

AccelNoiseTermsPhysical AccelTermsToPhysical(const AllanNoiseTerms& t) {
  AccelNoiseTermsPhysical a;
  a.quantization_m_per_s = t.quantization;
  a.vrw_m_per_s_per_sqrt_h = MpsPerSqrtSToMpsPerSqrtHour(t.white);
  a.bias_instability_ug = t.bias_instability / MicroGToMps2(1.0);
  // m/s^2/sqrt(s) -> m/s/h/sqrt(h).
  a.rrw_m_per_s_per_h_per_sqrt_h =
      t.rate_random_walk * kSecondsPerHour * std::sqrt(kSecondsPerHour);
  a.gm_sigma_ug = t.gm_sigma / MicroGToMps2(1.0);
  a.gm_tc_s = t.gm_tc_s;
  return a;
}

}  // namespace bridgenav::identification
