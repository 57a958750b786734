// Random sequential addition with GSL's Mersenne Twister.
#include "protocols/initial_condition.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <gsl/gsl_rng.h>

#include "geometry/image_shifts.hpp"
#include "geometry/segment_distance.hpp"

namespace phigamma {
namespace {

Segment segment_of(const Packing& p, int i, const Eigen::Vector2d& offset) {
  const double th = p.theta(i);
  return {p.centre(i) + offset, {std::cos(th), std::sin(th)}, p.half_length[i]};
}

/// Does particle i overlap particle j (j may equal i: its own images)?
bool overlaps(const Packing& p, int i, int j) {
  const Eigen::Vector2d d = p.centre(j) - p.centre(i);
  const double sigma = 0.5 * (p.sigma[i] + p.sigma[j]);
  for (const LatticeShift& t : image_shifts(p.box, d, p.reach(i) + p.reach(j))) {
    if (i == j && t.m1 == 0 && t.m2 == 0) continue;
    const Segment a = segment_of(p, i, Eigen::Vector2d::Zero());
    const Segment b = segment_of(p, j, p.box.shift(t.m1, t.m2));
    if (segment_distance(a, b) < sigma) return true;
  }
  return false;
}

}  // namespace

bool has_overlaps(const Packing& p) {
  for (int i = 0; i < p.N(); ++i) {
    for (int j = i; j < p.N(); ++j) {
      if (overlaps(p, i, j)) return true;
    }
  }
  return false;
}

Packing random_initial_condition(int N, double aspect_ratio, std::uint64_t seed,
                                 const InitialConditionOptions& opt) {
  if (!(opt.phi > 0 && opt.phi < 0.5)) {
    throw std::invalid_argument("initial packing fraction must be in (0, 0.5)");
  }
  Packing p = make_bidisperse(N, aspect_ratio, 1.0, opt.gamma);
  p.box.L = box_side_for(p, opt.phi);
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>(seed));
  long attempts = 0;
  for (int i = 0; i < N; ++i) {
    for (;;) {
      if (++attempts > opt.max_attempts) {
        throw std::runtime_error("random sequential addition failed to place particle " +
                                 std::to_string(i) + " without overlaps");
      }
      const double f1 = gsl_rng_uniform(rng.get()), f2 = gsl_rng_uniform(rng.get());
      const double th = (2.0 * gsl_rng_uniform(rng.get()) - 1.0) * std::numbers::pi;
      p.set_centre(i, f1 * p.box.a1() + f2 * p.box.a2());
      p.set_theta(i, th);
      bool free = true;
      for (int j = 0; j <= i && free; ++j) free = !overlaps(p, i, j);
      if (free) break;
    }
  }
  return p;
}

}  // namespace phigamma
