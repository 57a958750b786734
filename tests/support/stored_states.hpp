// States stored in regression tests: a packing of bidisperse disks or circulo-lines (the first half
// of the particles with sigma = 1, the second half 1.4, as random_initial_condition makes them)
// given by its box and its degrees of freedom, written as hexadecimal literals so that they are
// exact.
#pragma once

#include <stdexcept>
#include <vector>

#include "model/packing.hpp"

namespace phigamma::test {

/// R > 1: q holds x, y, theta of each particle; R = 1 (disks): x, y.
inline Packing stored_packing(double R, double L, double gamma, const std::vector<double>& q) {
  const std::size_t per = R == 1.0 ? 2 : 3;
  if (q.size() % (2 * per) != 0) throw std::invalid_argument("stored state: q must hold the dofs of an even N");
  Packing p = make_bidisperse(static_cast<int>(q.size() / per), R, L, gamma);
  p.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  return p;
}

inline Packing stored_circulo_lines(double R, double L, double gamma, const std::vector<double>& q) {
  if (R == 1.0) throw std::invalid_argument("stored_circulo_lines: R must exceed 1");
  return stored_packing(R, L, gamma, q);
}

}  // namespace phigamma::test
