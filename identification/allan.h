// Overlapping Allan variance of rate data (gyro rate, specific force) with
// the three normalisations met in practice, octave / dense cluster sizes and
// confidence intervals.
//
// Definitions (IEEE Std 952-1997, Annex C; Riley, NIST SP 1065, 2008,
// eq. 11 for the overlapping estimator). Rate samples y[0..N-1] at interval
// dt, cluster size m, tau = m dt. With the phase (angle) x[k] = dt * sum_{i<k}
// y[i] (x[0] = 0, N+1 points) the overlapping AVAR is
//   AVAR(tau) = sum_k (x[k+2m] - 2 x[k+m] + x[k])^2 / (2 tau^2 n_terms).
// Conventions (which k are summed and what divides):
//   kAllantools  allantools `oadev(y, data_type='freq')`: mean removed,
//                k = 0..N-2m, n_terms = N+1-2m, divisor n_terms.
//   kMatlab      MATLAB `allanvar` (theta = cumsum(omega) dt, no leading 0):
//                identical to kAllantools on y[1:], n_terms = N-2m.
//   kMaximalOverlapSmac  the "maximal-overlap" estimator of the SMAC-Group
//                `avar`/`gmwm` R packages with which the ADIS16405 reference
//                curve was published: it sums k = 0..N-2m-1 (the last cluster
//                pair is dropped, n_terms = N-2m) but divides by N-2m+1.
//                Found by matching adis16405_imu1_allan_reference.csv to
//                ~1e-13 at all 108 points (docs/identification.md, section 9).
//
// Numerics: the cumulative sum is accumulated in long double and stored as
// exact anchors (one per 4096 samples) plus small double residuals, so the
// second differences of a 1e6+ sample record lose no digits (error eps times
// the within-block excursion of the sum, not eps times the sum); each tau
// costs one vectorisable O(N) pass.
#ifndef BRIDGENAV_IDENTIFICATION_ALLAN_H_
#define BRIDGENAV_IDENTIFICATION_ALLAN_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace bridgenav::identification {

enum class AllanConvention { kAllantools, kMatlab, kMaximalOverlapSmac };

// "allantools", "matlab", "smac_mo".
std::string AllanConventionName(AllanConvention convention);
StatusOr<AllanConvention> ParseAllanConvention(const std::string& name);

// Equivalent degrees of freedom used for the chi-square interval.
enum class AllanEdfModel {
  // edf = K - 1 with K = N/m clusters: the IEEE 952 annex error
  // 1/sqrt(2(K-1)) of ADEV expressed as a chi-square (var(AVAR)/AVAR^2 =
  // 2/edf). Conservative for the overlapping estimator.
  kIeee952,
  // Overlapping estimator, white FM (= angle/velocity random walk) noise:
  // edf = (3(N-1)/(2m) - 2(N-2)/N) * 4m^2/(4m^2+5) (Howe, Allan & Barnes
  // 1981; NIST SP 1065 Table 12).
  kWhiteNoiseOverlapping,
};

struct AllanPoint {
  int64_t m = 0;           // cluster size [samples]
  double tau_s = 0.0;      // m * dt
  double avar = 0.0;       // [unit^2] (unit of the input series)
  double adev = 0.0;       // sqrt(avar)
  int64_t n_terms = 0;     // squared second differences summed
  double clusters = 0.0;   // K = N / m
  // Relative 1-sigma error of ADEV, 1/sqrt(2(K-1)) (IEEE 952 annex C).
  double adev_rel_sigma = 0.0;
  double edf = 0.0;        // equivalent degrees of freedom (options.edf_model)
  // Two-sided chi-square interval of AVAR at options.confidence:
  // [avar edf / chi2_{(1+c)/2}(edf), avar edf / chi2_{(1-c)/2}(edf)].
  double avar_lo = 0.0;
  double avar_hi = 0.0;
};

struct AllanOptions {
  AllanConvention convention = AllanConvention::kAllantools;
  AllanEdfModel edf_model = AllanEdfModel::kIeee952;
  double confidence = 0.683;  // in (0, 1)
  Status Validate() const;
};

// m = 1, 2, 4, ... with 2m <= N-1 (every convention has >= 1 term).
std::vector<int64_t> OctaveClusterSizes(int64_t n_samples);
// Log-spaced cluster sizes, `per_decade` points per decade from m = 1 to
// (N-1)/2, rounded to integers, duplicates removed, increasing.
std::vector<int64_t> DenseClusterSizes(int64_t n_samples, int per_decade);
// m = round(tau / dt) for each tau (allantools' tau handling), m >= 1,
// duplicates removed, increasing, limited to 2m <= N-1.
std::vector<int64_t> ClusterSizesForTaus(const std::vector<double>& taus_s,
                                         double dt_s, int64_t n_samples);

// Overlapping Allan variance of `y` (rate samples at interval dt_s) at the
// given cluster sizes. Errors: dt_s <= 0, fewer than 3 samples, non-finite
// samples (field "y[k]"), m < 1 or too large for the record, bad options.
StatusOr<std::vector<AllanPoint>> OverlappingAllanVariance(
    const std::vector<double>& y, double dt_s,
    const std::vector<int64_t>& cluster_sizes,
    const AllanOptions& options = AllanOptions());

// Equivalent degrees of freedom of one point (see AllanEdfModel).
double AllanEdf(AllanEdfModel model, int64_t n_samples, int64_t m);

// Quantile of the chi-square distribution with `dof` degrees of freedom at
// probability p in (0, 1) by the Wilson-Hilferty transformation (Johnson,
// Kotz & Balakrishnan 1994, eq. 18.24): dof (1 - 2/(9 dof) + z sqrt(2/(9
// dof)))^3 with z the normal quantile (Newton on std::erfc). Relative error
// below 1% for dof >= 10 and below 1e-4 for dof >= 100 (0.68-0.95
// intervals): ample for error bars.
double ChiSquareQuantile(double p, double dof);

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_IDENTIFICATION_ALLAN_H_
