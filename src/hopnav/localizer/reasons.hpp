#pragma once
#include <array>
#include <string>

namespace hopnav {

// Every reason the localiser counts: why a frame or sensor sample was
// rejected, or what happened to an accepted frame that is worth counting.
// Their names are what the status, metrics, flight logs and DDS messages
// carry, so a name never changes once published.
enum class Reason {
  none,  // not a reason: an accepted frame's
  // Sensor samples (rejected).
  attitude_invalid,
  attitude_out_of_order,
  altitude_invalid,
  altitude_out_of_order,
  // Frames (rejected).
  frame_wrong_format,
  frame_out_of_order,
  frame_blank_or_saturated,
  no_attitude_at_frame_time,
  no_altitude_at_frame_time,
  // Accepted frames (counted).
  registration_frame_does_not_cover_the_window,
  flow_implausible_speed,
  frame_gap_track_lost,
  registration_md_rise,
  registration_inconsistent_with_prediction,
  global_fix_weak_psr,
  reinit_not_confirmed,
  reinit_not_better_than_track,
  // A re-initialisation's jump whose peak did not stand out of its search
  // area enough (localizer.reinit_jump_min_psr): the track stands.
  reinit_jump_not_distinct,
  global_peak_not_verified,
  first_fix_not_confirmed,
  global_search_late,
  // The local search's own test refused its best place (HOG MD above tau_d,
  // a correlation peak below the matcher's minimum, too few RANSAC inliers).
  registration_match_weak,
  // A peak high enough but not distinct from the rest of the search square
  // (CFOG's PSR test).
  registration_match_not_distinct,
  // The search square around the prediction is not on the map.
  registration_search_off_map,
  // A failed local search found the frame at another height above the
  // ground (localizer.height_search_percent); the frames after it take it.
  registration_height_corrected,
  // A lost track's local fix that the next frame's local search did not
  // confirm (localizer.confirm_lost_fixes): the track went back to lost.
  registration_lost_fix_not_confirmed,
  // The local search's best place lies on the border of the square it
  // searched (CFOG): the best may lie beyond, outside the square or the map.
  registration_match_on_search_edge,
  // A first fix whose peak did not stand out of the map enough
  // (localizer.first_fix_min_psr): the track it starts is not published
  // until it registers again on other ground.
  first_fix_not_distinct,
  // A held first fix's second look (localizer.first_fix_look_again_s):
  // the whole map's answer found the held track's place, which is then
  // published, or found another place, not distinct enough to replace it.
  first_fix_confirmed_by_second_look,
  first_fix_second_look_elsewhere,
  // A global peak the map's own pixel refused that passed because the
  // matched (halved) level's match passed at the same place
  // (localizer.cfog.global_levels_agree_px); the answer still has to be
  // confirmed by the frame that applies it.
  global_peak_vouched_by_matched_level,
};

constexpr int kReasonCount = static_cast<int>(Reason::global_peak_vouched_by_matched_level) + 1;

// "frame_out_of_order" and so on; "" for Reason::none.
const char* name_of(Reason reason);
// Whether a reason is an event worth counting that refused nothing (a height
// corrected, a first fix confirmed, a global peak vouched for) rather than a
// rejected sample or frame or a refused match or fix. By name, as the counts
// are reported; false for a name that is no reason.
bool is_note(const std::string& reason_name);
// Every reason but none, in declaration order.
const std::array<Reason, kReasonCount - 1>& all_reasons();

}  // namespace hopnav
