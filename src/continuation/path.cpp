// Path kinds.
#include "continuation/path.hpp"

#include <stdexcept>

namespace phigamma {

std::string to_string(PathKind k) {
  switch (k) {
    case PathKind::pressure: return "pressure";
    case PathKind::gamma: return "gamma";
    case PathKind::phi: return "phi";
  }
  return "?";
}

PathKind path_kind_from_string(const std::string& s) {
  if (s == "pressure") return PathKind::pressure;
  if (s == "gamma") return PathKind::gamma;
  if (s == "phi") return PathKind::phi;
  throw std::invalid_argument("unknown path kind '" + s + "' (expected pressure, gamma or phi)");
}

double path_parameter(const Packing& p, PathKind kind) {
  return kind == PathKind::gamma ? packing_fraction(p) : p.box.gamma;
}

}  // namespace phigamma
