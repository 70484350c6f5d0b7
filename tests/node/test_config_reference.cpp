// docs/configuration.md's table is generated from the option structs: these
// tests fail when the document and the code differ, or a key has no meaning.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "config_reference.hpp"
#include "hopnav/core/error.hpp"
#include "node_config.hpp"
#include "support/test_data.hpp"

namespace {

TEST(ConfigurationReference, DocumentIsTheCodes) {
  const std::string doc = hopnav::test::text_of(hopnav::test::repo_path("docs/configuration.md"));
  ASSERT_FALSE(doc.empty());
  const std::string expected = hopnav::with_reference_table(doc, hopnav::configuration_reference_table());
  EXPECT_EQ(doc, expected) << "docs/configuration.md differs from the option structs: run\n"
                              "  build/bin/hopnav-config reference --update docs/configuration.md";
}

TEST(ConfigurationReference, EveryKeyOnceWithItsTypeAndMeaning) {
  const auto keys = hopnav::configuration_keys();
  std::set<std::string> seen;
  for (const auto& k : keys) {
    EXPECT_TRUE(seen.insert(k.option.key).second) << k.option.key << " twice";
    EXPECT_FALSE(k.option.meaning.empty()) << k.option.key << " has no meaning";
    EXPECT_FALSE(k.option.type.empty()) << k.option.key;
  }
  // Every section of the file, and keys of nested objects by their full path.
  for (const char* key : {"map.rasters", "hog.cell", "hog_cache.budget_mib", "search.distance_threshold",
                          "global.signal", "localizer.matcher", "localizer.tracker.lk_window_px",
                          "localizer.features.min_inliers", "camera.fx", "pipeline.max_queued_images",
                          "flight_log.fsync", "node.topics.geopose", "node.security.governance", "http.port"}) {
    EXPECT_EQ(seen.count(key), 1u) << key;
  }
  EXPECT_GT(keys.size(), 100u);
}

// The table's values are what the presets give, so the document cannot drift
// from them: the paper's HOG layout and tau_d, and the hopnav defaults.
TEST(ConfigurationReference, ValuesAreThePresets) {
  const hopnav::HopConfig hopnav = hopnav::HopConfig::from_preset("hopnav");
  const hopnav::HopConfig paper = hopnav::HopConfig::from_preset("paper");
  for (const auto& k : hopnav::configuration_keys()) {
    if (k.option.key == "hog.cell") {
      EXPECT_EQ(k.option.value, hopnav.hog.cell);
      EXPECT_EQ(k.paper, paper.hog.cell);
      EXPECT_EQ(k.paper, 32);
      EXPECT_EQ(k.option.range, "[2, 4096]");
    }
    if (k.option.key == "search.distance_threshold") {
      EXPECT_EQ(k.option.value, 0.75);
      EXPECT_EQ(k.paper, 0.75);
    }
    if (k.option.key == "localizer.reinit_radius_m") {
      EXPECT_EQ(k.option.value, hopnav.localizer.reinit_radius_m);
      EXPECT_EQ(k.paper, 0.0);
    }
    if (k.option.key == "localizer.matcher") {
      EXPECT_EQ(k.option.range, "hop, cfog, ncc, gradient_ncc, orb, sift");
      EXPECT_EQ(k.option.value, "cfog");
      EXPECT_EQ(k.paper, "hop");
    }
  }
}

TEST(ConfigurationReference, ADocumentWithoutMarkersIsAnError) {
  EXPECT_THROW(hopnav::with_reference_table("# no table here\n", "| x |\n"), hopnav::Error);
}

}  // namespace
