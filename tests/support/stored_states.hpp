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
  const bool disks = R == 1.0;
  const std::size_t per = disks ? 2 : 3;
  if (q.size() % (2 * per) != 0) throw std::invalid_argument("stored state: q must hold the dofs of an even N");
  const int N = static_cast<int>(q.size() / per);
  Packing p;
  p.shape = disks ? Shape::disk : Shape::circulo_line;
  p.aspect_ratio = R;
  p.box.L = L;
  p.box.gamma = gamma;
  p.sigma.resize(N);
  for (int i = 0; i < N; ++i) p.sigma[i] = i < N / 2 ? 1.0 : 1.4;
  p.half_length = 0.5 * (R - 1.0) * p.sigma;
  p.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  return p;
}

inline Packing stored_circulo_lines(double R, double L, double gamma, const std::vector<double>& q) {
  if (R == 1.0) throw std::invalid_argument("stored_circulo_lines: R must exceed 1");
  return stored_packing(R, L, gamma, q);
}

}  // namespace phigamma::test
