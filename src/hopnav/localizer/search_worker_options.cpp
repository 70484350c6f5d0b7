#include "hopnav/localizer/search_worker_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {

void SearchWorkerOptions::read(JsonReader& in) {
  schedule = in.choice("schedule", schedule, {"inline", "background"}, "global searches: inline (the frame that needs one waits for it: the paper's loop) or background (beside the tracking; applied apply_after_s later by a frame whose local search confirms it)");
  apply_after_s = in.number("apply_after_s", apply_after_s, 0.0, 60.0, "background: a search's result is applied by the first frame this much sensor time after the frame it searched (the same frame in the node and in replay); a search not finished by then makes that frame wait");
  nice = in.integer("nice", nice, 0, 19, "background: the search thread's niceness (Linux); above 0 frames come first, but other busy processes starve the search too");
  maker_nice = in.integer("maker_nice", maker_nice, 0, 19, "background: the CFOG map cache's tile maker's niceness (Linux); no frame waits for a tile, so it yields to everything by default");
}

nlohmann::json SearchWorkerOptions::to_json() const {
  return {{"schedule", schedule}, {"apply_after_s", apply_after_s}, {"nice", nice}, {"maker_nice", maker_nice}};
}

}  // namespace hopnav
