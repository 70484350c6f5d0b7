#include "hopnav/search/global_search_options.hpp"

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/search/correlation_signal.hpp"

namespace hopnav {

void GlobalSearchOptions::read(JsonReader& in) {
  signal = in.choice("signal", signal, correlation_signal_names(), "what the FFT correlation compares: grey, gradient, orientation (unit gradient vector) or orientation2 (doubled angles)");
  blur_sigma = in.number("blur_sigma", blur_sigma, 0.0, 50.0, "Gaussian before the gradients, full-resolution map px (scaled on pyramid levels)");
  psr_exclusion_px = in.number("psr_exclusion_px", psr_exclusion_px, 0.0, 1000.0, "the correlation PSR ignores this radius around the peak, px");
  pyramid_levels = in.integer("pyramid_levels", pyramid_levels, -1, 8, "halvings of map and frame before correlating; -1 = automatic (coarse map under 2 Mpx, coarse frame at least 64 px, 24 px on maps over ~12 Mpx)");
  candidates = in.integer("candidates", candidates, -1, 256, "best coarse peaks refined at full resolution on a pyramid level; -1 = automatic (32 on maps over ~12 Mpx, else 1)");
  if (candidates == 0) throw Error("config: '" + in.key_path("candidates") + "' must be -1 (automatic) or 1 to 256");
}

nlohmann::json GlobalSearchOptions::to_json() const {
  return {{"signal", signal},
          {"blur_sigma", blur_sigma},
          {"psr_exclusion_px", psr_exclusion_px},
          {"pyramid_levels", pyramid_levels},
          {"candidates", candidates}};
}

}  // namespace hopnav
