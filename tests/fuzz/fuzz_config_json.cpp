// A node configuration file's text: JSON parsing and every component's
// option reading and validation (presets, ranges, choices, unknown keys).
#include <nlohmann/json.hpp>

#include "hopnav/core/error.hpp"
#include "node_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  try {
    const hopnav::NodeConfig c = hopnav::NodeConfig::from_json(j, "/nonexistent");
    (void)c.to_json().dump();
  } catch (const hopnav::Error&) {
  }
  return 0;
}
