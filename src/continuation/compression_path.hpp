// Quasistatic compression at fixed gamma with the continuation engine, through unjamming jumps.
#pragma once

#include "continuation/engine.hpp"

namespace phigamma {

/// Follow the gamma path (opt.kind must be PathKind::gamma) from `start`. A jump change can unjam
/// the packing (the new state's phi_J lies above the current phi): it is then compressed again to
/// P_rejam by the paper protocol (a second time with the soft-mode slides if that fails) and
/// followed on from there, up to 20 times; the pieces are joined
/// with append_path (the unjammed gap is a family with start_event -1). A re-jammed state beyond
/// opt.tau_end completes the path.
PathResult follow_compression(const Packing& start, const EngineOptions& opt, double P_rejam);

}  // namespace phigamma
