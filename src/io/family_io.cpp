// Families and events of the continuation engine in HDF5 (FORMATS.md, "Family file").
#include "io/family_io.hpp"

#include <cstdint>
#include <functional>
#include <stdexcept>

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

void write_events(const H5::Group& g, const std::vector<EventRecord>& ev, const std::vector<char>* with_state) {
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
  icolumn("slider_loaded", [](const EventRecord& e) { return e.slider_loaded ? 1 : 0; });
  // The changed terms themselves, one row each: event, list (0 added, 1 removed, 2 retyped), then
  // the term state A, B, a, m1, m2, interior, end.
  Eigen::Index n_rows = 0;
  for (const EventRecord& e : ev) n_rows += static_cast<Eigen::Index>(e.added.size() + e.removed.size() + e.retyped.size());
  h5::Int64Matrix terms(n_rows, 9);
  Eigen::Index r = 0;
  for (std::size_t k = 0; k < ev.size(); ++k) {
    const std::vector<TermState>* lists[] = {&ev[k].added, &ev[k].removed, &ev[k].retyped};
    for (int l = 0; l < 3; ++l) {
      for (const TermState& t : *lists[l]) {
        terms.row(r++) << static_cast<std::int64_t>(k), l, t.key.A, t.key.B, t.key.a, t.key.shift.m1, t.key.shift.m2,
            t.interior ? 1 : 0, t.end;
      }
    }
  }
  h5::write_int64_matrix(g, "terms", terms);
  auto stored = [&](std::size_t k) { return with_state == nullptr || (*with_state)[k] != 0; };
  icolumn("has_state", [&](const EventRecord& e) { return stored(&e - ev.data()) ? 1 : 0; });
  const H5::Group states = h5::require_group(g, "states");
  for (std::size_t k = 0; k < ev.size(); ++k) {
    if (!stored(k)) continue;
    const H5::Group sk = h5::require_group(states, std::to_string(k));
    write_packing(h5::require_group(sk, "before"), ev[k].before);
    write_packing(h5::require_group(sk, "after"), ev[k].after);
  }
}

EventKind event_kind_from_string(const std::string& s) {
  for (EventKind k : {EventKind::contact_open, EventKind::contact_close, EventKind::type_change, EventKind::instability}) {
    if (to_string(k) == s) return k;
  }
  throw std::runtime_error("unknown event kind '" + s + "'");
}

}  // namespace

void read_families_and_events(const H5::Group& root, std::vector<FamilyRecord>& families,
                              std::vector<EventRecord>& events) {
  families.clear();
  events.clear();
  const H5::Group fg = h5::open_group(root, "families");
  for (int id = 0; h5::has_group(fg, std::to_string(id)); ++id) {
    const H5::Group g = h5::open_group(fg, std::to_string(id));
    FamilyRecord f;
    f.id = id;
    f.signature = h5::read_string_attribute(g, "signature");
    f.klass = h5::read_string_attribute(g, "class");
    f.curvature = h5::read_double_attribute(g, "curvature");
    f.path = path_kind_from_string(h5::read_string_attribute(g, "path"));
    f.start_event = static_cast<int>(h5::read_int64_attribute(g, "start_event"));
    f.end_event = static_cast<int>(h5::read_int64_attribute(g, "end_event"));
    f.G0 = h5::read_double_attribute(g, "G0");
    f.eta = h5::read_double_attribute(g, "eta");
    f.G0_err = h5::read_double_attribute(g, "G0_err");
    f.eta_err = h5::read_double_attribute(g, "eta_err");
    f.G0_na = h5::read_double_attribute(g, "G0_nonaffine");
    f.eta_na = h5::read_double_attribute(g, "eta_nonaffine");
    f.gamma_min = h5::read_double_attribute(g, "gamma_min");
    f.gamma_max = h5::read_double_attribute(g, "gamma_max");
    f.phi_min = h5::read_double_attribute(g, "phi_min");
    f.phi_max = h5::read_double_attribute(g, "phi_max");
    f.P_min = h5::read_double_attribute(g, "P_min");
    f.P_max = h5::read_double_attribute(g, "P_max");
    const H5::Group sg = h5::open_group(g, "samples");
    const std::vector<std::string> names = {"gamma", "phi", "P", "U", "Sigma", "G", "G_affine", "G_nonaffine",
                                            "G1", "G2", "G3", "dphi_dgamma_P", "curvature", "min_eigenvalue"};
    std::vector<Eigen::VectorXd> col;
    for (const std::string& n : names) col.push_back(h5::read_double_dataset(sg, n));
    const auto contacts = h5::read_int64_dataset(sg, "contacts");
    const auto rattlers = h5::read_int64_dataset(sg, "rattlers");
    for (Eigen::Index k = 0; k < col[0].size(); ++k) {
      Sample x;
      double* fields[] = {&x.gamma, &x.phi, &x.P, &x.U, &x.Sigma, &x.G, &x.G_affine, &x.G_nonaffine,
                          &x.G1, &x.G2, &x.G3, &x.dphi_dgamma_P, &x.curvature, &x.min_eigenvalue};
      for (std::size_t c = 0; c < names.size(); ++c) {
        if (col[c].size() != col[0].size()) throw std::runtime_error("samples of unequal length in " + h5::describe(sg));
        *fields[c] = col[c][k];
      }
      x.contacts = static_cast<int>(contacts.at(k));
      x.rattlers = static_cast<int>(rattlers.at(k));
      f.samples.push_back(x);
    }
    if (h5::has_group(g, "start_state")) f.first_state = read_packing(h5::open_group(g, "start_state"));
    families.push_back(std::move(f));
  }
  const H5::Group eg = h5::open_group(root, "events");
  const auto kind = h5::read_string_dataset(eg, "kind");
  const auto change = h5::read_string_dataset(eg, "change");
  const std::vector<std::string> names = {"gamma", "phi", "P", "dU", "dSigma", "dG", "dphi",
                                          "gamma_after", "phi_after", "P_after", "tau"};
  std::vector<Eigen::VectorXd> col;
  for (const std::string& n : names) col.push_back(h5::read_double_dataset(eg, n));
  const auto before = h5::read_int64_dataset(eg, "family_before");
  const auto after = h5::read_int64_dataset(eg, "family_after");
  // Files written before the dataset existed (checkpoints of an interrupted run) have no
  // slider_loaded ends.
  const std::vector<std::int64_t> slider =
      h5::has_dataset(eg, "slider_loaded") ? h5::read_int64_dataset(eg, "slider_loaded") : std::vector<std::int64_t>();
  const h5::Int64Matrix terms = h5::has_dataset(eg, "terms") ? h5::read_int64_matrix(eg, "terms") : h5::Int64Matrix(0, 9);
  if (terms.rows() > 0 && terms.cols() != 9) throw std::runtime_error("events/terms needs 9 columns in " + h5::describe(eg));
  const H5::Group states = h5::open_group(eg, "states");
  const std::size_t first = events.size();
  for (std::size_t k = 0; k < kind.size(); ++k) {
    EventRecord e;
    e.kind = event_kind_from_string(kind[k]);
    e.point = change.at(k) == "point";
    double* fields[] = {&e.gamma, &e.phi, &e.P, &e.dU, &e.dSigma, &e.dG, &e.dphi,
                        &e.gamma_after, &e.phi_after, &e.P_after, &e.tau};
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (col[c].size() != static_cast<Eigen::Index>(kind.size())) {
        throw std::runtime_error("event columns of unequal length in " + h5::describe(eg));
      }
      *fields[c] = col[c][static_cast<Eigen::Index>(k)];
    }
    e.family_before = static_cast<int>(before.at(k));
    e.family_after = static_cast<int>(after.at(k));
    e.slider_loaded = !slider.empty() && slider.at(k) != 0;
    if (!h5::has_group(states, std::to_string(k))) {
      events.push_back(std::move(e));
      continue;
    }
    const H5::Group sk = h5::open_group(states, std::to_string(k));
    e.before = read_packing(h5::open_group(sk, "before"));
    e.after = read_packing(h5::open_group(sk, "after"));
    events.push_back(std::move(e));
  }
  for (Eigen::Index r = 0; r < terms.rows(); ++r) {
    const std::int64_t k = terms(r, 0), l = terms(r, 1);
    if (k < 0 || k >= static_cast<std::int64_t>(kind.size()) || l < 0 || l > 2) {
      throw std::runtime_error("events/terms row " + std::to_string(r) + " out of range in " + h5::describe(eg));
    }
    TermState t;
    t.key = {static_cast<int>(terms(r, 2)), static_cast<int>(terms(r, 3)), static_cast<int>(terms(r, 4)),
             {static_cast<int>(terms(r, 5)), static_cast<int>(terms(r, 6))}};
    t.interior = terms(r, 7) != 0;
    t.end = static_cast<int>(terms(r, 8));
    EventRecord& e = events[first + static_cast<std::size_t>(k)];
    (l == 0 ? e.added : l == 1 ? e.removed : e.retyped).push_back(t);
  }
}

void write_families_and_events(const H5::Group& root, const std::vector<FamilyRecord>& families,
                               const std::vector<EventRecord>& events, const std::vector<char>* with_state) {
  if (with_state != nullptr && with_state->size() != events.size()) {
    throw std::invalid_argument("write_families_and_events: one state flag per event needed");
  }
  const H5::Group fg = h5::require_group(root, "families");
  for (const FamilyRecord& f : families) write_family(h5::require_group(fg, std::to_string(f.id)), f);
  write_events(h5::require_group(root, "events"), events, with_state);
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
