// The three path kinds of the continuation engine and how their parameter maps onto the box.
#pragma once

#include <string>

#include "model/packing.hpp"

namespace phigamma {

/// What is held fixed along a path (MODEL.md section 10):
///  pressure - P = P_t, parameter gamma (unknowns q and the box size): phi_P(gamma);
///  gamma    - fixed strain, parameter phi (quasistatic compression / decompression);
///  phi      - fixed packing fraction, parameter gamma (shear at constant area).
enum class PathKind { pressure, gamma, phi };

std::string to_string(PathKind k);                 ///< "pressure", "gamma", "phi" (FORMATS.md)
PathKind path_kind_from_string(const std::string&);  ///< throws std::invalid_argument

/// The path parameter of a state: gamma for pressure and phi paths, phi for gamma paths.
double path_parameter(const Packing& p, PathKind kind);

}  // namespace phigamma
