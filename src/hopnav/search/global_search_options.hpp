#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace hopnav {
class JsonReader;

// Global localisation by FFT correlation of the frame with the whole map.
struct GlobalSearchOptions {
  // What is correlated (normalised cross-correlation in every case; the
  // signals are those of correlation_signal.hpp).
  // Measured (hop-bench-accuracy --global, LEVIR test_1+2, map A, 60 crops of
  // B, 192 px): within 3 px / within 10 px of the georeference
  //   blur 1: grey 28/72 %, gradient 32/70 %, orientation 48/72 %, orientation2 42/73 %
  //   blur 2: grey 27/73 %, gradient 35/72 %, orientation 45/75 %, orientation2 43/72 %
  // so the default is "orientation" with blur 2 (README, "Global search").
  std::string signal = "orientation";
  double blur_sigma = 2.0;         // full-resolution map px (scaled on pyramid levels), Gaussian first: detail that changes between dates
  double psr_exclusion_px = 5.0;   // PSR sidelobe excludes this radius around the peak
  // The correlation runs on the map halved this many times (each halving
  // quarters its cost), then the peak is refined at full resolution in a
  // small square. -1: as many halvings as bring the map under 2 Mpx while the
  // frame stays at least 64 px wide.
  int pyramid_levels = -1;
  // On a pyramid level: how many of the best coarse peaks are refined at full
  // resolution (the best refined score wins). -1: 32 on maps over 8 Mpx, else
  // 1. Measured on the 250 Mpx mosaic (level 3, a 24 px coarse frame; README
  // "Large maps"): 8 candidates found 9 of 10 second-date frames, 32 found 10
  // of 10 at 0.25 s a search. On the 2 Mpx LEVIR map 32 gave the same accuracy
  // as 1 but tripled the median frame time there (44 vs 13 ms: it fails often
  // and re-initialises), hence 1 below 8 Mpx.
  int candidates = -1;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
