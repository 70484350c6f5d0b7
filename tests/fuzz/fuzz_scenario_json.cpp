// A simulator scenario file's text (../shared/docs/evaluation.md): JSON
// parsing and the scenario's validation.
#include <nlohmann/json.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    const hopnav::Scenario s = hopnav::Scenario::from_json(j, "/nonexistent");
    (void)s.to_json().dump();
  } catch (const hopnav::Error&) {
  }
  return 0;
}
