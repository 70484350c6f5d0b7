#include "hopnav/localizer/reasons.hpp"

namespace hopnav {

const char* name_of(Reason reason) {
  switch (reason) {
    case Reason::none: return "";
    case Reason::attitude_invalid: return "attitude_invalid";
    case Reason::attitude_out_of_order: return "attitude_out_of_order";
    case Reason::altitude_invalid: return "altitude_invalid";
    case Reason::altitude_out_of_order: return "altitude_out_of_order";
    case Reason::frame_wrong_format: return "frame_wrong_format";
    case Reason::frame_out_of_order: return "frame_out_of_order";
    case Reason::frame_blank_or_saturated: return "frame_blank_or_saturated";
    case Reason::no_attitude_at_frame_time: return "no_attitude_at_frame_time";
    case Reason::no_altitude_at_frame_time: return "no_altitude_at_frame_time";
    case Reason::registration_frame_does_not_cover_the_window: return "registration_frame_does_not_cover_the_window";
    case Reason::flow_implausible_speed: return "flow_implausible_speed";
    case Reason::frame_gap_track_lost: return "frame_gap_track_lost";
    case Reason::registration_md_rise: return "registration_md_rise";
    case Reason::registration_inconsistent_with_prediction: return "registration_inconsistent_with_prediction";
    case Reason::global_fix_weak_psr: return "global_fix_weak_psr";
    case Reason::reinit_not_confirmed: return "reinit_not_confirmed";
    case Reason::reinit_not_better_than_track: return "reinit_not_better_than_track";
    case Reason::reinit_jump_not_distinct: return "reinit_jump_not_distinct";
    case Reason::global_peak_not_verified: return "global_peak_not_verified";
    case Reason::first_fix_not_confirmed: return "first_fix_not_confirmed";
    case Reason::global_search_late: return "global_search_late";
    case Reason::registration_match_weak: return "registration_match_weak";
    case Reason::registration_match_not_distinct: return "registration_match_not_distinct";
    case Reason::registration_search_off_map: return "registration_search_off_map";
    case Reason::registration_height_corrected: return "registration_height_corrected";
    case Reason::registration_lost_fix_not_confirmed: return "registration_lost_fix_not_confirmed";
    case Reason::registration_match_on_search_edge: return "registration_match_on_search_edge";
    case Reason::first_fix_not_distinct: return "first_fix_not_distinct";
    case Reason::first_fix_confirmed_by_second_look: return "first_fix_confirmed_by_second_look";
    case Reason::first_fix_second_look_elsewhere: return "first_fix_second_look_elsewhere";
    case Reason::global_peak_vouched_by_matched_level: return "global_peak_vouched_by_matched_level";
  }
  return "";
}

bool is_note(const std::string& reason_name) {
  for (Reason r : {Reason::registration_height_corrected, Reason::first_fix_confirmed_by_second_look,
                   Reason::global_peak_vouched_by_matched_level}) {
    if (reason_name == name_of(r)) return true;
  }
  return false;
}

const std::array<Reason, kReasonCount - 1>& all_reasons() {
  static const std::array<Reason, kReasonCount - 1> reasons = [] {
    std::array<Reason, kReasonCount - 1> r{};
    for (int k = 1; k < kReasonCount; ++k) r[k - 1] = static_cast<Reason>(k);
    return r;
  }();
  return reasons;
}

}  // namespace hopnav
