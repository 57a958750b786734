#include "io/json_config.hpp"

#include <fstream>

namespace phigamma {

JsonConfig::JsonConfig(const std::string& path, std::string what, const std::set<std::string>& known)
    : m_path(path), m_what(std::move(what)) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + m_what + " '" + path + "'");
  try {
    m_json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(m_what + " '" + path + "' is not valid JSON: " + e.what());
  }
  if (!m_json.is_object()) fail("must be a JSON object");
  for (const auto& [k, v] : m_json.items()) {
    if (!known.count(k)) fail("unknown key '" + k + "'");
  }
}

void JsonConfig::fail(const std::string& message) const {
  throw std::runtime_error(m_what + " '" + m_path + "': " + message);
}

}  // namespace phigamma
