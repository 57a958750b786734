// Packing groups and single-packing files in HDF5 (docs FORMATS.md, "Packing file").
#include "io/packing_io.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "io/atomic_file.hpp"
#include "io/h5_util.hpp"

namespace phigamma {

namespace {

// Attributes that define the state; `phi` is derived and optional on reading.
constexpr const char* required_attributes[] = {"N", "shape", "aspect_ratio", "L", "gamma", "epsilon"};

}  // namespace

void write_packing(const H5::Group& g, const Packing& p) {
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("cannot write an invalid packing to " + h5::describe(g) + ": " +
                                e.what());
  }
  const int N = p.N();
  h5::write_int64_attribute(g, "N", N);
  h5::write_string_attribute(g, "shape", to_string(p.shape));
  h5::write_double_attribute(g, "aspect_ratio", p.aspect_ratio);
  h5::write_double_attribute(g, "L", p.box.L);
  h5::write_double_attribute(g, "gamma", p.box.gamma);
  h5::write_double_attribute(g, "epsilon", p.epsilon);
  h5::write_double_attribute(g, "phi", packing_fraction(p));

  Eigen::VectorXd x(N), y(N), theta(N);
  for (int i = 0; i < N; ++i) {
    x[i] = p.q[p.dof_x(i)];
    y[i] = p.q[p.dof_y(i)];
    theta[i] = p.theta(i);
  }
  h5::write_double_dataset(g, "x", x);
  h5::write_double_dataset(g, "y", y);
  h5::write_double_dataset(g, "theta", theta);
  h5::write_double_dataset(g, "sigma", p.sigma);
  h5::write_double_dataset(g, "half_length", p.half_length);
}

Packing read_packing(const H5::Group& g, const std::string& where) {
  const std::string at = where.empty() ? h5::describe(g) : where;
  for (const char* name : required_attributes) {
    if (!h5::has_attribute(g, name)) {
      throw std::runtime_error("no attribute '" + std::string(name) + "' on " + at +
                               " (is this a packing group?)");
    }
  }
  const std::int64_t n = h5::read_int64_attribute(g, "N");
  if (n < 0 || n > INT_MAX) {
    throw std::runtime_error("attribute 'N' on " + at + " is " + std::to_string(n) +
                             ", not a number of particles");
  }
  const int N = static_cast<int>(n);

  Packing p;
  const std::string shape = h5::read_string_attribute(g, "shape");
  try {
    p.shape = shape_from_string(shape);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("attribute 'shape' on " + at + ": " + e.what());
  }
  p.aspect_ratio = h5::read_double_attribute(g, "aspect_ratio");
  p.box.L = h5::read_double_attribute(g, "L");
  p.box.gamma = h5::read_double_attribute(g, "gamma");
  p.epsilon = h5::read_double_attribute(g, "epsilon");
  if (h5::has_attribute(g, "phi")) h5::read_double_attribute(g, "phi");  // type check only

  auto column = [&](const char* name) {
    if (!h5::has_dataset(g, name)) {
      throw std::runtime_error("no dataset '" + std::string(name) + "' in " + at);
    }
    Eigen::VectorXd v = h5::read_double_dataset(g, name);
    if (v.size() != N) {
      throw std::runtime_error("dataset '" + std::string(name) + "' in " + at + " has length " +
                               std::to_string(v.size()) + ", expected N = " + std::to_string(N));
    }
    return v;
  };
  const Eigen::VectorXd x = column("x"), y = column("y"), theta = column("theta");
  p.sigma = column("sigma");
  p.half_length = column("half_length");

  p.q.resize(static_cast<Eigen::Index>(N) * p.dof_per_particle());
  for (int i = 0; i < N; ++i) {
    p.q[p.dof_x(i)] = x[i];
    p.q[p.dof_y(i)] = y[i];
    p.set_theta(i, theta[i]);  // no-op for disks, which have no angle
  }
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("invalid packing in " + at + ": " + e.what());
  }
  // Ranges a packing of this program never leaves, checked on input only: lattice shifts are ints
  // (|gamma| ~ 2^31 overflows them; gamma and gamma + 1 are the same lattice), the number of
  // images of a pair grows as (range / L)^2 without bound in a box too small for its particles, and
  // positions ~1e300 lose every digit of the separations.
  auto out_of_range = [&](const std::string& what) { throw std::runtime_error("invalid packing in " + at + ": " + what); };
  if (std::abs(p.box.gamma) > 1e6) out_of_range("|gamma| must be <= 1e6 (gamma and gamma + 1 are the same lattice)");
  if (const double phi = packing_fraction(p); phi > 2) {
    out_of_range("packing fraction " + std::to_string(phi) + " > 2: the box is too small for its particles");
  }
  for (int i = 0; i < N; ++i) {
    if (std::abs(x[i]) > 1e6 * p.box.L || std::abs(y[i]) > 1e6 * p.box.L) out_of_range("positions must lie within 1e6 L of the origin");
  }
  return p;
}

void write_packing_file(const std::string& path, const Packing& p, const Provenance& prov) {
  AtomicOutput out(path);
  {
    H5::H5File file = h5::create_file(out.temp_path());
    write_provenance(file, prov);
    write_packing(h5::require_group(file, "/packing"), p);
    h5::close_file(file);
  }
  out.commit();
}

Packing read_packing_file(const std::string& path, const std::string& group) {
  const H5::H5File file = h5::open_file(path);
  return read_packing(h5::open_group(file, group));
}

}  // namespace phigamma
