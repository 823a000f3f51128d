// Reading typed fields from YAML maps with errors that name where and what: shared by the
// terrain, footstep-plan (and later scenario) parsers. Each function throws Error (an exception
// type constructible from std::string) with a message "<where>: <problem>".
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>

namespace walk::yaml_fields {

inline std::string prefixed(const std::string& where, const std::string& what) {
  return where.empty() ? what : where + ": " + what;
}

// Throws when the map has a key not in `allowed` (catches typos such as 'yw').
template <class Error>
void rejectUnknownKeys(const YAML::Node& map, std::initializer_list<std::string_view> allowed,
                       const std::string& where) {
  if (!map.IsMap()) throw Error(prefixed(where, "expected a map of fields"));
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (std::string_view a : allowed) ok = ok || key == a;
    if (!ok) throw Error(prefixed(where, "unknown field '" + key + "'"));
  }
}

template <class Error>
YAML::Node requireField(const YAML::Node& map, const char* key, const std::string& where) {
  if (!map.IsMap()) throw Error(prefixed(where, "expected a map of fields"));
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) throw Error(prefixed(where, "missing field '" + std::string(key) + "'"));
  return n;
}

// A finite number (NaN and infinities are rejected by name).
template <class Error>
double toNumber(const YAML::Node& n, const std::string& field, const std::string& where) {
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    throw Error(prefixed(where, "field '" + field + "' is not a number"));
  }
  if (std::isnan(v)) throw Error(prefixed(where, "field '" + field + "' is NaN"));
  if (!std::isfinite(v)) throw Error(prefixed(where, "field '" + field + "' is infinite"));
  return v;
}

template <class Error>
double requireNumber(const YAML::Node& map, const char* key, const std::string& where) {
  return toNumber<Error>(requireField<Error>(map, key, where), key, where);
}

template <class Error>
double optionalNumber(const YAML::Node& map, const char* key, double fallback,
                      const std::string& where) {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) return fallback;
  return toNumber<Error>(n, key, where);
}

template <class Error>
std::string requireString(const YAML::Node& map, const char* key, const std::string& where) {
  const YAML::Node n = requireField<Error>(map, key, where);
  if (!n.IsScalar()) throw Error(prefixed(where, "field '" + std::string(key) + "' is not a string"));
  return n.as<std::string>();
}

// A list of exactly `count` finite numbers, e.g. center: [x, y, z].
template <class Error, class Vector>
Vector requireVector(const YAML::Node& map, const char* key, const std::string& where) {
  const YAML::Node n = requireField<Error>(map, key, where);
  Vector v;
  const auto count = static_cast<std::size_t>(v.size());
  if (!n.IsSequence() || n.size() != count) {
    throw Error(prefixed(where, "field '" + std::string(key) + "' must be a list of " +
                                    std::to_string(count) + " numbers"));
  }
  for (std::size_t i = 0; i < count; ++i) {
    v(static_cast<Eigen::Index>(i)) =
        toNumber<Error>(n[i], std::string(key) + "[" + std::to_string(i) + "]", where);
  }
  return v;
}

}  // namespace walk::yaml_fields
