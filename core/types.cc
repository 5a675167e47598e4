#include "core/types.h"

namespace bridgenav {
namespace {

struct SourceName {
  SolutionSource source;
  const char* name;
};
constexpr SourceName kSourceNames[] = {
    {SolutionSource::kUnknown, ""},
    {SolutionSource::kReference, "reference"},
    {SolutionSource::kGnss, "gnss"},
    {SolutionSource::kFreeInertial, "free-inertial"},
    {SolutionSource::kFilter, "filter"},
    {SolutionSource::kSmoother, "smoother"},
    {SolutionSource::kFilterReset, "filter-reset"},
    {SolutionSource::kFilterFallback, "filter-fallback"},
};

}  // namespace

const char* SolutionSourceName(SolutionSource source) {
  for (const SourceName& s : kSourceNames) {
    if (s.source == source) return s.name;
  }
  return "";
}

bool ParseSolutionSource(const std::string& name, SolutionSource* source) {
  for (const SourceName& s : kSourceNames) {
    if (name == s.name) {
      *source = s.source;
      return true;
    }
  }
  return false;
}

}  // namespace bridgenav
