// Fuzzy adaptation of the measurement and process noise of the FIS-SOEKF:
// innovation-based adaptive estimation (covariance matching), section 3.2 of
// the paper, eqs. 18-19. A policy object: it reads innovation statistics and
// returns noise scale factors; it never touches the filter's covariance P.
//
// Per GNSS update k of measurement kind c with innovation v_k (m <= 6 axes) and
// the predicted innovation covariance COV_k = H P- H^T + mu R (eq. 4, with the
// scales the filter applied), per axis i:
//   alpha_ii = 1/D sum_{j=k-D+1..k} v_j,i^2           (eq. 18, diagonal)
//   tau_i    = COV_ii - alpha_ii                       (eq. 19, degree of
//                                                       incompatibility)
//   tau_n,i  = (COV_ii - alpha_ii) / (COV_ii + alpha_ii) in [-1, 1]
//            = tanh(ln(COV_ii / alpha_ii) / 2)
//   dtau_n,i = tau_n(COV_ii, alpha_ii(k)) - tau_n(COV_ii, alpha_ii(k-1))
//              (the change of tau between epochs due to the innovations, at
//              the current COV, so that the adapter's own mu steps and the
//              convergence of P do not count; 0 at the first full window)
// The Mamdani engine of the rule file (fuzzylite FLL, data/fis/fis_soekf.fll)
// maps (tau_n,i, dtau_n,i) to log steps (delta_mu_i, delta_eta_i); then
//   ln mu_i(k) = ln mu_i(k-1) + delta_mu_i,  clamped to [mu_min, mu_max]
//   ln eta(k)  = (1 - 1/D) ln eta(k-1) + mean_i delta_eta_i,
//                                           clamped to [eta_min, eta_max].
// The normalisation makes the universes dimensionless and symmetric: an R too
// large by a factor f gives the same |tau_n| as one too small by f. eta
// forgets with the window's time constant: a pure sum of fuzzy steps is a
// random walk. See docs/fis.md for the rule table and what the tests show.
//
// Measurement kinds: the axis layout of a GNSS update changes between epochs
// (position only, position + velocity). Each kind (0 <= kind < kMaxKinds,
// chosen by the caller, e.g. 0 = position, 1 = position + velocity) has its
// own innovation window, its own mu and its own previous alpha; its dimension
// is fixed by its first update. eta is shared by all kinds, since the filter
// has one Q. Until a kind's window holds D innovations its mu is 1 (neutral)
// and it does not change eta.
//
// Memory: the windows are allocated by Create; Update does not allocate
// (fuzzylite's Engine::process may).
#ifndef BRIDGENAV_FILTERS_FIS_ADAPTER_H_
#define BRIDGENAV_FILTERS_FIS_ADAPTER_H_

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "core/run_config.h"
#include "core/status.h"

namespace fl {
class Engine;
class InputVariable;
class OutputVariable;
}  // namespace fl

namespace bridgenav::filters {

// Names and defaults as in the run configuration's fis section
// (core/run_config.h).
struct FisOptions {
  int window_epochs = 20;  // D of eq. 18, >= 2
  // fuzzylite FLL rule base; a relative path is relative to the working
  // directory. Needs inputs tau_n, dtau_n and outputs delta_mu, delta_eta.
  // The default path, when it does not exist from the working directory,
  // loads the copy of data/fis/fis_soekf.fll compiled into the library.
  std::string rule_file = "data/fis/fis_soekf.fll";
  double mu_min = 0.1;  // bounds of the R scale: 0 < mu_min <= 1 <= mu_max
  double mu_max = 10.0;
  double eta_min = 0.1;  // bounds of the Q scale: 0 < eta_min <= 1 <= eta_max
  double eta_max = 10.0;

  // Errors name the field ("fis.mu_min: ...").
  Status Validate() const;
};

FisOptions FisOptionsFromConfig(const RunConfig::Fis& fis);

class FisAdapter {
 public:
  static constexpr int kMaxDim = 6;    // position and velocity
  static constexpr int kMaxKinds = 4;  // measurement kinds with own windows

  using AxisVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;

  // Multiplicative scale factors for the next use of R (per axis) and Q.
  struct Scales {
    AxisVector mu;  // size m of the update
    double eta = 1.0;
  };

  // Validates the options and loads the rule file; an error names the file
  // (missing, unreadable, not FLL, or without the expected variables).
  static StatusOr<FisAdapter> Create(const FisOptions& options);

  FisAdapter(FisAdapter&&) noexcept;
  FisAdapter& operator=(FisAdapter&&) noexcept;
  ~FisAdapter();

  // One GNSS update of measurement kind `kind`: innovation v (m <= kMaxDim)
  // and the innovation covariance the filter used (m x m, only its diagonal
  // is read). Returns the scales to apply from now on. An epoch with a
  // non-finite value or a non-positive COV_ii is not used (counted in
  // rejected_updates()) and returns the current scales. Programmer errors
  // (CHECK): kind out of range, m out of [1, kMaxDim], sizes that disagree, a
  // dimension different from the kind's first update.
  Scales Update(int kind, const Eigen::Ref<const Eigen::VectorXd>& innovation,
                const Eigen::Ref<const Eigen::MatrixXd>& innovation_cov);

  // Empties every window; all scales return to 1.
  void Reset();

  double eta() const { return eta_; }
  int rejected_updates() const { return rejected_updates_; }
  const FisOptions& options() const { return options_; }

 private:
  struct Window {
    int dim = 0;    // 0 until the first update of this kind
    int count = 0;  // innovations held, <= D
    int next = 0;   // ring position of the next innovation
    bool has_prev_alpha = false;
    Eigen::Matrix<double, kMaxDim, Eigen::Dynamic> v2;  // squared innovations
    Eigen::Matrix<double, kMaxDim, 1> mu;
    Eigen::Matrix<double, kMaxDim, 1> prev_alpha;  // alpha_ii of the previous epoch
  };

  FisAdapter(const FisOptions& options, std::unique_ptr<fl::Engine> engine);
  Scales CurrentScales(const Window& w, int dim) const;

  FisOptions options_;
  std::unique_ptr<fl::Engine> engine_;
  // Owned by engine_ (stable across moves of the unique_ptr).
  fl::InputVariable* tau_n_ = nullptr;
  fl::InputVariable* dtau_n_ = nullptr;
  fl::OutputVariable* delta_mu_ = nullptr;
  fl::OutputVariable* delta_eta_ = nullptr;
  double eta_decay_;  // 1 - 1/D: ln eta forgets with the window's time constant
  std::array<Window, kMaxKinds> windows_;
  double eta_ = 1.0;
  int rejected_updates_ = 0;
};

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_FIS_ADAPTER_H_
