#include "continuation/compression_path.hpp"

#include <stdexcept>

#include "model/packing.hpp"
#include "protocols/compression.hpp"

namespace phigamma {

PathResult follow_compression(const Packing& start, const EngineOptions& opt, double P_rejam) {
  if (opt.kind != PathKind::gamma) throw std::invalid_argument("follow_compression: needs a gamma path");
  PathResult path = follow_path(start, opt);
  for (int again = 0; again < 20 && !path.completed && path.unjammed; ++again) {
    CompressionResult cr = compress_to_pressure(path.final_state, P_rejam, opt.compression());
    if (!cr.converged) {
      // FIRE can stall in the soft state just past re-jamming (7 columns of the twenty 41 x 101
      // R = 2 P_end maps stopped there): once more with the soft-mode slides, as the last jump
      // relaxation of a fixed-gamma path does, and with the trust-region rescue of failed trials.
      CompressionOptions co = opt.compression();
      co.relax.soft_mode_slides = true;
      co.trust_region_rescue = true;
      cr = compress_to_pressure(path.final_state, P_rejam, co);
    }
    if (!cr.converged) break;
    if (packing_fraction(cr.packing) >= opt.tau_end) {
      path.completed = true;
      path.message.clear();
      break;
    }
    PathResult more = follow_path(cr.packing, opt);
    path.completed = true;  // append_path keeps the state of the continuation
    path.message.clear();
    path.unjammed = false;
    append_path(path, std::move(more));
  }
  return path;
}

}  // namespace phigamma
