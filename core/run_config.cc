#include "core/run_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/io/readers.h"
#include "core/io/yaml_util.h"
#include "core/units.h"

namespace bridgenav {
namespace {

// ---- enum spellings (index = enum value) ---------------------------------

template <typename E>
struct EnumNames;
template <>
struct EnumNames<ImuFormat> {
  static constexpr std::array<const char*, 5> kNames = {"csv", "kfgins", "drive0708",
                                                        "columns", "adis16405"};
};
template <>
struct EnumNames<ImuGyroUnit> {
  static constexpr std::array<const char*, 2> kNames = {"dps", "rad_per_s"};
};
template <>
struct EnumNames<ImuAccUnit> {
  static constexpr std::array<const char*, 2> kNames = {"g", "mps2"};
};
template <>
struct EnumNames<ColumnDelimiter> {
  static constexpr std::array<const char*, 4> kNames = {",", ";", "tab", "space"};
};
template <>
struct EnumNames<ImuTimeTag> {
  static constexpr std::array<const char*, 2> kNames = {"end", "start"};
};
template <>
struct EnumNames<GnssStdSource> {
  static constexpr std::array<const char*, 2> kNames = {"fixed", "hdop"};
};
template <>
struct EnumNames<GnssErrorStatesMode> {
  static constexpr std::array<const char*, 3> kNames = {"false", "true", "auto"};
};
template <>
struct EnumNames<Solution> {
  static constexpr std::array<const char*, 5> kNames = {"fs", "soekf", "soekf-gm", "ekf",
                                                        "ekf-rw"};
};
template <>
struct EnumNames<InitMode> {
  static constexpr std::array<const char*, 4> kNames = {"auto", "static", "moving",
                                                        "reference"};
};
template <>
struct EnumNames<LinearSolver> {
  static constexpr std::array<const char*, 2> kNames = {"sparse_normal_cholesky",
                                                        "dense_schur"};
};
template <>
struct EnumNames<RobustLoss> {
  static constexpr std::array<const char*, 3> kNames = {"none", "huber", "cauchy"};
};

template <>
struct EnumNames<Backend> {
  static constexpr std::array<const char*, 4> kNames = {"filter", "outage-smoother",
                                                        "full-smoother", "rts"};
};

template <typename E>
const char* EnumToString(E v) {
  return EnumNames<E>::kNames.at(static_cast<size_t>(v));
}

// Parses an enum spelling; on failure returns the message.
template <typename E>
std::optional<std::string> ParseEnum(const std::string& text, E* out) {
  std::string expected;
  for (size_t i = 0; i < EnumNames<E>::kNames.size(); ++i) {
    if (text == EnumNames<E>::kNames[i]) {
      *out = static_cast<E>(i);
      return std::nullopt;
    }
    expected += std::string(i ? " | " : "") + EnumNames<E>::kNames[i];
  }
  return "unknown value '" + text + "' (expected " + expected + ")";
}

// ---- text <-> numbers -----------------------------------------------------

// Shortest "%.Ng" that reads back to the same double (at most 17 digits);
// numbers below 1e17 keep their integer digits ("30", not "3e+01").
std::string FormatDouble(double v) {
  if (v == 0.0) return std::signbit(v) ? "-0" : "0";
  const int exponent = static_cast<int>(std::floor(std::log10(std::abs(v))));
  char buf[40];
  for (int digits = exponent >= 0 && exponent < 17 ? exponent + 1 : 1; digits <= 17;
       ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::optional<double> ParseDouble(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (end == begin || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::array<double, 3>> ParseTriple(const std::string& text) {
  std::array<double, 3> out{};
  size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t comma = text.find(',', start);
    if ((i < 2) == (comma == std::string::npos)) return std::nullopt;
    const std::optional<double> v = ParseDouble(text.substr(start, comma - start));
    if (!v) return std::nullopt;
    out[i] = *v;
    start = comma + 1;
  }
  return out;
}

// "0,1,2": three column indices 0..kMaxColumn.
constexpr int kMaxColumn = 10000;
std::optional<std::array<int, 3>> ParseColumnTriple(const std::string& text) {
  std::array<int, 3> out{};
  size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const size_t comma = text.find(',', start);
    if ((i < 2) == (comma == std::string::npos)) return std::nullopt;
    const std::string item = text.substr(start, comma - start);
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 0 || v > kMaxColumn) return std::nullopt;
    out[i] = static_cast<int>(v);
    start = comma + 1;
  }
  return out;
}

std::optional<int> ParseInt(const std::string& text) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < -1000000 || v > 1000000) return std::nullopt;
  return static_cast<int>(v);
}

// ---- the schema, once: every (section, key, member) -----------------------

// Calls v.Section(name) before each section's fields and v(key, member) for
// every field, in file order. Config is RunConfig or const RunConfig.
template <typename Config, typename Visitor>
void VisitSchema(Config& c, Visitor& v) {
  v.Section("imu");
  v("file", c.imu.file);
  v("format", c.imu.format);
  v("rate_hz", c.imu.rate_hz);
  v("gps_week", c.imu.gps_week);
  v("tag_file", c.imu.tag_file);
  v("columns_gyro", c.imu.columns_gyro);
  v("columns_acc", c.imu.columns_acc);
  v("columns_gyro_unit", c.imu.columns_gyro_unit);
  v("columns_acc_unit", c.imu.columns_acc_unit);
  v("columns_header_lines", c.imu.columns_header_lines);
  v("columns_time", c.imu.columns_time);
  v("columns_time_unit_s", c.imu.columns_time_unit_s);
  v("columns_delimiter", c.imu.columns_delimiter);
  v("time_tag", c.imu.time_tag);
  v("axes", c.imu.axes);
  v.Section("gnss");
  v("file", c.gnss.file);
  v("position_std_source", c.gnss.position_std_source);
  v("position_std_m", c.gnss.position_std_m);
  v("uere_m", c.gnss.uere_m);
  v("vertical_std_ratio", c.gnss.vertical_std_ratio);
  v("velocity_std_mps", c.gnss.velocity_std_mps);
  v("outages_file", c.gnss.outages_file);
  v("error_states", c.gnss.error_states);
  v("error_gm_sigma_enu_m", c.gnss.error_gm_sigma_enu_m);
  v("error_gm_correlation_time_s", c.gnss.error_gm_correlation_time_s);
  v("error_white_sigma_enu_m", c.gnss.error_white_sigma_enu_m);
  v.Section("sensor");
  v("lever_arm_m", c.sensor.lever_arm_m);
  v("mounting_rpy_deg", c.sensor.mounting_rpy_deg);
  v("imu_time_offset_s", c.sensor.imu_time_offset_s);
  v("p0_pos_sigma_enu_m", c.sensor.p0_pos_sigma_enu_m);
  v("p0_vel_sigma_enu_mps", c.sensor.p0_vel_sigma_enu_mps);
  v("p0_roll_pitch_sigma_deg", c.sensor.p0_roll_pitch_sigma_deg);
  v("p0_heading_sigma_deg", c.sensor.p0_heading_sigma_deg);
  v("p0_gyro_bias_sigma_dps", c.sensor.p0_gyro_bias_sigma_dps);
  v("p0_accel_bias_sigma_mg", c.sensor.p0_accel_bias_sigma_mg);
  v.Section("noise");
  v("model_file", c.noise.model_file);
  v("process_noise_scale", c.noise.process_noise_scale);
  v.Section("filter");
  v("solution", c.filter.solution);
  v("gating_probability", c.filter.gating_probability);
  v("covariance_interval_s", c.filter.covariance_interval_s);
  v("divergence_nis_threshold", c.filter.divergence_nis_threshold);
  v("divergence_count", c.filter.divergence_count);
  v("divergence_count_after_gap", c.filter.divergence_count_after_gap);
  v("divergence_gap_s", c.filter.divergence_gap_s);
  v("divergence_inflation_max", c.filter.divergence_inflation_max);
  v("second_gm_states", c.filter.second_gm_states);
  v.Section("fis");
  v("window_epochs", c.fis.window_epochs);
  v("rule_file", c.fis.rule_file);
  v("mu_min", c.fis.mu_min);
  v("mu_max", c.fis.mu_max);
  v("eta_min", c.fis.eta_min);
  v("eta_max", c.fis.eta_max);
  v.Section("init");
  v("mode", c.init.mode);
  v("static_duration_s", c.init.static_duration_s);
  v("min_speed_mps", c.init.min_speed_mps);
  v("reference_file", c.init.reference_file);
  v.Section("smoother");
  v("backend", c.smoother.backend);
  v("t_pre_s", c.smoother.t_pre_s);
  v("t_post_s", c.smoother.t_post_s);
  v("node_spacing_s", c.smoother.node_spacing_s);
  v("linear_solver", c.smoother.linear_solver);
  v("max_iterations", c.smoother.max_iterations);
  v("max_solver_time_s", c.smoother.max_solver_time_s);
  v("num_threads", c.smoother.num_threads);
  v("robust_loss", c.smoother.robust_loss);
  v("loss_scale", c.smoother.loss_scale);
  v("min_outage_s", c.smoother.min_outage_s);
  v("max_relinearizations", c.smoother.max_relinearizations);
  v("relinearize_scale", c.smoother.relinearize_scale);
  v("estimate_stochastic", c.smoother.estimate_stochastic);
  v("log_beta_prior_sd", c.smoother.log_beta_prior_sd);
  v("log_sigma_prior_sd", c.smoother.log_sigma_prior_sd);
  v("joint_stochastic_prior", c.smoother.joint_stochastic_prior);
  v("ar_weight", c.smoother.ar_weight);
  v("compute_covariance", c.smoother.compute_covariance);
  v("summary_file", c.smoother.summary_file);
  v("gnss_error_states", c.smoother.gnss_error_states);
  v("white_filter_prior_shift", c.smoother.white_filter_prior_shift);
  v("reinit_filter", c.smoother.reinit_filter);
  v("fis_r_scales", c.smoother.fis_r_scales);
  v("fis_q_scales", c.smoother.fis_q_scales);
  v.Section("constraints");
  v("enabled", c.constraints.enabled);
  v("nhc_interval_s", c.constraints.nhc_interval_s);
  v("nhc_std_mps", c.constraints.nhc_std_mps);
  v("nhc_aided_interval_s", c.constraints.nhc_aided_interval_s);
  v("nhc_aided_std_mps", c.constraints.nhc_aided_std_mps);
  v("nhc_smoother_std_mps", c.constraints.nhc_smoother_std_mps);
  v("nhc_lever_arm_m", c.constraints.nhc_lever_arm_m);
  v("zupt_window_s", c.constraints.zupt_window_s);
  v("zupt_threshold_scale", c.constraints.zupt_threshold_scale);
  v("zupt_std_mps", c.constraints.zupt_std_mps);
  v("zupt_max_speed_mps", c.constraints.zupt_max_speed_mps);
  v("zaru_std_scale", c.constraints.zaru_std_scale);
  v("auto_mounting", c.constraints.auto_mounting);
  v("auto_mounting_s", c.constraints.auto_mounting_s);
  v("mounting_states", c.constraints.mounting_states);
  v("mounting_sigma0_deg", c.constraints.mounting_sigma0_deg);
  v("odometer_file", c.constraints.odometer_file);
  v("odo_std_mps", c.constraints.odo_std_mps);
  v("odo_lever_arm_m", c.constraints.odo_lever_arm_m);
  v("odo_distance_per_tick_m", c.constraints.odo_distance_per_tick_m);
  v("odo_scale_sigma0", c.constraints.odo_scale_sigma0);
  v.Section("output");
  v("file", c.output.file);
  v("rate_hz", c.output.rate_hz);
  v("debug_out", c.output.debug_out);
  v("write_std", c.output.write_std);
  v.Section("");
}

// Reads every field of one file; keeps the section maps for error lines.
class Reader {
 public:
  explicit Reader(io::YamlMap* root) : root_(root) {}

  void Section(const std::string& name) {
    if (!status_.ok()) return;
    if (current_) status_ = current_->CheckNoUnknownKeys();
    current_ = nullptr;
    if (name.empty() || !status_.ok()) return;
    if (!root_->Has(name)) {  // absent or empty ("imu:" alone): all defaults
      std::string unused;
      status_ = root_->GetOptional(name, &unused);  // marks the key as known
      return;
    }
    StatusOr<io::YamlMap> child = root_->Child(name);
    if (!child.ok()) {
      status_ = child.status();
      return;
    }
    current_ = &sections_.insert_or_assign(name, std::move(child).value()).first->second;
  }

  template <typename T>
  void operator()(const char* key, T& field) {
    if (!status_.ok() || !current_) return;
    if constexpr (std::is_enum_v<T>) {
      std::string text;
      status_ = current_->GetOptional(key, &text);
      if (!status_.ok() || !current_->Has(key)) return;
      if (auto error = ParseEnum(text, &field)) status_ = current_->Error(key, *error);
    } else if constexpr (std::is_same_v<T, std::array<double, 3>> ||
                         std::is_same_v<T, std::array<int, 3>>) {
      if (!current_->Has(key)) {
        std::string unused;
        status_ = current_->GetOptional(key, &unused);
        return;
      }
      std::vector<typename T::value_type> values;
      status_ = current_->GetVector(key, &values, 3);
      if (status_.ok()) std::copy(values.begin(), values.end(), field.begin());
    } else {
      status_ = current_->GetOptional(key, &field);
    }
  }

  const Status& status() const { return status_; }
  // The error for section.key at the key's line (the section's when the key
  // is absent; the file alone when the section is absent too).
  Status Error(const std::string& section, const std::string& key,
               const std::string& what) const {
    const auto it = sections_.find(section);
    if (it != sections_.end()) return it->second.Error(key, what);
    return DataError(root_->file(), 0, section + "." + key, what);
  }

 private:
  io::YamlMap* root_;
  io::YamlMap* current_ = nullptr;
  std::map<std::string, io::YamlMap> sections_;
  Status status_;
};

class Writer {
 public:
  explicit Writer(YAML::Emitter* out) : out_(out) {}
  void Section(const std::string& name) {
    if (open_) *out_ << YAML::EndMap;
    open_ = !name.empty();
    if (open_) *out_ << YAML::Key << name << YAML::Value << YAML::BeginMap;
  }
  template <typename T>
  void operator()(const char* key, const T& field) {
    *out_ << YAML::Key << key << YAML::Value;
    if constexpr (std::is_enum_v<T>) {
      *out_ << EnumToString(field);
    } else if constexpr (std::is_same_v<T, std::array<double, 3>>) {
      *out_ << YAML::Flow << YAML::BeginSeq;
      for (double x : field) *out_ << FormatDouble(x);
      *out_ << YAML::EndSeq;
    } else if constexpr (std::is_same_v<T, std::array<int, 3>>) {
      *out_ << YAML::Flow << YAML::BeginSeq;
      for (int x : field) *out_ << x;
      *out_ << YAML::EndSeq;
    } else if constexpr (std::is_same_v<T, double>) {
      *out_ << FormatDouble(field);
    } else if constexpr (std::is_same_v<T, std::string>) {
      *out_ << YAML::DoubleQuoted << field;
    } else {
      *out_ << field;  // int, bool
    }
  }

 private:
  YAML::Emitter* out_;
  bool open_ = false;
};

// Flattens a config into (qualified key, value) for comparisons.
using FieldValue = std::variant<std::string, double, int, bool, std::array<double, 3>,
                                std::array<int, 3>>;
class Collector {
 public:
  void Section(const std::string& name) { section_ = name; }
  template <typename T>
  void operator()(const char* key, const T& field) {
    if constexpr (std::is_enum_v<T>) {
      fields_.emplace_back(section_ + "." + key, static_cast<int>(field));
    } else {
      fields_.emplace_back(section_ + "." + key, field);
    }
  }
  const std::vector<std::pair<std::string, FieldValue>>& fields() const {
    return fields_;
  }

 private:
  std::string section_;
  std::vector<std::pair<std::string, FieldValue>> fields_;
};

// ---- validation rules, once (Validate and ReadRunConfig share them) -------

using Reporter = std::function<Status(const std::string& section, const std::string& key,
                                      const std::string& what)>;

class Checker {
 public:
  explicit Checker(Reporter report) : report_(std::move(report)) {}
  void Require(bool ok, const char* section, const char* key, const std::string& what) {
    if (status_.ok() && !ok) status_ = report_(section, key, what);
  }
  void Positive(double v, const char* section, const char* key) {
    Require(v > 0.0 && std::isfinite(v), section, key,
            "must be > 0, got " + FormatDouble(v));
  }
  void NonNegative(double v, const char* section, const char* key) {
    Require(v >= 0.0 && std::isfinite(v), section, key,
            "must be >= 0, got " + FormatDouble(v));
  }
  void Finite(const std::array<double, 3>& v, const char* section, const char* key) {
    for (double x : v) Require(std::isfinite(x), section, key, "values must be finite");
  }
  void Positive(const std::array<double, 3>& v, const char* section, const char* key) {
    for (double x : v) Positive(x, section, key);
  }
  void AtLeast(int v, int min, const char* section, const char* key) {
    Require(v >= min, section, key,
            "must be >= " + std::to_string(min) + ", got " + std::to_string(v));
  }
  void ScaleBounds(double min, double max, const char* section, const char* min_key,
                   const char* max_key) {
    Require(min > 0.0 && min <= 1.0, section, min_key,
            "must be in (0, 1], got " + FormatDouble(min));
    Require(max >= 1.0 && std::isfinite(max), section, max_key,
            "must be >= 1 and finite, got " + FormatDouble(max));
  }
  const Status& status() const { return status_; }

 private:
  Reporter report_;
  Status status_;
};

// The value rules of the imu section (ValidateImuSettings).
void CheckImuValues(const RunConfig::Imu& imu, Checker& k) {
  k.NonNegative(imu.rate_hz, "imu", "rate_hz");
  k.Require(imu.gps_week >= -1 && imu.gps_week <= 9999, "imu", "gps_week",
            "must be -1 (absolute GPS seconds) or a GPS week 0..9999, got " +
                std::to_string(imu.gps_week));
  for (const auto& [key, cols] : {std::pair{"columns_gyro", &imu.columns_gyro},
                                  std::pair{"columns_acc", &imu.columns_acc}}) {
    for (int col : *cols) {
      k.Require(col >= 0 && col <= kMaxColumn, "imu", key,
                "column indices must be in 0.." + std::to_string(kMaxColumn) + ", got " +
                    std::to_string(col));
    }
  }
  k.AtLeast(imu.columns_header_lines, 0, "imu", "columns_header_lines");
  k.Require(imu.columns_time >= -1 && imu.columns_time <= kMaxColumn, "imu",
            "columns_time",
            "must be -1 (no time column) or a column index 0.." +
                std::to_string(kMaxColumn) + ", got " + std::to_string(imu.columns_time));
  k.Positive(imu.columns_time_unit_s, "imu", "columns_time_unit_s");
  if (!imu.axes.empty()) {
    Eigen::Matrix3d C_bs;
    const Status axes = io::ParseImuAxes(imu.axes, &C_bs);
    k.Require(axes.ok(), "imu", "axes", axes.message());
  }
}

Status CheckRules(const RunConfig& c, Reporter report) {
  Checker k(std::move(report));
  CheckImuValues(c.imu, k);
  k.Positive(c.gnss.position_std_m, "gnss", "position_std_m");
  k.Positive(c.gnss.uere_m, "gnss", "uere_m");
  k.Positive(c.gnss.vertical_std_ratio, "gnss", "vertical_std_ratio");
  k.Positive(c.gnss.velocity_std_mps, "gnss", "velocity_std_mps");
  k.Positive(c.gnss.error_gm_sigma_enu_m, "gnss", "error_gm_sigma_enu_m");
  k.Positive(c.gnss.error_gm_correlation_time_s, "gnss", "error_gm_correlation_time_s");
  k.Positive(c.gnss.error_white_sigma_enu_m, "gnss", "error_white_sigma_enu_m");
  k.Finite(c.sensor.lever_arm_m, "sensor", "lever_arm_m");
  k.Finite(c.sensor.mounting_rpy_deg, "sensor", "mounting_rpy_deg");
  k.Require(std::isfinite(c.sensor.imu_time_offset_s), "sensor", "imu_time_offset_s",
            "must be finite");
  k.Positive(c.sensor.p0_pos_sigma_enu_m, "sensor", "p0_pos_sigma_enu_m");
  k.Positive(c.sensor.p0_vel_sigma_enu_mps, "sensor", "p0_vel_sigma_enu_mps");
  k.Positive(c.sensor.p0_roll_pitch_sigma_deg, "sensor", "p0_roll_pitch_sigma_deg");
  k.Positive(c.sensor.p0_heading_sigma_deg, "sensor", "p0_heading_sigma_deg");
  k.Positive(c.sensor.p0_gyro_bias_sigma_dps, "sensor", "p0_gyro_bias_sigma_dps");
  k.Positive(c.sensor.p0_accel_bias_sigma_mg, "sensor", "p0_accel_bias_sigma_mg");
  k.Positive(c.noise.process_noise_scale, "noise", "process_noise_scale");
  k.Require(c.filter.gating_probability > 0.0 && c.filter.gating_probability <= 1.0,
            "filter", "gating_probability",
            "must be in (0, 1], got " + FormatDouble(c.filter.gating_probability));
  k.NonNegative(c.filter.covariance_interval_s, "filter", "covariance_interval_s");
  k.Positive(c.filter.divergence_nis_threshold, "filter", "divergence_nis_threshold");
  k.AtLeast(c.filter.divergence_count, 1, "filter", "divergence_count");
  k.AtLeast(c.filter.divergence_count_after_gap, 1, "filter", "divergence_count_after_gap");
  k.Positive(c.filter.divergence_gap_s, "filter", "divergence_gap_s");
  k.NonNegative(c.filter.divergence_inflation_max, "filter", "divergence_inflation_max");
  k.AtLeast(c.fis.window_epochs, 2, "fis", "window_epochs");
  k.Require(!c.fis.rule_file.empty(), "fis", "rule_file", "must not be empty");
  k.ScaleBounds(c.fis.mu_min, c.fis.mu_max, "fis", "mu_min", "mu_max");
  k.ScaleBounds(c.fis.eta_min, c.fis.eta_max, "fis", "eta_min", "eta_max");
  k.Positive(c.init.static_duration_s, "init", "static_duration_s");
  k.Positive(c.init.min_speed_mps, "init", "min_speed_mps");
  k.Require(c.init.mode != InitMode::kReference || !c.init.reference_file.empty(), "init",
            "reference_file", "required by init mode 'reference' (--reference)");
  k.NonNegative(c.smoother.t_pre_s, "smoother", "t_pre_s");
  k.NonNegative(c.smoother.t_post_s, "smoother", "t_post_s");
  k.Positive(c.smoother.node_spacing_s, "smoother", "node_spacing_s");
  k.AtLeast(c.smoother.max_iterations, 1, "smoother", "max_iterations");
  k.Positive(c.smoother.max_solver_time_s, "smoother", "max_solver_time_s");
  k.AtLeast(c.smoother.num_threads, 1, "smoother", "num_threads");
  k.Positive(c.smoother.loss_scale, "smoother", "loss_scale");
  k.Positive(c.smoother.min_outage_s, "smoother", "min_outage_s");
  k.AtLeast(c.smoother.max_relinearizations, 1, "smoother", "max_relinearizations");
  k.NonNegative(c.smoother.relinearize_scale, "smoother", "relinearize_scale");
  k.Positive(c.smoother.log_beta_prior_sd, "smoother", "log_beta_prior_sd");
  k.Positive(c.smoother.log_sigma_prior_sd, "smoother", "log_sigma_prior_sd");
  k.NonNegative(c.smoother.ar_weight, "smoother", "ar_weight");
  {
    k.Require(!c.constraints.enabled.empty(), "constraints", "enabled",
              "empty (give auto, none or nhc,zupt,zaru,odo)");
    ConstraintNames names;
    const Status s = ParseConstraintNames(EffectiveConstraintList(c.constraints), &names);
    k.Require(s.ok(), "constraints", "enabled", s.message());
    k.Require(!names.odo || !c.constraints.odometer_file.empty(), "constraints",
              "odometer_file", "required by the odo constraint (--odometer)");
  }
  k.Positive(c.constraints.mounting_sigma0_deg, "constraints", "mounting_sigma0_deg");
  k.Positive(c.constraints.odo_std_mps, "constraints", "odo_std_mps");
  k.Finite(c.constraints.odo_lever_arm_m, "constraints", "odo_lever_arm_m");
  k.NonNegative(c.constraints.odo_distance_per_tick_m, "constraints", "odo_distance_per_tick_m");
  k.Positive(c.constraints.odo_scale_sigma0, "constraints", "odo_scale_sigma0");
  k.Positive(c.constraints.nhc_interval_s, "constraints", "nhc_interval_s");
  k.Positive(c.constraints.nhc_std_mps, "constraints", "nhc_std_mps");
  k.NonNegative(c.constraints.nhc_aided_interval_s, "constraints", "nhc_aided_interval_s");
  k.NonNegative(c.constraints.nhc_aided_std_mps, "constraints", "nhc_aided_std_mps");
  k.NonNegative(c.constraints.nhc_smoother_std_mps, "constraints", "nhc_smoother_std_mps");
  k.Finite(c.constraints.nhc_lever_arm_m, "constraints", "nhc_lever_arm_m");
  k.Positive(c.constraints.zupt_window_s, "constraints", "zupt_window_s");
  k.Positive(c.constraints.zupt_threshold_scale, "constraints", "zupt_threshold_scale");
  k.Positive(c.constraints.zupt_std_mps, "constraints", "zupt_std_mps");
  k.Positive(c.constraints.zupt_max_speed_mps, "constraints", "zupt_max_speed_mps");
  k.Positive(c.constraints.zaru_std_scale, "constraints", "zaru_std_scale");
  k.Positive(c.constraints.auto_mounting_s, "constraints", "auto_mounting_s");
  k.NonNegative(c.output.rate_hz, "output", "rate_hz");
  return k.status();
}

Status FieldError(const std::string& field, const std::string& what) {
  return Status::Error("field '" + field + "': " + what);
}

Status CheckReadable(const std::string& path, const std::string& field) {
  if (std::ifstream(path).good()) return Status::Ok();
  return FieldError(field, "cannot open '" + path + "'");
}

}  // namespace

const char* ToString(ImuFormat v) { return EnumToString(v); }
const char* ToString(ImuGyroUnit v) { return EnumToString(v); }
const char* ToString(ImuAccUnit v) { return EnumToString(v); }
const char* ToString(ColumnDelimiter v) { return EnumToString(v); }
const char* ToString(ImuTimeTag v) { return EnumToString(v); }
const char* ToString(GnssStdSource v) { return EnumToString(v); }
const char* ToString(GnssErrorStatesMode v) { return EnumToString(v); }
const char* ToString(Solution v) { return EnumToString(v); }
const char* ToString(InitMode v) { return EnumToString(v); }
const char* ToString(LinearSolver v) { return EnumToString(v); }
const char* ToString(RobustLoss v) { return EnumToString(v); }
const char* ToString(Backend v) { return EnumToString(v); }

Status RunConfig::Validate() const {
  return CheckRules(*this, [](const std::string& section, const std::string& key,
                              const std::string& what) {
    return FieldError(section + "." + key, what);
  });
}

std::string EffectiveConstraintList(const RunConfig::Constraints& c) {
  if (c.enabled != "auto") return c.enabled;
  return c.odometer_file.empty() ? "nhc,zupt,zaru" : "nhc,zupt,zaru,odo";
}

Status ParseConstraintNames(const std::string& list, ConstraintNames* names) {
  *names = ConstraintNames();
  if (list == "none" || list.empty()) return Status::Ok();
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "nhc") {
      names->nhc = true;
    } else if (item == "zupt") {
      names->zupt = true;
    } else if (item == "zaru") {
      names->zaru = true;
    } else if (item == "odo") {
      names->odo = true;
    } else {
      return Status::Error("unknown constraint '" + item +
                           "' (nhc, zupt, zaru, odo, comma separated, or none)");
    }
  }
  return Status::Ok();
}

bool operator==(const RunConfig& a, const RunConfig& b) {
  Collector ca, cb;
  VisitSchema(a, ca);
  VisitSchema(b, cb);
  return ca.fields() == cb.fields();
}

StatusOr<RunConfig> ReadRunConfig(const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap root, io::LoadYamlMap(path));
  RunConfig config;
  Reader reader(&root);
  VisitSchema(config, reader);
  BRIDGENAV_RETURN_IF_ERROR(reader.status());
  BRIDGENAV_RETURN_IF_ERROR(root.CheckNoUnknownKeys());
  BRIDGENAV_RETURN_IF_ERROR(CheckRules(
      config,
      [&reader](const std::string& section, const std::string& key,
                const std::string& what) { return reader.Error(section, key, what); }));
  return config;
}

std::string RunConfigToYaml(const RunConfig& config) {
  YAML::Emitter out;
  out << YAML::Comment("bridgenav run configuration (docs/configuration.md)");
  out << YAML::BeginMap;
  Writer writer(&out);
  VisitSchema(config, writer);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

const std::vector<const char*>& ImuInputFlagNames() {
  static const std::vector<const char*> kNames = {"format",
                                                  "rate",
                                                  "gps_week",
                                                  "tag",
                                                  "columns_gyro",
                                                  "columns_acc",
                                                  "columns_gyro_unit",
                                                  "columns_acc_unit",
                                                  "columns_header_lines",
                                                  "columns_time",
                                                  "columns_time_unit_s",
                                                  "columns_delimiter",
                                                  "imu_time_tag",
                                                  "imu_axes"};
  return kNames;
}

const std::vector<const char*>& FlatSettingNames() {
  static const std::vector<const char*> kNames = [] {
    std::vector<const char*> names = {"imu",         "imu_format",     "gnss",
                                      "noise_model", "solution",       "init",
                                      "reference",   "lever_arm_m",    "mounting_rpy_deg",
                                      "out",         "output_rate_hz", "debug_out",
                                      "outages",     "backend",        "constraints",
                                      "odometer"};
    names.insert(names.end(), ImuInputFlagNames().begin(), ImuInputFlagNames().end());
    return names;
  }();
  return kNames;
}

Status ApplyFlatSettings(const std::map<std::string, std::string>& flat,
                         RunConfig* config) {
  RunConfig& c = *config;
  const std::map<std::string, std::string*> strings = {
      {"imu", &c.imu.file},
      {"gnss", &c.gnss.file},
      {"noise_model", &c.noise.model_file},
      {"reference", &c.init.reference_file},
      {"out", &c.output.file},
      {"debug_out", &c.output.debug_out},
      {"outages", &c.gnss.outages_file},
      {"tag", &c.imu.tag_file},
      {"imu_axes", &c.imu.axes},
      {"constraints", &c.constraints.enabled},
      {"odometer", &c.constraints.odometer_file}};
  const std::map<std::string, int*> ints = {
      {"gps_week", &c.imu.gps_week},
      {"columns_header_lines", &c.imu.columns_header_lines},
      {"columns_time", &c.imu.columns_time}};
  const std::map<std::string, double*> doubles = {
      {"output_rate_hz", &c.output.rate_hz},
      {"rate", &c.imu.rate_hz},
      {"columns_time_unit_s", &c.imu.columns_time_unit_s}};
  const auto format = flat.find("format");
  const auto imu_format = flat.find("imu_format");
  if (format != flat.end() && imu_format != flat.end() &&
      format->second != imu_format->second) {
    return FieldError("imu_format", "'" + imu_format->second +
                                        "' disagrees with --format '" + format->second +
                                        "' (give one of them)");
  }
  for (const auto& [name, value] : flat) {
    std::optional<std::string> error;
    if (const auto it = strings.find(name); it != strings.end()) {
      *it->second = value;
    } else if (const auto i = ints.find(name); i != ints.end()) {
      const auto v = ParseInt(value);
      if (!v) {
        error = "expected an integer, got '" + value + "'";
      } else {
        *i->second = *v;
      }
    } else if (const auto d = doubles.find(name); d != doubles.end()) {
      const auto v = ParseDouble(value);
      if (!v) {
        error = "expected a number, got '" + value + "'";
      } else {
        *d->second = *v;
      }
    } else if (name == "imu_format" || name == "format") {
      error = ParseEnum(value, &c.imu.format);
    } else if (name == "columns_gyro_unit") {
      error = ParseEnum(value, &c.imu.columns_gyro_unit);
    } else if (name == "columns_acc_unit") {
      error = ParseEnum(value, &c.imu.columns_acc_unit);
    } else if (name == "columns_delimiter") {
      error = ParseEnum(value, &c.imu.columns_delimiter);
    } else if (name == "imu_time_tag") {
      error = ParseEnum(value, &c.imu.time_tag);
    } else if (name == "columns_gyro" || name == "columns_acc") {
      const auto triple = ParseColumnTriple(value);
      if (!triple) {
        error = "expected three comma-separated column indices 0.." +
                std::to_string(kMaxColumn) + ", got '" + value + "'";
      } else {
        (name == "columns_gyro" ? c.imu.columns_gyro : c.imu.columns_acc) = *triple;
      }
    } else if (name == "solution") {
      error = ParseEnum(value, &c.filter.solution);
    } else if (name == "init") {
      error = ParseEnum(value, &c.init.mode);
    } else if (name == "backend") {
      error = ParseEnum(value, &c.smoother.backend);
    } else if (name == "lever_arm_m" || name == "mounting_rpy_deg") {
      const auto triple = ParseTriple(value);
      if (!triple) {
        error = "expected three comma-separated numbers, got '" + value + "'";
      } else {
        (name == "lever_arm_m" ? c.sensor.lever_arm_m : c.sensor.mounting_rpy_deg) =
            *triple;
      }
    } else {
      error = "unknown setting";
    }
    if (error) return FieldError(name, *error);
  }
  return Status::Ok();
}

std::string ImuFieldName(const std::string& key, ImuFieldNames names) {
  if (names == ImuFieldNames::kSchema) return "imu." + key;
  static const std::map<std::string, std::string> kFlags = {{"file", "imu"},
                                                            {"rate_hz", "rate"},
                                                            {"tag_file", "tag"},
                                                            {"time_tag", "imu_time_tag"},
                                                            {"axes", "imu_axes"}};
  const auto it = kFlags.find(key);
  return it == kFlags.end() ? key : it->second;
}

Status ValidateImuSettings(const RunConfig::Imu& imu, ImuFieldNames names) {
  Checker k([names](const std::string&, const std::string& key, const std::string& what) {
    return FieldError(ImuFieldName(key, names), what);
  });
  CheckImuValues(imu, k);
  return k.status();
}

Status CheckImuInput(const RunConfig::Imu& imu, ImuFieldNames names) {
  auto error = [names](const std::string& key, const std::string& what) {
    return FieldError(ImuFieldName(key, names), what);
  };
  const std::string format = ToString(imu.format);
  const bool columns =
      imu.format == ImuFormat::kColumns || imu.format == ImuFormat::kAdis16405;
  // The preset has no time column; columns_* apply to format columns only.
  const bool has_time = imu.format == ImuFormat::kColumns && imu.columns_time >= 0;
  if (imu.file.empty()) return error("file", "required (the IMU record)");
  if (imu.format == ImuFormat::kKfGins && imu.gps_week < 0) {
    return error("gps_week",
                 "required (>= 0) by imu format 'kfgins' (its time is seconds "
                 "of week)");
  }
  if (columns && !has_time && !(imu.rate_hz > 0.0)) {
    return error("rate_hz", "required (> 0) by imu format '" + format +
                                "' when the file has no time column (" +
                                ImuFieldName("columns_time", names) + " -1)");
  }
  if (columns && !has_time && imu.gps_week >= 0) {
    return error("gps_week", "seconds of week need a time column (" +
                                 ImuFieldName("columns_time", names) + ")");
  }
  if (!columns && imu.format != ImuFormat::kKfGins && imu.gps_week >= 0) {
    return error("gps_week", "applies to imu formats kfgins and columns only (format '" +
                                 format + "' has absolute GPS time)");
  }
  if (!columns && !imu.axes.empty()) {
    return error("axes", "applies to imu formats columns and adis16405 only (format '" +
                             format + "' has its own fixed axes)");
  }
  if (!columns && imu.time_tag != ImuTimeTag::kEnd) {
    return error("time_tag",
                 "applies to imu formats columns and adis16405 only (format '" + format +
                     "' tags the end of the interval)");
  }
  if (imu.format != ImuFormat::kDrive0708 && !imu.tag_file.empty()) {
    return error("tag_file", "applies to imu format drive0708 only");
  }
  return Status::Ok();
}

std::string ImuTagFile(const RunConfig::Imu& imu) {
  return imu.tag_file.empty() ? imu.file + ".tag" : imu.tag_file;
}

Status CheckRunInputs(const RunConfig& c) {
  const std::tuple<const std::string*, const char*, const char*> required[] = {
      {&c.imu.file, "imu.file", "--imu"},
      {&c.gnss.file, "gnss.file", "--gnss"},
      {&c.noise.model_file, "noise.model_file", "--noise_model"},
      {&c.output.file, "output.file", "--out"}};
  for (const auto& [value, field, flag] : required) {
    if (value->empty()) return FieldError(field, std::string("required (") + flag + ")");
  }
  BRIDGENAV_RETURN_IF_ERROR(CheckImuInput(c.imu, ImuFieldNames::kSchema));
  BRIDGENAV_RETURN_IF_ERROR(CheckReadable(c.imu.file, "imu.file"));
  if (c.imu.format == ImuFormat::kDrive0708) {
    BRIDGENAV_RETURN_IF_ERROR(CheckReadable(ImuTagFile(c.imu), "imu.tag_file"));
  }
  BRIDGENAV_RETURN_IF_ERROR(CheckReadable(c.gnss.file, "gnss.file"));
  if (!c.gnss.outages_file.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(CheckReadable(c.gnss.outages_file, "gnss.outages_file"));
  }
  BRIDGENAV_RETURN_IF_ERROR(CheckReadable(c.noise.model_file, "noise.model_file"));
  if (!c.constraints.odometer_file.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(
        CheckReadable(c.constraints.odometer_file, "constraints.odometer_file"));
  }
  if (!c.init.reference_file.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(
        CheckReadable(c.init.reference_file, "init.reference_file"));
  }
  return Status::Ok();
}

SensorSetup MakeSensorSetup(const RunConfig::Sensor& s) {
  auto vec = [](const std::array<double, 3>& a, double (*to_si)(double)) {
    return Eigen::Vector3d(to_si(a[0]), to_si(a[1]), to_si(a[2]));
  };
  auto same = [](double v) { return v; };
  SensorSetup out;
  out.l_ba_b = vec(s.lever_arm_m, same);
  out.C_bs =
      MountingFromRpy(DegToRad(s.mounting_rpy_deg[0]), DegToRad(s.mounting_rpy_deg[1]),
                      DegToRad(s.mounting_rpy_deg[2]));
  out.imu_time_offset_s = s.imu_time_offset_s;
  out.p0_pos_sigma = vec(s.p0_pos_sigma_enu_m, same);
  out.p0_vel_sigma = vec(s.p0_vel_sigma_enu_mps, same);
  out.p0_roll_pitch_sigma = DegToRad(s.p0_roll_pitch_sigma_deg);
  out.p0_heading_sigma = DegToRad(s.p0_heading_sigma_deg);
  out.p0_gyro_bias_sigma = vec(s.p0_gyro_bias_sigma_dps, DegToRad);
  out.p0_accel_bias_sigma = vec(s.p0_accel_bias_sigma_mg, MilliGToMps2);
  return out;
}

}  // namespace bridgenav
