#pragma once

#include <limits>

#include "hopnav/localizer/localizer_options.hpp"

namespace hopnav {

// What becomes of a global fix found while re-initialising a track.
enum class ReinitVerdict {
  refused,    // a jump that does not explain the frame clearly better than the track: keep the track
  indistinct,  // a jump whose peak does not stand out of its search area enough: keep the track
  tentative,  // stands only if the next frame's local search confirms it
  accepted,   // taken at once (nothing to fall back to, or confirmation off)
};

struct ReinitCandidate {
  double distance_px = 0.0;  // from the track's predicted place
  double reach_px = 0.0;     // the local search's reach around the track (or its 3 sigmas)
  double md = 1.0;           // the global fix's
  // Its peak-to-sidelobe ratio (the verifying match's, or the correlation's);
  // NaN: the search gave none.
  double psr = std::numeric_limits<double>::quiet_NaN();
  bool track_md_known = false;  // this frame's local search ran around the track, on the same MD scale
  double track_md = 1.0;        // the best MD it found there (fix or not)
  bool can_fall_back = false;   // the flow held the track since its last fix
  bool track_lost = false;      // global searches had failed: no local search ran
};

// A fix beyond the reach is a jump; nearer, it re-finds the track's own place.
inline bool is_jump(const ReinitCandidate& c) { return c.distance_px > c.reach_px; }

// Decided by options.confirm_reinit, reinit_jump_min_psr and reinit_jump_md_margin.
ReinitVerdict judge_reinit(const ReinitCandidate& c, const LocalizerOptions& options);

}  // namespace hopnav
