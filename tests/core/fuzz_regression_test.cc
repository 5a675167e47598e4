// Every input that made a fuzz target (fuzz/, docs/reliability.md) crash or
// report undefined behaviour, read by the same reader: it must now fail with
// a message naming the file (and, in the sanitizer build, without a report).
// The inputs live in tests/data/fuzz_regressions/ and in the fuzz corpus.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "core/io/readers.h"
#include "core/run_config.h"

namespace bridgenav {
namespace {

using ::testing::HasSubstr;

std::string Input(const std::string& name) {
  return std::string(BRIDGENAV_SOURCE_DIR) + "/tests/data/fuzz_regressions/" + name;
}

// fuzz_nmea: a GGA time of "1.01e19" was cast to int before its range was
// checked (UBSan: float-cast-overflow in Sentence::TimeOfDay).
TEST(FuzzRegressionTest, NmeaTimeOfDayOutOfIntRange) {
  const std::string path = Input("nmea_time_of_day_cast_overflow.nmea");
  const auto epochs = io::ReadNmeaEpochs(path, 1.4e9, nullptr);
  ASSERT_FALSE(epochs.ok());
  EXPECT_THAT(epochs.status().message(), HasSubstr(path + ":"));
  EXPECT_THAT(epochs.status().message(), HasSubstr("utc_time': UTC time must be hhmmss"));
}

// fuzz_run_config: a sequence used as a mapping key made
// YamlMap::CheckNoUnknownKeys throw YAML::TypedBadConversion (std::terminate).
TEST(FuzzRegressionTest, RunConfigWithASequenceAsKey) {
  const std::string path = Input("run_config_sequence_key.yaml");
  const auto config = ReadRunConfig(path);
  ASSERT_FALSE(config.ok());
  EXPECT_THAT(config.status().message(), HasSubstr(path + ":"));
  EXPECT_THAT(config.status().message(), HasSubstr("a key must be a plain name"));
}

// fuzz_rtklib_pos (fuzz invariant, no sanitizer): sdxy 8.5 with sdx 1.1 and
// sdy 1.2 is no covariance; rotated into ENU it gave a standard deviation of
// exactly 0, silently.
TEST(FuzzRegressionTest, RtklibCovarianceThatIsNotPositiveDefinite) {
  const std::string path = Input("rtklib_pos_covariance_not_positive.pos");
  const auto gnss = io::ReadRtklibPos(path);
  ASSERT_FALSE(gnss.ok());
  EXPECT_THAT(
      gnss.status().message(),
      HasSubstr(path + ":2: field 'sdxy_m': the deviations sdx_m, sdy_m, sdz_m and "
                       "covariances sdxy_m, sdyz_m, sdzx_m do not form a covariance"));
}

}  // namespace
}  // namespace bridgenav
