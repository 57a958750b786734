// `phigamma modes FILE -o OUT.h5`: Hessian eigenmodes with their classification.
#include <cstdio>

#include <H5Cpp.h>

#include "commands.hpp"
#include "io/atomic_file.hpp"
#include "io/h5_util.hpp"
#include "io/packing_io.hpp"
#include "mechanics/modes.hpp"
#include "model/neighbour_list.hpp"

namespace phigamma::app {

void add_modes(CLI::App& app, const Context& ctx) {
  struct Opts {
    std::string input, output, group = "/packing";
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("modes", "Eigenmodes of the mass-weighted Hessian, classified "
                                            "(translation, rattler, slider, zero, quartic, normal)");
  c->add_option("FILE", o->input, "force-balanced packing file (HDF5)")->required();
  c->add_option("--group", o->group, "group holding the packing")->capture_default_str();
  c->add_option("-o,--output", o->output, "output HDF5 file")->required();
  c->callback([o, &ctx]() {
    const Packing p = read_packing_file(o->input, o->group);
    AtomicOutput out(o->output);
    const auto terms = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
    const ModeAnalysis m = analyse_modes(p, terms);
    {
      H5::H5File f = h5::create_file(out.temp_path());
      write_provenance(f, ctx.provenance({{"command", "modes"}, {"input", o->input}, {"group", o->group}}));
      write_packing(h5::require_group(f, "/packing"), p);
      H5::Group g = h5::require_group(f, "/modes");
      h5::write_double_dataset(g, "eigenvalues", m.eigenvalues);
      h5::write_double_matrix(g, "eigenvectors", m.eigenvectors.transpose());  // row k = mode k
      std::vector<std::string> kinds;
      for (ModeKind k : m.kind) kinds.push_back(to_string(k));
      h5::write_string_dataset(g, "kind", kinds);
      h5::write_double_dataset(g, "stiffness_fraction", m.stiffness_fraction);
      std::vector<std::int64_t> rattler(m.floppy.rattler.begin(), m.floppy.rattler.end());
      std::vector<std::int64_t> slider(m.floppy.slider.begin(), m.floppy.slider.end());
      h5::write_int64_dataset(g, "rattler", rattler);
      h5::write_int64_dataset(g, "slider", slider);
      h5::write_int64_attribute(g, "contacts", m.count.contacts);
      h5::write_int64_attribute(g, "rattlers", m.count.rattlers);
      h5::write_int64_attribute(g, "sliders", m.count.sliders);
      h5::write_int64_attribute(g, "quartic_modes", m.count.quartic_modes);
      h5::write_int64_attribute(g, "isostatic_expected", m.count.expected);
      h5::write_int64_attribute(g, "isostatic", m.count.is_isostatic() ? 1 : 0);
      h5::write_string_attribute(g, "weighting",
                                 "eigenvectors of M^-1/2 H M^-1/2, m = 1, I = uniform capsule");
      h5::close_file(f);
    }
    out.commit();
    int nq = 0;
    for (ModeKind k : m.kind) nq += k == ModeKind::quartic;
    std::fprintf(stderr, "modes: %d modes, %d rattlers, %d sliders, %d quartic; N_c = %d, expected %d\n",
                 static_cast<int>(m.kind.size()), m.count.rattlers, m.count.sliders, nq, m.count.contacts,
                 m.count.expected);
  });
}

}  // namespace phigamma::app
