// Observables of one packing.
#include "mechanics/state_summary.hpp"

#include <cmath>

#include "model/crossings.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/stress.hpp"

namespace phigamma {

StateSummary summarize(const Packing& p) {
  StateSummary s;
  s.N = p.N();
  s.shape = p.shape;
  s.phi = packing_fraction(p);
  s.gamma = p.box.gamma;
  const auto terms = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
  s.U = energy(terms);
  s.P = pressure(terms, p.box);
  s.Sigma = shear_stress(terms, p.box);
  s.stress = love_stress(terms, p.box);
  const Eigen::VectorXd g = gradient(terms, p.n_dof());
  for (int i = 0; i < p.N(); ++i) {
    s.max_force = std::max({s.max_force, std::abs(g[p.dof_x(i)]), std::abs(g[p.dof_y(i)])});
    if (p.dof_theta(i) >= 0) s.max_torque = std::max(s.max_torque, std::abs(g[p.dof_theta(i)]));
  }
  s.contacts = count_contacts(network_of(terms), p.shape);
  RattlerOptions ro;
  ro.use_null_space = p.n_dof() <= 1600;
  const FloppyParticles f = find_floppy_particles(p, terms, ro);
  s.rattlers = f.n_rattlers;
  s.sliders = f.n_sliders;
  s.crossed_segments = crossed_segment_pairs(p);
  return s;
}

}  // namespace phigamma
