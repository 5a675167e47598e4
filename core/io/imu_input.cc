#include "core/io/imu_input.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace bridgenav::io {
namespace {

Status FieldError(const std::string& key, ImuFieldNames names, const std::string& what) {
  return Status::Error("field '" + ImuFieldName(key, names) + "': " + what);
}

// rate_hz > 0 against the record's median interval (1 %).
Status CheckRate(const RunConfig::Imu& imu, ImuFieldNames names, double nominal_dt) {
  if (!(imu.rate_hz > 0.0) || !(nominal_dt > 0.0)) return Status::Ok();
  const double dt = 1.0 / imu.rate_hz;
  if (std::abs(nominal_dt - dt) <= 0.01 * dt) return Status::Ok();
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "%.6g Hz disagrees with the record's %.4g Hz (median interval of its "
                "time stamps)",
                imu.rate_hz, 1.0 / nominal_dt);
  return DataError(imu.file, 0, ImuFieldName("rate_hz", names), buf);
}

// The median of the time differences of samples, 0 for fewer than two.
double MedianInterval(const std::deque<ImuSample>& samples) {
  std::vector<double> dt;
  for (size_t i = 1; i < samples.size(); ++i)
    dt.push_back(samples[i].t - samples[i - 1].t);
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

// A streamed project CSV with rate_hz > 0: the first 201 samples are held
// back until their median interval has been checked against the rate.
class RateCheckedImuSource final : public ImuSource {
 public:
  RateCheckedImuSource(std::unique_ptr<ImuSource> inner, RunConfig::Imu imu,
                       ImuFieldNames names)
      : inner_(std::move(inner)), imu_(std::move(imu)), names_(names) {}
  StatusOr<bool> Next(ImuSample* sample) override {
    if (!checked_) {
      constexpr size_t kHeadSamples = 201;  // as the stream's own nominal dt
      ImuSample s;
      while (head_.size() < kHeadSamples) {
        BRIDGENAV_ASSIGN_OR_RETURN(const bool more, inner_->Next(&s));
        if (!more) break;
        head_.push_back(s);
      }
      BRIDGENAV_RETURN_IF_ERROR(CheckRate(imu_, names_, MedianInterval(head_)));
      checked_ = true;
    }
    if (!head_.empty()) {
      *sample = head_.front();
      head_.pop_front();
      return true;
    }
    return inner_->Next(sample);
  }

 private:
  std::unique_ptr<ImuSource> inner_;
  RunConfig::Imu imu_;
  ImuFieldNames names_;
  bool checked_ = false;
  std::deque<ImuSample> head_;
};

}  // namespace

StatusOr<ImuColumnsOptions> ImuColumnsOptionsOf(const RunConfig::Imu& imu,
                                                ImuFieldNames names) {
  BRIDGENAV_RETURN_IF_ERROR(ValidateImuSettings(imu, names));
  BRIDGENAV_RETURN_IF_ERROR(CheckImuInput(imu, names));
  ImuColumnsOptions opt;
  if (imu.format == ImuFormat::kAdis16405) {
    BRIDGENAV_ASSIGN_OR_RETURN(opt, ImuColumnsPreset("adis16405"));
  } else if (imu.format == ImuFormat::kColumns) {
    for (int i = 0; i < 3; ++i) {
      opt.gyro_columns[i] = imu.columns_gyro[i];
      opt.acc_columns[i] = imu.columns_acc[i];
    }
    opt.gyro_unit = imu.columns_gyro_unit == ImuGyroUnit::kDegPerS
                        ? ImuColumnsOptions::GyroUnit::kDegPerS
                        : ImuColumnsOptions::GyroUnit::kRadPerS;
    opt.acc_unit = imu.columns_acc_unit == ImuAccUnit::kG
                       ? ImuColumnsOptions::AccUnit::kG
                       : ImuColumnsOptions::AccUnit::kMps2;
    opt.header_lines = imu.columns_header_lines;
    opt.time_column = imu.columns_time;
    opt.time_unit_s = imu.columns_time_unit_s;
    constexpr char kDelimiters[] = {',', ';', '\t', ' '};
    opt.delimiter = kDelimiters[static_cast<int>(imu.columns_delimiter)];
  } else {
    return FieldError("format", names,
                      std::string("format '") + ToString(imu.format) +
                          "' has no column layout (columns | adis16405)");
  }
  const bool has_time = opt.time_column >= 0 || !opt.time_column_name.empty();
  if (!has_time) opt.rate_hz = imu.rate_hz;
  opt.gps_week = imu.gps_week;
  opt.time_tag = imu.time_tag == ImuTimeTag::kStart ? ImuColumnsOptions::TimeTag::kStart
                                                    : ImuColumnsOptions::TimeTag::kEnd;
  if (!imu.axes.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(
        ParseImuAxes(imu.axes, &opt.C_bs)
            .WithContext("field '" + ImuFieldName("axes", names) + "'"));
  }
  const Status valid = opt.Validate();
  if (!valid.ok()) {
    return FieldError(
        "format", names,
        std::string("format ") + ToString(imu.format) + ": " + valid.message());
  }
  return opt;
}

StatusOr<ImuData> ReadImuInput(const RunConfig::Imu& imu, ImuFieldNames names,
                               InputLog* log) {
  BRIDGENAV_RETURN_IF_ERROR(ValidateImuSettings(imu, names));
  BRIDGENAV_RETURN_IF_ERROR(CheckImuInput(imu, names));
  ImuData data;
  switch (imu.format) {
    case ImuFormat::kCsv: {
      BRIDGENAV_ASSIGN_OR_RETURN(data, ReadImuCsv(imu.file, log));
      break;
    }
    case ImuFormat::kKfGins: {
      BRIDGENAV_ASSIGN_OR_RETURN(data, ReadKfGinsImu(imu.file, imu.gps_week, log));
      break;
    }
    case ImuFormat::kDrive0708: {
      BRIDGENAV_ASSIGN_OR_RETURN(data, ReadDrive0708Imu(imu.file, ImuTagFile(imu),
                                                        DefaultDrive0708Options(), log));
      break;
    }
    case ImuFormat::kColumns:
    case ImuFormat::kAdis16405: {
      BRIDGENAV_ASSIGN_OR_RETURN(const ImuColumnsOptions opt,
                                 ImuColumnsOptionsOf(imu, names));
      BRIDGENAV_ASSIGN_OR_RETURN(data, ReadImuColumnsCsv(imu.file, opt, log));
      break;
    }
  }
  BRIDGENAV_RETURN_IF_ERROR(CheckRate(imu, names, data.stats.nominal_dt));
  return data;
}

StatusOr<std::unique_ptr<ImuSource>> OpenImuInput(const RunConfig::Imu& imu,
                                                  ImuFieldNames names, ImuData* held,
                                                  InputLog* log) {
  if (imu.format == ImuFormat::kCsv) {
    BRIDGENAV_RETURN_IF_ERROR(ValidateImuSettings(imu, names));
    BRIDGENAV_RETURN_IF_ERROR(CheckImuInput(imu, names));
    BRIDGENAV_ASSIGN_OR_RETURN(std::unique_ptr<ImuSource> stream,
                               OpenImuCsvStream(imu.file, log));
    if (!(imu.rate_hz > 0.0)) return stream;
    return std::unique_ptr<ImuSource>(
        std::make_unique<RateCheckedImuSource>(std::move(stream), imu, names));
  }
  if (held->samples.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(*held, ReadImuInput(imu, names, log));
  }
  return std::unique_ptr<ImuSource>(std::make_unique<VectorImuSource>(held->samples));
}

}  // namespace bridgenav::io
