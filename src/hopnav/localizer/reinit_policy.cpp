#include "hopnav/localizer/reinit_policy.hpp"

#include <cmath>

namespace hopnav {

ReinitVerdict judge_reinit(const ReinitCandidate& c, const LocalizerOptions& options) {
  // A jump is the best of every place in a search area of a kilometre's
  // radius, where a local fix is the best of one square's: of that many more
  // places one stands out by chance further, so a jump's peak must stand out
  // further than a local fix's (docs/method.md, re-initialisation).
  if (options.reinit_jump_min_psr > 0.0 && is_jump(c) && std::isfinite(c.psr) &&
      c.psr < options.reinit_jump_min_psr) {
    return ReinitVerdict::indistinct;
  }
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
