#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace hopnav {
class JsonReader;

// Global localisation by FFT correlation of the frame with the whole map.
struct GlobalSearchOptions {
  // What is correlated (normalised cross-correlation in every case):
  //   "grey"        grey levels;
  //   "gradient"    gradient magnitude;
  //   "orientation" gradient direction as a unit vector (gx, gy)/|g|, so
  //                 every edge counts alike whatever its contrast;
  //   "orientation2" the same with doubled angles (cos 2t, sin 2t): also blind
  //                 to contrast reversal between dates.
  // The default is the best of these on two-date LEVIR crops; the
  // measurement is in README "Global search: what is correlated".
  std::string signal = "orientation";
  double blur_sigma = 2.0;         // px, Gaussian first: detail that changes between dates
  double psr_exclusion_px = 5.0;   // PSR sidelobe excludes this radius around the peak
  // The correlation runs on the map halved this many times (each halving
  // quarters its cost), then the peak is refined at full resolution in a
  // small square. -1: as many halvings as bring the map under 2 Mpx while the
  // frame stays at least 64 px wide.
  int pyramid_levels = -1;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
