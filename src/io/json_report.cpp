// JSON reports.
#include "io/json_report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace phigamma {
namespace {

/// Non-finite numbers become null (JSON has no NaN).
nlohmann::ordered_json number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json to_json(const StateSummary& s) {
  nlohmann::ordered_json j;
  j["N"] = s.N;
  j["shape"] = to_string(s.shape);
  j["phi"] = number(s.phi);
  j["gamma"] = number(s.gamma);
  j["U"] = number(s.U);
  j["P"] = number(s.P);
  j["Sigma"] = number(s.Sigma);
  j["stress"] = {{"xx", number(s.stress(0, 0))}, {"xy", number(s.stress(0, 1))},
                 {"yy", number(s.stress(1, 1))}};
  j["max_force"] = number(s.max_force);
  j["max_torque"] = number(s.max_torque);
  j["contacts"] = {{"total", s.contacts.total},
                   {"end_end", s.contacts.end_end},
                   {"end_middle", s.contacts.end_middle},
                   {"middle_middle", s.contacts.middle_middle},
                   {"constraints", s.contacts.constraints}};
  j["rattlers"] = s.rattlers;
  j["sliders"] = s.sliders;
  j["crossed_segments"] = s.crossed_segments > 0;
  return j;
}

nlohmann::ordered_json to_json(const ModulusReport& r, double step) {
  nlohmann::ordered_json j;
  j["G"] = number(r.G);
  j["G_numeric"] = number(r.numeric_valid ? r.G_numeric : std::nan(""));
  j["G_affine"] = number(r.G_affine);
  j["G_nonaffine"] = number(r.G_nonaffine);
  j["B"] = number(r.B);
  j["dP_dgamma"] = number(r.dP_dgamma);
  j["P"] = number(r.P);
  j["contacts"] = r.count.contacts;
  j["rattlers"] = r.count.rattlers;
  j["sliders"] = r.count.sliders;
  j["quartic_modes"] = r.count.quartic_modes;
  j["isostatic_expected"] = r.count.expected;
  j["isostatic"] = r.count.is_isostatic();
  j["G_affine_appendix"] = number(r.G_affine_appendix);
  j["G_numeric_step"] = number(step);
  j["Sigma"] = number(r.Sigma);
  j["min_eigenvalue"] = number(r.min_eigenvalue);
  j["max_residual"] = number(r.max_residual);
  j["rattler_force"] = number(r.rattler_force);
  std::string note;
  if (!r.numeric_valid) note = "G_numeric: " + r.numeric_message;
  if (r.force_on_rattlers()) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "particles counted as rattlers carry force (up to %.3g, largest contact force %.3g): not a stable "
                  "state; G, B and the counts are of the network without them",
                  r.rattler_force, r.max_contact_force);
    note += (note.empty() ? "" : "; ") + std::string(buf);
  }
  if (!note.empty()) j["note"] = note;
  return j;
}

}  // namespace phigamma
