#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace hopnav {
class JsonReader;

// When the localiser's global searches run and when their results count.
struct SearchWorkerOptions {
  // "inline": the frame that needs the search waits for it and uses it at
  // once (the paper's loop). "background": the search runs beside the
  // tracking (its own thread once the pipeline runs threaded) and its result
  // is applied apply_after_s of sensor time later, by the first frame from
  // then whose local search confirms it.
  std::string schedule = "background";
  // Frames are tracked by flow and local search meanwhile. The result is
  // taken by sensor time, not by when the thread finishes, so the threaded
  // node and the deterministic replay (hop-eval) apply it at the same frame
  // and give the same positions; a search that has not finished by then
  // makes that frame wait (counted: global_search_late). 0: the next frame.
  double apply_after_s = 1.0;
  // The search thread's niceness (Linux, 0-19). Above 0 the frames come
  // first and the search gets the CPU time they leave, but any other busy
  // process on the machine starves it too, and a search not done by its
  // frame holds that frame and the queue behind it (seen at 10 with a build
  // running beside the node: 7 of 20 frames dropped). 0 shares the cores
  // fairly; a dedicated companion computer can afford more.
  int nice = 0;
  // The CFOG map cache's tile maker's niceness (Linux, 0-19). No frame waits
  // for a tile (a search on ground without its tiles cubes its own cut-out,
  // equal values), so the maker can yield to everything: at the search
  // thread's 0 it took a core from the frame that confirms a global answer,
  // the moment it is handed that answer's ground (docs/node.md, latency).
  int maker_nice = 19;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
