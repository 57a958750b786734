// The state of a packing: particle sizes, shape, degrees of freedom and the Lees-Edwards box.
#pragma once

#include <string>

#include <Eigen/Core>

#include "geometry/box.hpp"

namespace phigamma {

enum class Shape { disk, circulo_line };

std::string to_string(Shape shape);       ///< "disk" or "circulo-line" (FORMATS.md)
Shape shape_from_string(const std::string& s);  ///< throws std::invalid_argument

/// A packing (MODEL.md section 1). Degrees of freedom are interleaved in q:
/// disks (x_0, y_0, x_1, y_1, ...), circulo-lines (x_0, y_0, theta_0, x_1, ...). Positions may be
/// unwrapped; all observables are invariant under lattice shifts of any particle.
struct Packing {
  Shape shape = Shape::disk;
  double aspect_ratio = 1.0;  ///< R = (sigma + 2 l) / sigma [1]
  double epsilon = 1.0;       ///< spring energy scale [epsilon]
  Box box;
  Eigen::VectorXd sigma;        ///< cap diameters [sigma_s], length N
  Eigen::VectorXd half_length;  ///< l_i = (R - 1) sigma_i / 2 [sigma_s], length N
  Eigen::VectorXd q;            ///< degrees of freedom, length N * dof_per_particle()

  int N() const { return static_cast<int>(sigma.size()); }
  int dof_per_particle() const { return shape == Shape::disk ? 2 : 3; }
  int n_dof() const { return N() * dof_per_particle(); }
  Eigen::Vector2d centre(int i) const {
    const int b = i * dof_per_particle();
    return {q[b], q[b + 1]};
  }
  void set_centre(int i, const Eigen::Vector2d& r) {
    const int b = i * dof_per_particle();
    q[b] = r.x();
    q[b + 1] = r.y();
  }
  double theta(int i) const { return shape == Shape::disk ? 0.0 : q[3 * i + 2]; }
  void set_theta(int i, double t) {
    if (shape != Shape::disk) q[3 * i + 2] = t;
  }
  /// Index of x_i, y_i, theta_i in q (-1 for the angle of a disk).
  int dof_x(int i) const { return i * dof_per_particle(); }
  int dof_y(int i) const { return i * dof_per_particle() + 1; }
  int dof_theta(int i) const { return shape == Shape::disk ? -1 : 3 * i + 2; }
  /// Largest distance from the centre to a point of particle i: l_i + sigma_i / 2.
  double reach(int i) const { return half_length[i] + 0.5 * sigma[i]; }
};

/// Area of one particle, a = pi sigma^2 / 4 + 2 l sigma [sigma_s^2] (MODEL.md section 1).
double particle_area(double sigma, double half_length);
/// Total particle area sum_i a_i.
double particle_area(const Packing& p);
/// Packing fraction phi = sum_i a_i / L^2.
double packing_fraction(const Packing& p);
/// Box side that gives packing fraction phi for the particles of p.
double box_side_for(const Packing& p, double phi);
/// Asphericity A_s = p^2 / (4 pi a) of a circulo-line of aspect ratio R (paper, Sec. II).
double asphericity(double aspect_ratio);

/// N/2 small (sigma = 1) and N/2 large (sigma = 1.4) particles of aspect ratio R (R = 1: disks),
/// all degrees of freedom zero, in a box of side L. Throws std::invalid_argument for odd N, N < 2,
/// R < 1 or non-finite values.
Packing make_bidisperse(int N, double aspect_ratio, double L, double gamma = 0.0);

/// Throws std::invalid_argument (with a message naming the problem) if p is not a valid packing:
/// sizes, lengths of the arrays, finite coordinates, L > 0.
void validate(const Packing& p);

/// Moment of inertia of a uniform capsule of unit mass (used only by FIRE), MODEL.md section 1.
double capsule_inertia(double sigma, double half_length);

}  // namespace phigamma
