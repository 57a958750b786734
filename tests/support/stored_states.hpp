// States stored in regression tests: a packing of bidisperse circulo-lines (the first half of the
// particles with sigma = 1, the second half 1.4, as random_initial_condition makes them) given by
// its box and its degrees of freedom, written as hexadecimal literals so that they are exact.
#pragma once

#include <stdexcept>
#include <vector>

#include "model/packing.hpp"

namespace phigamma::test {

inline Packing stored_circulo_lines(double R, double L, double gamma, const std::vector<double>& q) {
  if (q.size() % 6 != 0) throw std::invalid_argument("stored state: q must hold x, y, theta of an even N");
  const int N = static_cast<int>(q.size() / 3);
  Packing p;
  p.shape = Shape::circulo_line;
  p.aspect_ratio = R;
  p.box.L = L;
  p.box.gamma = gamma;
  p.sigma.resize(N);
  for (int i = 0; i < N; ++i) p.sigma[i] = i < N / 2 ? 1.0 : 1.4;
  p.half_length = 0.5 * (R - 1.0) * p.sigma;
  p.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  return p;
}

}  // namespace phigamma::test
