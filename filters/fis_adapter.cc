#include "filters/fis_adapter.h"

#include <fl/Headers.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <utility>

#include "core/io/text_util.h"

namespace bridgenav::filters {

extern const char kDefaultFisRules[];  // data/fis/fis_soekf.fll, compiled in

namespace {

// Variable names the adapter reads and writes; see data/fis/fis_soekf.fll.
constexpr char kTauN[] = "tau_n";
constexpr char kDtauN[] = "dtau_n";
constexpr char kDeltaMu[] = "delta_mu";
constexpr char kDeltaEta[] = "delta_eta";

Status FieldError(const std::string& field, const std::string& what) {
  return Status::Error("field 'fis." + field + "': " + what);
}

Status CheckScaleBounds(double min, double max, const char* min_key,
                        const char* max_key) {
  if (!(min > 0.0 && min <= 1.0)) {
    return FieldError(min_key, "must be in (0, 1], got " + io::FormatSignificant(min, 6));
  }
  if (!(max >= 1.0 && std::isfinite(max))) {
    return FieldError(max_key,
                      "must be >= 1 and finite, got " + io::FormatSignificant(max, 6));
  }
  return Status::Ok();
}

// A fuzzy output that no rule activated is the variable's default, which a
// user's FLL file may set to nan: no evidence, no step.
double StepOrZero(double step) { return std::isfinite(step) ? step : 0.0; }

// (COV - alpha) / (COV + alpha) = tanh(ln(COV / alpha) / 2), in [-1, 1];
// cov > 0, alpha >= 0.
double NormalisedIncompatibility(double cov, double alpha) {
  return (cov - alpha) / (cov + alpha);
}

}  // namespace

Status FisOptions::Validate() const {
  if (window_epochs < 2) {
    return FieldError("window_epochs",
                      "must be >= 2, got " + std::to_string(window_epochs));
  }
  if (rule_file.empty()) return FieldError("rule_file", "must not be empty");
  BRIDGENAV_RETURN_IF_ERROR(CheckScaleBounds(mu_min, mu_max, "mu_min", "mu_max"));
  return CheckScaleBounds(eta_min, eta_max, "eta_min", "eta_max");
}

FisOptions FisOptionsFromConfig(const RunConfig::Fis& fis) {
  FisOptions o;
  o.window_epochs = fis.window_epochs;
  o.rule_file = fis.rule_file;
  o.mu_min = fis.mu_min;
  o.mu_max = fis.mu_max;
  o.eta_min = fis.eta_min;
  o.eta_max = fis.eta_max;
  return o;
}

StatusOr<FisAdapter> FisAdapter::Create(const FisOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  const std::string& path = options.rule_file;
  auto file_error = [&path](const std::string& what) {
    return DataError(path, 0, "", "FIS rule base: " + what);
  };
  const bool builtin = !std::ifstream(path).good() && path == FisOptions().rule_file;
  if (!builtin && !std::ifstream(path).good()) return file_error("cannot open the file");
  if (builtin) {
    VLOG(1) << path << " not found from the working directory: using the built-in copy";
  }

  // fuzzylite reports errors by throwing fl::Exception: this is the boundary.
  std::unique_ptr<fl::Engine> engine;
  try {
    engine.reset(builtin ? fl::FllImporter().fromString(kDefaultFisRules)
                         : fl::FllImporter().fromFile(path));
  } catch (const fl::Exception& e) {
    // what() ends in "\n{at <function> [line:N]}", fuzzylite's own location.
    const std::string what = e.what();
    return file_error("not a valid FLL file: " + what.substr(0, what.find('\n')));
  } catch (const std::exception& e) {
    return file_error(std::string("cannot be read: ") + e.what());
  }
  if (engine == nullptr) return file_error("the FLL importer returned no engine");

  for (const char* name : {kTauN, kDtauN}) {
    if (!engine->hasInputVariable(name)) {
      return file_error(std::string("needs the input variable '") + name + "'");
    }
  }
  for (const char* name : {kDeltaMu, kDeltaEta}) {
    if (!engine->hasOutputVariable(name)) {
      return file_error(std::string("needs the output variable '") + name + "'");
    }
  }
  if (engine->numberOfRuleBlocks() == 0) return file_error("has no rule block");
  std::string not_ready;
  if (!engine->isReady(&not_ready)) {
    return file_error("engine not ready: " + not_ready);
  }
  return FisAdapter(options, std::move(engine));
}

FisAdapter::FisAdapter(const FisOptions& options, std::unique_ptr<fl::Engine> engine)
    : options_(options),
      engine_(std::move(engine)),
      eta_decay_(1.0 - 1.0 / options_.window_epochs) {
  tau_n_ = engine_->getInputVariable(kTauN);
  dtau_n_ = engine_->getInputVariable(kDtauN);
  delta_mu_ = engine_->getOutputVariable(kDeltaMu);
  delta_eta_ = engine_->getOutputVariable(kDeltaEta);
  for (Window& w : windows_) w.v2.resize(kMaxDim, options_.window_epochs);
  Reset();
}

FisAdapter::FisAdapter(FisAdapter&&) noexcept = default;
FisAdapter& FisAdapter::operator=(FisAdapter&&) noexcept = default;
FisAdapter::~FisAdapter() = default;

void FisAdapter::Reset() {
  for (Window& w : windows_) {
    w.dim = 0;
    w.count = 0;
    w.next = 0;
    w.has_prev_alpha = false;
    w.v2.setZero();
    w.mu.setOnes();
    w.prev_alpha.setZero();
  }
  eta_ = 1.0;
  rejected_updates_ = 0;
}

FisAdapter::Scales FisAdapter::CurrentScales(const Window& w, int dim) const {
  Scales s;
  s.mu = w.mu.head(dim);
  s.eta = eta_;
  return s;
}

FisAdapter::Scales FisAdapter::Update(
    int kind, const Eigen::Ref<const Eigen::VectorXd>& innovation,
    const Eigen::Ref<const Eigen::MatrixXd>& innovation_cov) {
  CHECK(kind >= 0 && kind < kMaxKinds)
      << "FIS measurement kind " << kind << " outside [0, " << kMaxKinds << ")";
  const int m = static_cast<int>(innovation.size());
  CHECK(m >= 1 && m <= kMaxDim) << "FIS update of dimension " << m;
  CHECK(innovation_cov.rows() == m && innovation_cov.cols() == m)
      << "innovation covariance is " << innovation_cov.rows() << "x"
      << innovation_cov.cols() << " for an innovation of size " << m;
  Window& w = windows_[kind];
  if (w.dim == 0) w.dim = m;
  CHECK_EQ(w.dim, m) << "FIS measurement kind " << kind
                     << " changed its dimension; use one kind per axis layout";

  const auto cov = innovation_cov.diagonal();
  if (!innovation.allFinite() || !cov.allFinite() || (cov.array() <= 0.0).any()) {
    ++rejected_updates_;
    return CurrentScales(w, m);
  }

  // Ring buffer of squared innovations; alpha (eq. 18) is summed afresh from
  // the D stored values (120 flops) so that no running sum drifts.
  const int d = options_.window_epochs;
  w.v2.col(w.next).head(m) = innovation.array().square().matrix();
  w.next = (w.next + 1) % d;
  if (w.count < d) ++w.count;
  if (w.count < d) return CurrentScales(w, m);

  double delta_eta_sum = 0.0;
  for (int i = 0; i < m; ++i) {
    const double alpha = w.v2.row(i).sum() / d;
    const double tau_n = NormalisedIncompatibility(cov(i), alpha);
    const double dtau_n = w.has_prev_alpha
                              ? tau_n - NormalisedIncompatibility(cov(i), w.prev_alpha(i))
                              : 0.0;
    w.prev_alpha(i) = alpha;

    tau_n_->setValue(tau_n);
    dtau_n_->setValue(dtau_n);
    engine_->process();
    const double delta_mu = StepOrZero(delta_mu_->getValue());
    delta_eta_sum += StepOrZero(delta_eta_->getValue());
    w.mu(i) = std::clamp(w.mu(i) * std::exp(delta_mu), options_.mu_min, options_.mu_max);
  }
  w.has_prev_alpha = true;
  eta_ = std::clamp(std::exp(eta_decay_ * std::log(eta_) + delta_eta_sum / m),
                    options_.eta_min, options_.eta_max);
  return CurrentScales(w, m);
}

}  // namespace bridgenav::filters
