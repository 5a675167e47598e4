#include "core/io/yaml_util.h"

#include <cmath>
#include <type_traits>

namespace bridgenav::io {

StatusOr<YAML::Node> LoadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return Status::Error(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    return DataError(path, e.mark.line + 1, "", e.msg);
  }
}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string context)
    : node_(std::move(node)), file_(std::move(file)), context_(std::move(context)) {}

bool YamlMap::Has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

std::string YamlMap::Qualified(const std::string& key) const {
  return context_.empty() ? key : context_ + "." + key;
}

int YamlMap::LineOf(const std::string& key) const {
  if (Has(key)) return node_[key].Mark().line + 1;
  return node_.Mark().line + 1;
}

Status YamlMap::Error(const std::string& key, const std::string& what) const {
  return DataError(file_, LineOf(key), Qualified(key), what);
}

template <typename T>
Status YamlMap::Get(const std::string& key, T* out) {
  consumed_.insert(key);
  if (!Has(key)) return Error(key, "missing required key");
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) return Error(key, "expected a scalar value");
  try {
    T v = n.as<T>();
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) return Error(key, "value is not finite");
    }
    *out = v;
  } catch (const YAML::Exception&) {
    return Error(key, "cannot convert '" + n.Scalar() + "' to the expected type");
  }
  return Status::Ok();
}

template <typename T>
Status YamlMap::GetOptional(const std::string& key, T* out) {
  consumed_.insert(key);
  if (!Has(key)) return Status::Ok();
  return Get(key, out);
}

template <typename T>
Status YamlMap::GetVector(const std::string& key, std::vector<T>* out, size_t length) {
  consumed_.insert(key);
  if (!Has(key)) return Error(key, "missing required key");
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) return Error(key, "expected a sequence");
  if (length != 0 && n.size() != length) {
    return Error(key, "expected " + std::to_string(length) + " values, got " +
                          std::to_string(n.size()));
  }
  out->clear();
  for (const auto& item : n) {
    try {
      T v = item.as<T>();
      if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(v)) return Error(key, "value is not finite");
      }
      out->push_back(v);
    } catch (const YAML::Exception&) {
      return Error(key, "cannot convert '" + item.Scalar() + "'");
    }
  }
  return Status::Ok();
}

StatusOr<YamlMap> YamlMap::Child(const std::string& key) {
  consumed_.insert(key);
  if (!Has(key)) return Error(key, "missing required section");
  if (!node_[key].IsMap()) return Error(key, "expected a mapping");
  return YamlMap(node_[key], file_, Qualified(key));
}

Status YamlMap::CheckNoUnknownKeys() const {
  if (!node_.IsMap()) return Status::Ok();
  for (const auto& kv : node_) {
    // A sequence or mapping used as a key ("[a]: 1") is no key of ours (and
    // as<std::string>() would throw: found by fuzz_run_config).
    if (!kv.first.IsScalar()) {
      return DataError(file_, kv.first.Mark().line + 1, context_,
                       "a key must be a plain name");
    }
    const std::string key = kv.first.Scalar();
    if (!consumed_.count(key)) {
      return DataError(file_, kv.first.Mark().line + 1, Qualified(key), "unknown key");
    }
  }
  return Status::Ok();
}

StatusOr<YamlMap> LoadYamlMap(const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(const YAML::Node root, LoadYamlFile(path));
  if (!root.IsMap()) return DataError(path, 1, "", "expected a mapping at the top level");
  return YamlMap(root, path);
}

#define BRIDGENAV_YAML_INSTANTIATE(T)                                  \
  template Status YamlMap::Get<T>(const std::string&, T*);             \
  template Status YamlMap::GetOptional<T>(const std::string&, T*);     \
  template Status YamlMap::GetVector<T>(const std::string&, std::vector<T>*, size_t);
BRIDGENAV_YAML_INSTANTIATE(double)
BRIDGENAV_YAML_INSTANTIATE(int)
BRIDGENAV_YAML_INSTANTIATE(bool)
BRIDGENAV_YAML_INSTANTIATE(std::string)
#undef BRIDGENAV_YAML_INSTANTIATE

StatusOr<std::vector<FlatYamlSetting>> ReadFlatYamlSettings(const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(const YamlMap loaded, LoadYamlMap(path));
  std::vector<FlatYamlSetting> out;
  for (const auto& kv : loaded.node()) {
    const int line = kv.first.Mark().line + 1;
    if (!kv.first.IsScalar())
      return DataError(path, line, "", "a key must be a plain name");
    FlatYamlSetting s;
    s.key = kv.first.Scalar();
    s.line = line;
    if (kv.second.IsScalar()) {
      s.value = kv.second.Scalar();
    } else if (kv.second.IsSequence()) {
      for (const auto& item : kv.second) {
        if (!item.IsScalar()) return DataError(path, line, s.key, "nested value");
        s.value += (s.value.empty() ? "" : ",") + item.Scalar();
      }
    } else {
      return DataError(path, line, s.key, "expected a scalar or a sequence");
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace bridgenav::io
