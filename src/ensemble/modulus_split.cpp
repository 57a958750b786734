#include "ensemble/modulus_split.hpp"

#include <cmath>
#include <limits>

namespace phigamma {

double change_in_G(const PathResult& path, int f) {
  const FamilyRecord& fam = path.families[f];
  if (fam.start_event < 0 || fam.start_event >= static_cast<int>(path.events.size())) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const EventRecord& e = path.events[fam.start_event];
  if (e.kind != EventKind::instability || e.family_before < 0 ||
      e.family_before >= static_cast<int>(path.families.size())) {
    return e.dG;
  }
  const std::vector<Sample>& before = path.families[e.family_before].samples;
  if (before.size() < 2 || fam.samples.empty()) return e.dG;
  // The last finite G before the fold state, and the first of the new family.
  double G_before = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = before.size() - 1; k-- > 0;) {
    if (std::isfinite(before[k].G)) {
      G_before = before[k].G;
      break;
    }
  }
  const double G_after = fam.samples.front().G;
  return std::isfinite(G_before) && std::isfinite(G_after) ? G_after - G_before : e.dG;
}

ModulusSplit split_modulus(const PathResult& path) {
  ModulusSplit out;
  double G_r = 0;
  for (std::size_t k = 0; k < path.families.size(); ++k) {
    const FamilyRecord& f = path.families[k];
    const double dG = change_in_G(path, static_cast<int>(k));
    out.jump.push_back(std::isfinite(dG) ? dG : 0.0);
    G_r += out.jump.back();
    for (const Sample& s : f.samples) {
      if (!std::isfinite(s.G)) continue;
      out.P.push_back(s.P);
      out.G.push_back(s.G);
      out.G_r.push_back(G_r);
      out.G_f.push_back(s.G - G_r);
      out.family.push_back(static_cast<int>(k));
    }
  }
  return out;
}

}  // namespace phigamma
