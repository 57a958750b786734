// Packing construction, areas and validation.
#include "model/packing.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace phigamma {

std::string to_string(Shape shape) { return shape == Shape::disk ? "disk" : "circulo-line"; }

Shape shape_from_string(const std::string& s) {
  if (s == "disk") return Shape::disk;
  if (s == "circulo-line") return Shape::circulo_line;
  throw std::invalid_argument("unknown shape '" + s + "' (expected \"disk\" or \"circulo-line\")");
}

double particle_area(double sigma, double half_length) {
  return std::numbers::pi * sigma * sigma / 4.0 + 2.0 * half_length * sigma;
}

double particle_area(const Packing& p) {
  double a = 0;
  for (int i = 0; i < p.N(); ++i) a += particle_area(p.sigma[i], p.half_length[i]);
  return a;
}

double packing_fraction(const Packing& p) { return particle_area(p) / p.box.area(); }

double box_side_for(const Packing& p, double phi) { return std::sqrt(particle_area(p) / phi); }

double asphericity(double R) {
  const double pi = std::numbers::pi;
  const double per = 2.0 * pi + 4.0 * (R - 1.0);
  return per * per / (4.0 * pi * (pi + 4.0 * (R - 1.0)));
}

Packing make_bidisperse(int N, double aspect_ratio, double L, double gamma) {
  if (N < 2 || N % 2 != 0) {
    throw std::invalid_argument("N must be even and at least 2 (got " + std::to_string(N) + ")");
  }
  if (!std::isfinite(aspect_ratio) || aspect_ratio < 1.0) {
    throw std::invalid_argument("aspect ratio R must be >= 1 (got " + std::to_string(aspect_ratio) +
                                ")");
  }
  if (!std::isfinite(L) || L <= 0.0) throw std::invalid_argument("box side L must be > 0");
  if (!std::isfinite(gamma)) throw std::invalid_argument("shear strain gamma must be finite");
  Packing p;
  p.shape = aspect_ratio == 1.0 ? Shape::disk : Shape::circulo_line;
  p.aspect_ratio = aspect_ratio;
  p.box = {L, gamma};
  p.sigma.resize(N);
  p.half_length.resize(N);
  for (int i = 0; i < N; ++i) {
    p.sigma[i] = i < N / 2 ? 1.0 : 1.4;
    p.half_length[i] = (aspect_ratio - 1.0) * p.sigma[i] / 2.0;
  }
  p.q = Eigen::VectorXd::Zero(p.n_dof());
  return p;
}

void validate(const Packing& p) {
  const int N = p.N();
  if (N < 2 || N % 2 != 0) {
    throw std::invalid_argument("N must be even and at least 2 (got " + std::to_string(N) + ")");
  }
  if (p.half_length.size() != N) throw std::invalid_argument("half_length must have length N");
  if (p.q.size() != p.n_dof()) throw std::invalid_argument("coordinate vector has the wrong length");
  if (!std::isfinite(p.box.L) || p.box.L <= 0) throw std::invalid_argument("box side L must be > 0");
  if (!std::isfinite(p.box.gamma)) throw std::invalid_argument("shear strain gamma must be finite");
  if (!std::isfinite(p.epsilon) || p.epsilon <= 0) throw std::invalid_argument("epsilon must be > 0");
  if (!std::isfinite(p.aspect_ratio) || p.aspect_ratio < 1.0) {
    throw std::invalid_argument("aspect ratio R must be >= 1");
  }
  if ((p.shape == Shape::disk) != (p.aspect_ratio == 1.0)) {
    throw std::invalid_argument("shape and aspect ratio disagree (disks have R = 1)");
  }
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(p.sigma[i]) || p.sigma[i] <= 0) {
      throw std::invalid_argument("sigma must be positive and finite");
    }
    if (!std::isfinite(p.half_length[i]) || p.half_length[i] < 0) {
      throw std::invalid_argument("half_length must be >= 0 and finite");
    }
    if (p.shape == Shape::disk && p.half_length[i] != 0) {
      throw std::invalid_argument("disks must have half_length 0");
    }
  }
  if (!p.q.allFinite()) throw std::invalid_argument("coordinates must be finite");
}

double capsule_inertia(double sigma, double half_length) {
  // Unit mass spread uniformly over a rectangle 2l x sigma and two half-disks of radius sigma/2.
  const double pi = std::numbers::pi;
  const double l = half_length, rho = sigma / 2.0;
  const double a = particle_area(sigma, l);
  const double m_rect = 2.0 * l * sigma / a, m_caps = pi * rho * rho / a;
  const double I_rect = m_rect * ((2.0 * l) * (2.0 * l) + sigma * sigma) / 12.0;
  const double I_caps = m_caps * (rho * rho / 2.0 + l * l + 8.0 * l * rho / (3.0 * pi));
  return I_rect + I_caps;
}

}  // namespace phigamma
