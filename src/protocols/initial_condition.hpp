// Overlap-free random initial conditions by random sequential addition (MODEL.md section 5).
#pragma once

#include <cstdint>

#include "model/packing.hpp"

namespace phigamma {

struct InitialConditionOptions {
  double phi = 0.005;       ///< packing fraction of the dilute start (the paper: phi < 0.01)
  double gamma = 0.0;       ///< Lees-Edwards strain of the box
  long max_attempts = 10'000'000;  ///< insertion attempts in all before giving up
};

/// N/2 small and N/2 large particles of aspect ratio R with centres uniform in the box and angles
/// uniform in [-pi, pi), inserted one by one and re-drawn until the new particle overlaps no
/// earlier one nor its own images (exact circulo-line overlap test, all periodic images).
/// Random numbers come from GSL's MT19937 seeded with `seed`, so a seed gives the same state bit
/// for bit with any compiler or standard library. Throws std::invalid_argument for bad N or R
/// and std::runtime_error if the particles cannot be placed.
Packing random_initial_condition(int N, double aspect_ratio, std::uint64_t seed,
                                 const InitialConditionOptions& opt = {});

/// True if any two particles (any images, including a particle's own) overlap geometrically.
bool has_overlaps(const Packing& p);

}  // namespace phigamma
