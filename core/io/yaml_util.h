// Strict YAML access for configs and profile files: every key is known, every
// error names the file, line and key. yaml-cpp does the parsing.
#ifndef BRIDGENAV_CORE_IO_YAML_UTIL_H_
#define BRIDGENAV_CORE_IO_YAML_UTIL_H_

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/status.h"

namespace bridgenav::io {

// Loads a YAML file; errors carry file and line.
StatusOr<YAML::Node> LoadYamlFile(const std::string& path);

// A view of one mapping node that remembers the file for error messages and
// which keys were consumed, so unknown keys can be reported.
class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string file, std::string context = "");

  bool Has(const std::string& key) const;
  // Reads a required scalar (double, int, bool, std::string).
  template <typename T>
  Status Get(const std::string& key, T* out);
  // Reads an optional scalar; leaves *out untouched when absent.
  template <typename T>
  Status GetOptional(const std::string& key, T* out);
  // Reads a sequence of scalars, optionally of a fixed length (0 = any).
  template <typename T>
  Status GetVector(const std::string& key, std::vector<T>* out, size_t length = 0);
  // Sub-mapping (required or optional).
  StatusOr<YamlMap> Child(const std::string& key);
  bool HasChild(const std::string& key) const { return Has(key); }
  // Error if a key was never read: call after reading all known keys.
  Status CheckNoUnknownKeys() const;

  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  int LineOf(const std::string& key) const;
  Status Error(const std::string& key, const std::string& what) const;

 private:
  std::string Qualified(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string context_;
  std::set<std::string> consumed_;
};

// Loads a YAML file whose top level must be a mapping (configs, profiles,
// noise models): the usual entry point for strict reading.
StatusOr<YamlMap> LoadYamlMap(const std::string& path);

// One key of a flat settings file (the subcommands' --config): its value is
// a scalar, or a sequence of scalars joined with commas.
struct FlatYamlSetting {
  std::string key;
  int line = 0;  // 1-based line of the key
  std::string value;
};
// Reads a YAML mapping of scalars and sequences of scalars, in file order.
// Errors name file, line and key (a non-scalar key, a nested value).
StatusOr<std::vector<FlatYamlSetting>> ReadFlatYamlSettings(const std::string& path);

}  // namespace bridgenav::io

#endif  // BRIDGENAV_CORE_IO_YAML_UTIL_H_
