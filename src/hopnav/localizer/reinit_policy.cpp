#include "hopnav/localizer/reinit_policy.hpp"

namespace hopnav {

ReinitVerdict judge_reinit(const ReinitCandidate& c, const LocalizerOptions& options) {
  // A global peak far from a track the flow still holds is the likelier
  // mistake: it must match the frame clearly better than the track's place.
  const double margin = options.reinit_jump_md_margin;
  if (margin >= 0.0 && is_jump(c) && c.track_md_known && c.md > c.track_md - margin) {
    return ReinitVerdict::refused;
  }
  // A lost track's own place could not be found either; a fix near it is
  // taken, a jump must still be confirmed.
  if (options.confirm_reinit && c.can_fall_back && (!c.track_lost || is_jump(c))) return ReinitVerdict::tentative;
  return ReinitVerdict::accepted;
}

}  // namespace hopnav
