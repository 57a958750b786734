// Run recipes in JSON (maps/*.json, ensemble configs): parse, refuse unknown keys, typed lookups.
#pragma once

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>

namespace phigamma {

/// A parsed JSON recipe. `what` names it in messages ("map config", "ensemble config").
class JsonConfig {
 public:
  /// Throws std::runtime_error if the file is missing, not JSON, not an object, or has a key
  /// outside `known`.
  JsonConfig(const std::string& path, std::string what, const std::set<std::string>& known);

  /// The value of `key`, or `fallback` if it is absent or null; throws if it has the wrong type.
  /// An integer key takes only an integer in its type's range (nlohmann would truncate 6.5 to 6).
  template <class T>
  T get(const char* key, T fallback) const {
    if (!m_json.contains(key) || m_json[key].is_null()) return fallback;
    const nlohmann::json& v = m_json[key];
    if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
      if (!v.is_number_integer()) fail(std::string("'") + key + "' must be an integer");
      const bool in_range = v.is_number_unsigned() ? std::in_range<T>(v.get<std::uint64_t>())
                                                   : std::in_range<T>(v.get<std::int64_t>());
      if (!in_range) fail(std::string("'") + key + "' is out of range");
    }
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception&) {
      fail(std::string("'") + key + "' has the wrong type");
    }
  }

  /// Throws std::runtime_error "<what> '<path>': <message>".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  nlohmann::json m_json;
  std::string m_path, m_what;
};

}  // namespace phigamma
