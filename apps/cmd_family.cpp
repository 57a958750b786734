// `phigamma family IN.h5 --follow gamma|phi ...`: follow a packing along its geometrical families
// with the continuation engine (or the paper-style stepper) and write the family file.
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "commands.hpp"
#include "continuation/engine.hpp"
#include "continuation/stepper.hpp"
#include "io/family_io.hpp"
#include "io/packing_io.hpp"
#include "io/progress.hpp"
#include "mechanics/state_summary.hpp"

namespace phigamma::app {
namespace {

void print_summary(const PathResult& r, const char* method) {
  std::map<std::string, int> classes;
  for (const FamilyRecord& f : r.families) ++classes[f.klass];
  int points = 0;
  for (const EventRecord& e : r.events) points += e.point ? 1 : 0;
  std::printf("%s: %zu families (", method, r.families.size());
  bool first = true;
  for (const auto& [k, n] : classes) {
    std::printf("%s%d %s", first ? "" : ", ", n, k.c_str());
    first = false;
  }
  std::printf("), %zu events (%d point, %zu jump), %ld steps%s%s\n", r.events.size(), points,
              r.events.size() - points, r.steps, r.completed ? "" : "; stopped early: ",
              r.completed ? "" : r.message.c_str());
  for (const EventRecord& e : r.events) {
    std::printf("  %-13s %-5s gamma %.12f phi %.10f P %.4e dU %+.3e dG %+.3e\n", to_string(e.kind).c_str(),
                e.point ? "point" : "jump", e.gamma, e.phi, e.P, e.dU, e.dG);
  }
}

}  // namespace

void add_family(CLI::App& app, const Context& ctx) {
  struct Opts {
    std::string input, output, group = "/packing", follow = "gamma", fixed = "pressure", detail = "moduli";
    double pressure = std::nan(""), to = std::nan(""), to_pressure = std::nan(""), step = 1e-4, max_step = 1e-2;
    int samples = 51, max_events = 100000;
    bool stepper = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("family", "Follow a packing along its geometrical families in (phi, gamma)");
  c->add_option("FILE", o->input, "packing file (HDF5)")->required();
  c->add_option("--group", o->group, "group holding the packing")->capture_default_str();
  c->add_option("--follow", o->follow, "parameter that changes: gamma (shear) or phi (compression)")
      ->check(CLI::IsMember({"gamma", "phi"}))->capture_default_str();
  c->add_option("--fixed", o->fixed, "with --follow gamma: what is held fixed, pressure or phi")
      ->check(CLI::IsMember({"pressure", "phi"}))->capture_default_str();
  c->add_option("--pressure", o->pressure, "fixed pressure P_t (default: the input's pressure)");
  c->add_option("--to", o->to, "end of the path: gamma (--follow gamma) or phi (--follow phi)");
  c->add_option("--to-pressure", o->to_pressure, "--follow phi: stop where P reaches this value");
  c->add_option("--samples", o->samples, "samples along the path (uniform in the parameter, plus family ends)")
      ->capture_default_str();
  c->add_option("--detail", o->detail, "per sample: basic, moduli or decomposition (adds G1, G2, G3)")
      ->check(CLI::IsMember({"basic", "moduli", "decomposition"}))->capture_default_str();
  c->add_option("--max-step", o->max_step, "largest continuation step in the parameter")->capture_default_str();
  c->add_option("--max-events", o->max_events, "stop after this many events")->capture_default_str();
  c->add_flag("--stepper", o->stepper, "paper-style path: finite steps, FIRE + Newton at each");
  c->add_option("--step", o->step, "--stepper: step in the parameter")->capture_default_str();
  c->add_option("-o,--output", o->output, "output family file (HDF5)")->required();
  c->callback([o, &ctx]() {
    const Packing start = read_packing_file(o->input, o->group);
    const PathKind kind = o->follow == "phi" ? PathKind::gamma : o->fixed == "phi" ? PathKind::phi : PathKind::pressure;
    const double tau0 = path_parameter(start, kind);
    if (kind == PathKind::gamma && std::isnan(o->to) && std::isnan(o->to_pressure)) {
      throw std::invalid_argument("--follow phi needs --to PHI or --to-pressure P");
    }
    if (kind != PathKind::gamma && std::isnan(o->to)) throw std::invalid_argument("--follow gamma needs --to GAMMA");
    if (!std::isnan(o->to_pressure) && !(o->to_pressure > 0)) throw std::invalid_argument("--to-pressure must be > 0");
    // Overlapping particles can pass phi = 1 (the R = 2 maps compress to phi_J + 0.12 ~ 1.02).
    if (kind == PathKind::gamma && !std::isnan(o->to) && !(o->to > 0 && o->to < 2)) {
      throw std::invalid_argument("--to must be a packing fraction in (0, 2) with --follow phi (got " + num(o->to) + ")");
    }
    if (!(o->step > 0) || !(o->max_step > 0)) throw std::invalid_argument("--step and --max-step must be > 0");
    if (o->samples < 0) throw std::invalid_argument("--samples must be >= 0");
    double P_t = o->pressure;
    if (kind == PathKind::pressure && std::isnan(P_t)) {
      P_t = summarize(start).P;
    }
    if (kind == PathKind::pressure && !(P_t > 0)) {
      throw std::invalid_argument("the fixed pressure must be > 0 (got " + num(P_t) + "); is the input jammed?");
    }
    // phi paths up to a pressure: run to phi = 0.99 (never reached) and stop at the pressure.
    const double tau_end = !std::isnan(o->to) ? o->to : (kind == PathKind::gamma ? 0.99 : tau0);
    if (o->stepper && !std::isnan(o->to_pressure)) throw std::invalid_argument("--stepper needs --to");
    require_output_directory(o->output);
    Progress progress(o->stepper ? "stepper" : "family", 1000);
    auto observer = [&, tau0, tau_end](double tau, int events) {
      const double f = tau_end != tau0 ? (tau - tau0) / (tau_end - tau0) : 1.0;
      progress.update(static_cast<long>(1000 * std::clamp(f, 0.0, 1.0)), std::to_string(events) + " events");
      return true;
    };
    PathResult r;
    nlohmann::ordered_json config = {{"command", "family"}, {"input", o->input}, {"group", o->group},
                                     {"path", to_string(kind)}, {"P_target", P_t}, {"to", o->to},
                                     {"to_pressure", o->to_pressure}, {"stepper", o->stepper}};
    if (o->stepper) {
      StepperOptions so;
      so.kind = kind;
      so.P_target = P_t;
      so.tau_end = tau_end;
      so.step = o->step;
      so.moduli = o->detail != "basic";
      so.observer = observer;
      config["step"] = o->step;
      config["jump_tol"] = so.jump_tol;
      r = run_stepper(start, so);
    } else {
      EngineOptions eo;
      eo.kind = kind;
      eo.P_target = P_t;
      eo.tau_end = tau_end;
      eo.stop_pressure = o->to_pressure;
      eo.detail = o->detail == "basic" ? SampleDetail::basic
                  : o->detail == "moduli" ? SampleDetail::moduli : SampleDetail::decomposition;
      eo.max_step = o->max_step;
      eo.max_events = o->max_events;
      for (int k = 0; k < o->samples; ++k) {
        eo.sample_at.push_back(tau0 + (tau_end - tau0) * (o->samples > 1 ? k / double(o->samples - 1) : 0.0));
      }
      eo.observer = observer;
      config["detail"] = o->detail;
      config["samples"] = o->samples;
      config["max_step"] = o->max_step;
      config["locate_tol"] = eo.locate_tol;
      r = follow_path(start, eo);
    }
    progress.finish(std::to_string(r.events.size()) + " events");
    write_family_file(o->output, r, ctx.provenance(config));
    print_summary(r, o->stepper ? "stepper" : "continuation");
    if (!r.completed) throw std::runtime_error("the path stopped early (" + r.message + "); the families so far are in " + o->output);
  });
}

}  // namespace phigamma::app
