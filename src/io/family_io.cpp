// Families and events of the continuation engine in HDF5 (FORMATS.md, "Family file").
#include "io/family_io.hpp"

#include <cstdint>
#include <functional>

#include "io/atomic_file.hpp"
#include "io/h5_util.hpp"
#include "io/packing_io.hpp"

namespace phigamma {
namespace {

void write_samples(const H5::Group& g, const std::vector<Sample>& s) {
  auto column = [&](const char* name, const std::function<double(const Sample&)>& get) {
    std::vector<double> v;
    v.reserve(s.size());
    for (const Sample& x : s) v.push_back(get(x));
    h5::write_double_dataset(g, name, v);
  };
  column("gamma", [](const Sample& x) { return x.gamma; });
  column("phi", [](const Sample& x) { return x.phi; });
  column("P", [](const Sample& x) { return x.P; });
  column("U", [](const Sample& x) { return x.U; });
  column("Sigma", [](const Sample& x) { return x.Sigma; });
  column("G", [](const Sample& x) { return x.G; });
  column("G_affine", [](const Sample& x) { return x.G_affine; });
  column("G_nonaffine", [](const Sample& x) { return x.G_nonaffine; });
  column("G1", [](const Sample& x) { return x.G1; });
  column("G2", [](const Sample& x) { return x.G2; });
  column("G3", [](const Sample& x) { return x.G3; });
  column("dphi_dgamma_P", [](const Sample& x) { return x.dphi_dgamma_P; });
  column("curvature", [](const Sample& x) { return x.curvature; });
  column("min_eigenvalue", [](const Sample& x) { return x.min_eigenvalue; });
  std::vector<std::int64_t> contacts, rattlers;
  for (const Sample& x : s) {
    contacts.push_back(x.contacts);
    rattlers.push_back(x.rattlers);
  }
  h5::write_int64_dataset(g, "contacts", contacts);
  h5::write_int64_dataset(g, "rattlers", rattlers);
}

void write_family(const H5::Group& g, const FamilyRecord& f) {
  h5::write_string_attribute(g, "signature", f.signature);
  h5::write_string_attribute(g, "class", f.klass);
  h5::write_double_attribute(g, "curvature", f.curvature);
  h5::write_string_attribute(g, "path", to_string(f.path));
  h5::write_int64_attribute(g, "start_event", f.start_event);
  h5::write_int64_attribute(g, "end_event", f.end_event);
  h5::write_double_attribute(g, "G0", f.G0);
  h5::write_double_attribute(g, "eta", f.eta);
  h5::write_double_attribute(g, "G0_err", f.G0_err);
  h5::write_double_attribute(g, "eta_err", f.eta_err);
  h5::write_double_attribute(g, "G0_nonaffine", f.G0_na);
  h5::write_double_attribute(g, "eta_nonaffine", f.eta_na);
  h5::write_double_attribute(g, "gamma_min", f.gamma_min);
  h5::write_double_attribute(g, "gamma_max", f.gamma_max);
  h5::write_double_attribute(g, "phi_min", f.phi_min);
  h5::write_double_attribute(g, "phi_max", f.phi_max);
  h5::write_double_attribute(g, "P_min", f.P_min);
  h5::write_double_attribute(g, "P_max", f.P_max);
  write_samples(h5::require_group(g, "samples"), f.samples);
  if (f.first_state.N() > 0) write_packing(h5::require_group(g, "start_state"), f.first_state);
}

void write_events(const H5::Group& g, const std::vector<EventRecord>& ev) {
  std::vector<std::string> kind, change;
  for (const EventRecord& e : ev) {
    kind.push_back(to_string(e.kind));
    change.push_back(e.point ? "point" : "jump");
  }
  h5::write_string_dataset(g, "kind", kind);
  h5::write_string_dataset(g, "change", change);
  auto column = [&](const char* name, const std::function<double(const EventRecord&)>& get) {
    std::vector<double> v;
    for (const EventRecord& e : ev) v.push_back(get(e));
    h5::write_double_dataset(g, name, v);
  };
  column("gamma", [](const EventRecord& e) { return e.gamma; });
  column("phi", [](const EventRecord& e) { return e.phi; });
  column("P", [](const EventRecord& e) { return e.P; });
  column("dU", [](const EventRecord& e) { return e.dU; });
  column("dSigma", [](const EventRecord& e) { return e.dSigma; });
  column("dG", [](const EventRecord& e) { return e.dG; });
  column("dphi", [](const EventRecord& e) { return e.dphi; });
  column("gamma_after", [](const EventRecord& e) { return e.gamma_after; });
  column("phi_after", [](const EventRecord& e) { return e.phi_after; });
  column("P_after", [](const EventRecord& e) { return e.P_after; });
  column("tau", [](const EventRecord& e) { return e.tau; });
  auto icolumn = [&](const char* name, const std::function<std::int64_t(const EventRecord&)>& get) {
    std::vector<std::int64_t> v;
    for (const EventRecord& e : ev) v.push_back(get(e));
    h5::write_int64_dataset(g, name, v);
  };
  icolumn("family_before", [](const EventRecord& e) { return e.family_before; });
  icolumn("family_after", [](const EventRecord& e) { return e.family_after; });
  icolumn("n_added", [](const EventRecord& e) { return static_cast<std::int64_t>(e.added.size()); });
  icolumn("n_removed", [](const EventRecord& e) { return static_cast<std::int64_t>(e.removed.size()); });
  icolumn("n_retyped", [](const EventRecord& e) { return static_cast<std::int64_t>(e.retyped.size()); });
  const H5::Group states = h5::require_group(g, "states");
  for (std::size_t k = 0; k < ev.size(); ++k) {
    const H5::Group sk = h5::require_group(states, std::to_string(k));
    write_packing(h5::require_group(sk, "before"), ev[k].before);
    write_packing(h5::require_group(sk, "after"), ev[k].after);
  }
}

}  // namespace

void write_families_and_events(const H5::Group& root, const std::vector<FamilyRecord>& families,
                               const std::vector<EventRecord>& events) {
  const H5::Group fg = h5::require_group(root, "families");
  for (const FamilyRecord& f : families) write_family(h5::require_group(fg, std::to_string(f.id)), f);
  write_events(h5::require_group(root, "events"), events);
}

void write_family_file(const std::string& path, const PathResult& result, const Provenance& prov) {
  AtomicOutput out(path);
  {
    H5::H5File file = h5::create_file(out.temp_path());
    write_provenance(file, prov);
    h5::write_int64_attribute(file, "completed", result.completed ? 1 : 0);
    h5::write_string_attribute(file, "message", result.message);
    h5::write_int64_attribute(file, "steps", result.steps);
    h5::write_int64_attribute(file, "rejected_steps", result.rejected_steps);
    write_families_and_events(file, result.families, result.events);
    if (result.final_state.N() > 0) write_packing(h5::require_group(file, "final_state"), result.final_state);
    h5::close_file(file);
  }
  out.commit();
}

}  // namespace phigamma
