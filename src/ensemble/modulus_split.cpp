#include "ensemble/modulus_split.hpp"

#include <cmath>

namespace phigamma {

ModulusSplit split_modulus(const PathResult& path) {
  ModulusSplit out;
  double G_r = 0;
  for (std::size_t k = 0; k < path.families.size(); ++k) {
    const FamilyRecord& f = path.families[k];
    if (f.start_event >= 0 && f.start_event < static_cast<int>(path.events.size())) {
      const double dG = path.events[f.start_event].dG;
      if (std::isfinite(dG)) G_r += dG;
    }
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
