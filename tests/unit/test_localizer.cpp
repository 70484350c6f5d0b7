#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <opencv2/imgproc.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/terrain.hpp"
#include "hopnav/localizer/localizer.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/simulator.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/demo_dataset.hpp"
#include "support/demo_maps.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kSecond = 1000000000;

struct DemoMaps {
  const hopnav::Map& map;
  const hopnav::Map& world;
};

DemoMaps demo() { return {hopnav::test::demo_map(), hopnav::test::demo_world()}; }

using hopnav::test::demo_dataset;

// A straight flight east at 2000 m over the second date; from frame
// `jump_at` on, the UAV is `jump_m` further north than its sensors can tell.
struct Flight {
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> truth_px;
};

Flight straight_flight(int frames, int jump_at, double jump_m) {
  hopnav::CameraOptions cam;
  hopnav::FrameRenderer renderer(demo().world);
  Flight f;
  const cv::Point2d start = demo().map.pixel_to_local({250.0, 300.0});
  for (int k = 0; k < frames; ++k) {
    cv::Point2d en = start + cv::Point2d(80.0 * k, k >= jump_at ? jump_m : 0.0);
    const hopnav::CameraPose pose{en, 2000.0, hopnav::attitude_quaternion(0, 0, M_PI / 2)};
    f.frames.push_back(renderer.render(cam, pose));
    f.truth_px.push_back(demo().map.local_to_pixel(en));
  }
  return f;
}

// Feeds an attitude (level, heading east unless given) and the altitude
// around frame k (2 s apart).
void feed_sensors(hopnav::Localizer& loc, int k, double altitude_m = 2000.0,
                  const Eigen::Quaterniond& q = hopnav::attitude_quaternion(0, 0, M_PI / 2)) {
  for (int i = -5; i <= 5; ++i) {
    const std::int64_t t = k * 2 * kSecond + i * kSecond / 10 + 3000000;
    loc.feed_attitude(t, q, Eigen::Vector3d::Zero());
    loc.feed_altitude(t + 1000000, altitude_m);
  }
}

// The straight demo flight kidnapped `jump_m` north at frame `jump_at`.
constexpr int kKidnapAt = 6;
struct Kidnapping {
  std::vector<hopnav::Estimate> estimates;
  std::vector<double> error_m;  // each estimate's, from the truth
  std::map<std::string, int> counts;
  // The first frame from the kidnapping on registered within 50 m of the truth (-1: none).
  int recovered = -1;
};

// `blur_first_px`: the first frame blurred by a Gaussian of that sigma (a
// first fix that stands out less), 0 for none.
Kidnapping fly_kidnapped(const hopnav::HopConfig& config, double jump_m = 500.0, int jump_at = kKidnapAt,
                         double blur_first_px = 0.0) {
  hopnav::Localizer loc(demo().map, config);
  Flight f = straight_flight(16, jump_at, jump_m);
  if (blur_first_px > 0.0) cv::GaussianBlur(f.frames.front(), f.frames.front(), cv::Size(), blur_first_px);
  Kidnapping out;
  for (int k = 0; k < 16; ++k) {
    feed_sensors(loc, k);
    out.estimates.push_back(loc.feed_image(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]));
    const hopnav::Estimate& e = out.estimates.back();
    out.error_m.push_back(cv::norm(e.map_px - f.truth_px[static_cast<size_t>(k)]) / demo().map.px_per_m());
    if (out.recovered < 0 && k >= jump_at && e.state == hopnav::TrackState::registered && out.error_m.back() < 50.0) {
      out.recovered = k;
    }
  }
  out.counts = loc.rejected();
  return out;
}

int first_with_position(const Kidnapping& f) {
  for (size_t k = 0; k < f.estimates.size(); ++k) {
    if (f.estimates[k].has_position) return static_cast<int>(k);
  }
  return -1;
}

int frames_to_recover(const std::string& method, double jump_m) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::HopConfig method_config = config;
  method_config.localizer = hopnav::method_options(method, config.localizer);
  const Kidnapping f = fly_kidnapped(method_config, jump_m);
  const int last = f.recovered >= 0 ? f.recovered : static_cast<int>(f.estimates.size()) - 1;
  for (int k = 0; k <= last; ++k) {
    const hopnav::Estimate& e = f.estimates[static_cast<size_t>(k)];
    EXPECT_TRUE(e.accepted) << hopnav::name_of(e.reason);
    if (k == 0) {
      // The first fix's global search runs beside the tracking; the next
      // frame applies it.
      EXPECT_EQ(e.state, hopnav::TrackState::initialising);
      EXPECT_TRUE(e.global_search_running);
    } else if (k < kKidnapAt) {
      EXPECT_EQ(e.state, hopnav::TrackState::registered) << k;
      EXPECT_LT(f.error_m[static_cast<size_t>(k)], 50.0) << k;
    }
  }
  return f.recovered >= 0 ? f.recovered - kKidnapAt : 1000;
}

}  // namespace

TEST(Localizer, DemoScenarioHopBeatsOpticalFlowAlone) {
  const hopnav::Dataset& d = demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const auto hop = hopnav::run_method("hop", d, map, config, nullptr);
  const auto flow = hopnav::run_method("of_only", d, map, config, nullptr);
  std::printf("demo: hop RMSE %.1f m (%d frames, %.1f %% failures), of_only RMSE %.1f m\n", hop.rmse_m, hop.scored,
              100 * hop.failure_rate, flow.rmse_m);
  ASSERT_GT(hop.scored, 100);
  // Measured 30 m (about 20 m of it is the shift between the two dates'
  // georeferences, data/demo/README.md: 2 map px) and 307 m for optical flow alone.
  EXPECT_LT(hop.rmse_m, 45.0);
  EXPECT_GT(flow.rmse_m, 5.0 * hop.rmse_m);
}

// The fixes' covariance describes their errors on the demo flight (two
// Sentinel-2 dates; the scenario states the map's ~20 m georeference shift as
// georeference_sigma_m 14): measured 45 % inside the 1-sigma ellipse, 99 %
// inside the 95 % one, NEES 1.95 (a true Gaussian: 39 %, 95 %, 2).
TEST(Localizer, DemoFixCovarianceIsConsistentWithItsErrors) {
  const hopnav::Dataset& d = demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  const auto hop = hopnav::run_method("hop", d, map, hopnav::HopConfig::from_preset("hopnav"), nullptr);
  const hopnav::CovarianceConsistency& c = hop.covariance;
  std::printf("demo covariance: %.1f %% inside 1 sigma, %.1f %% inside 95 %%, NEES %.2f\n", 100 * c.within_1sigma,
              100 * c.within_95, c.nees_mean);
  ASSERT_GT(c.estimates, 100);
  EXPECT_GT(c.within_1sigma, 0.30);
  EXPECT_GT(c.within_95, 0.90);
  EXPECT_GT(c.nees_mean, 1.0);
  EXPECT_LT(c.nees_mean, 3.0);
  // Beyond 3 sigma (PX4's gate) and 3 map px: next to none.
  EXPECT_LT(hop.wrong_fix_rate, 0.02);
}

TEST(Localizer, GradientNccMatcherTracksTheDemoFlight) {
  const hopnav::Dataset& d = demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const auto gncc = hopnav::run_method("gncc", d, map, config, nullptr);
  const auto flow = hopnav::run_method("of_only", d, map, config, nullptr);
  std::printf("demo: gncc RMSE %.1f m (%.1f %% failures)\n", gncc.rmse_m, 100 * gncc.failure_rate);
  ASSERT_GT(gncc.scored, 100);
  // Measured 29 m with 3.4 % failures (hop: 30 m, 0 %): the same date shift.
  EXPECT_LT(gncc.rmse_m, 45.0);
  EXPECT_GT(flow.rmse_m, 5.0 * gncc.rmse_m);
  EXPECT_LT(gncc.failure_rate, 0.10);
}

// The side-by-side baseline runs through the same localiser: ORB keypoints +
// RANSAC homography as the local matcher. Its fixes are its own: a global
// search's place counts only once ORB's local match confirms it.
TEST(Localizer, FeatureMatcherTracksTheDemoFlight) {
  const hopnav::Dataset& d = demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const auto orb = hopnav::run_method("orb", d, map, config, nullptr);
  const auto flow = hopnav::run_method("of_only", d, map, config, nullptr);
  std::printf("demo: orb RMSE %.1f m (%.1f %% failures)\n", orb.rmse_m, 100 * orb.failure_rate);
  ASSERT_GT(orb.scored, 100);
  // Measured 90.2 m with 53.8 % failures (hop: 29.2 m, 0 %; optical flow
  // alone 311 m). The inline schedule had published the global searches'
  // unconfirmed places as ORB's: 32.2 m, 5.1 %.
  EXPECT_LT(orb.rmse_m, 120.0);
  EXPECT_GT(flow.rmse_m, 2.5 * orb.rmse_m);
  EXPECT_GT(orb.failure_rate, 0.3);
  EXPECT_LT(orb.failure_rate, 0.7);
}

TEST(Localizer, SameInputSameOutput) {
  const hopnav::Dataset& d = demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  hopnav::Dataset part = d;
  part.frames.resize(30);
  part.groundtruth.resize(30);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const auto a = hopnav::run_method("hop", part, map, config, nullptr);
  const auto b = hopnav::run_method("hop", part, map, config, nullptr);
  for (size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].estimate.map_px, b.frames[k].estimate.map_px);
    EXPECT_EQ(a.frames[k].estimate.md, b.frames[k].estimate.md);
  }
}

TEST(Localizer, EachFrameCarriesItsCpuTimeBesideItsWallTime) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::Localizer loc(demo().map, config);
  const Flight f = straight_flight(4, 1000, 0.0);
  for (int k = 0; k < 4; ++k) {
    feed_sensors(loc, k);
    const hopnav::Estimate e = loc.feed_image(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]);
    ASSERT_TRUE(e.accepted) << hopnav::name_of(e.reason);
    // One thread did all of it: its CPU time is real work, and no more than
    // the wall time it took. Each stage reads both clocks a few microseconds
    // apart, and under load the thread clock advances in steps: 0.06 ms over
    // was seen on a busy two-core machine, so the bound allows a quarter ms.
    constexpr double kClockSkewMs = 0.25;
    EXPECT_GT(e.times.cpu_ms, 0.1) << k;
    EXPECT_LE(e.times.cpu_ms, e.times.total_ms + kClockSkewMs) << k;
  }
}

TEST(Localizer, KidnappedUavIsFoundAgainWithinFiveFrames) {
  // 500 m: beyond the +-20 px (200 m) search square, so only re-initialisation helps.
  EXPECT_LE(frames_to_recover("hop_no_of", 500.0), 5);
  EXPECT_LE(frames_to_recover("hop", 500.0), 5);
  EXPECT_LE(frames_to_recover("hop", 100.0), 5);
}


// A jump to the kidnapped UAV's place must stand out of its search area by
// reinit_jump_min_psr: taken at a threshold just below its PSR, refused (and
// counted) just above it, the track then kept as the flow carries it.
TEST(LocalizerIntegrity, AJumpIsTakenOnlyWhenItsPeakStandsOutByTheJumpPsr) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Kidnapping taken = fly_kidnapped(config);
  ASSERT_GE(taken.recovered, 0);
  const hopnav::Estimate& jump = taken.estimates[static_cast<size_t>(taken.recovered)];
  ASSERT_EQ(jump.level, hopnav::SearchLevel::global) << "the re-initialisation's place, confirmed";
  EXPECT_GE(jump.psr, config.localizer.reinit_jump_min_psr);
  EXPECT_EQ(taken.counts.count("reinit_jump_not_distinct"), 0u);

  config.localizer.reinit_jump_min_psr = jump.psr + 0.1;
  const Kidnapping refused = fly_kidnapped(config);
  EXPECT_GE(refused.counts.at("reinit_jump_not_distinct"), 1);
  EXPECT_EQ(refused.estimates[static_cast<size_t>(taken.recovered)].resets, 0) << "no jump published";
  EXPECT_NE(refused.estimates[static_cast<size_t>(taken.recovered)].level, hopnav::SearchLevel::global);

  config.localizer.reinit_jump_min_psr = jump.psr - 0.1;
  const Kidnapping again = fly_kidnapped(config);
  EXPECT_EQ(again.recovered, taken.recovered);
}

// A first fix is a jump from nowhere and must stand out as much
// (first_fix_min_psr) to be published at once. On the demo flight, with the
// threshold just above its PSR, the track it starts runs unpublished (the
// frame reports no position) until a local fix half a window or more away
// confirms it, and from then on is the same track; flow alone, which
// registers nothing after it, and a threshold just below publish it at once.
TEST(LocalizerIntegrity, AFirstFixThatDoesNotStandOutIsPublishedOnlyOnceOtherGroundConfirmsIt) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Kidnapping taken = fly_kidnapped(config);
  const int first = first_with_position(taken);
  ASSERT_GE(first, 0);
  const hopnav::Estimate& fix = taken.estimates[static_cast<size_t>(first)];
  ASSERT_EQ(fix.level, hopnav::SearchLevel::global);
  EXPECT_GE(fix.psr, config.localizer.first_fix_min_psr);
  EXPECT_EQ(taken.counts.count("first_fix_not_distinct"), 0u);

  config.localizer.first_fix_min_psr = fix.psr + 0.1;
  config.localizer.first_fix_look_again_s = 0.0;  // other ground only (the second look: the next test)
  const Kidnapping held = fly_kidnapped(config);
  EXPECT_EQ(held.counts.at("first_fix_not_distinct"), 1);
  EXPECT_EQ(held.counts.count("first_fix_confirmed_by_second_look"), 0u);
  const hopnav::Estimate& unpublished = held.estimates[static_cast<size_t>(first)];
  EXPECT_FALSE(unpublished.has_position);
  EXPECT_EQ(unpublished.state, hopnav::TrackState::initialising);
  const int published = first_with_position(held);
  std::printf("first fix at frame %d (PSR %.2f); held, published from frame %d\n", first, fix.psr, published);
  ASSERT_GT(published, first);
  EXPECT_EQ(held.estimates[static_cast<size_t>(published)].state, hopnav::TrackState::registered);
  EXPECT_EQ(held.estimates[static_cast<size_t>(published)].level, hopnav::SearchLevel::fine) << "a local fix confirmed it";
  for (size_t k = static_cast<size_t>(published); k < held.estimates.size(); ++k) {
    EXPECT_EQ(held.estimates[k].map_px, taken.estimates[k].map_px) << "the same track, frame " << k;
  }

  // Flow alone registers nothing that could confirm it: it starts there.
  hopnav::HopConfig flow_alone = config;
  flow_alone.localizer.register_frames = false;
  const Kidnapping flown = fly_kidnapped(flow_alone);
  EXPECT_TRUE(flown.estimates[static_cast<size_t>(first)].has_position);
  EXPECT_EQ(flown.counts.count("first_fix_not_distinct"), 0u);

  config.localizer.first_fix_min_psr = fix.psr - 0.1;
  const Kidnapping again = fly_kidnapped(config);
  EXPECT_TRUE(again.estimates[static_cast<size_t>(first)].has_position);
  EXPECT_EQ(again.counts.count("first_fix_not_distinct"), 0u);
}

// A held first fix gets a second look at the whole map on a frame
// first_fix_look_again_s after it: the answer at the held track's place
// publishes the track there and then, before any fix on other ground, on
// both schedules (background: applied by the frame apply_after_s after the
// look's; inline: the look's own frame), and it is the same track as with
// the rule off. The demo flight's frames come 2 s apart.
TEST(LocalizerIntegrity, ASecondLookAtTheWholeMapPublishesAHeldFirstFixItAgreesWith) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Kidnapping taken = fly_kidnapped(config);
  const int first = first_with_position(taken);
  ASSERT_GE(first, 0);
  config.localizer.first_fix_min_psr = taken.estimates[static_cast<size_t>(first)].psr + 0.1;
  for (const char* schedule : {"background", "inline"}) {
    hopnav::HopConfig c = config;
    c.localizer.search_worker.schedule = schedule;
    const Kidnapping unheld = fly_kidnapped([&] {
      hopnav::HopConfig off = c;
      off.localizer.first_fix_min_psr = 0.0;
      return off;
    }());
    c.localizer.first_fix_look_again_s = 0.0;
    const int by_other_ground = first_with_position(fly_kidnapped(c));
    c.localizer.first_fix_look_again_s = 1.5;  // the next frame looks
    const Kidnapping looked = fly_kidnapped(c);
    const int published = first_with_position(looked);
    std::printf("%s: first fix at frame %d; published from frame %d by the second look, %d by other ground\n",
                schedule, first_with_position(unheld), published, by_other_ground);
    EXPECT_EQ(looked.counts.at("first_fix_not_distinct"), 1) << schedule;
    EXPECT_EQ(looked.counts.at("first_fix_confirmed_by_second_look"), 1) << schedule;
    EXPECT_EQ(looked.counts.count("first_fix_second_look_elsewhere"), 0u) << schedule;
    // Background: looked for by the frame after the fix, applied by the next.
    const int frames_to_look = std::string(schedule) == "background" ? 2 : 1;
    EXPECT_EQ(published, first_with_position(unheld) + frames_to_look) << schedule;
    EXPECT_LT(published, by_other_ground) << schedule;
    ASSERT_GE(published, 0);
    for (size_t k = static_cast<size_t>(published); k < looked.estimates.size(); ++k) {
      EXPECT_EQ(looked.estimates[k].map_px, unheld.estimates[k].map_px) << schedule << ", frame " << k;
    }
  }
}

// A held first fix the vehicle leaves before anything confirmed it (the UAV
// is kidnapped 500 m north on the frame after the first fix; inline, so
// that frame looks again at once): a second look whose answer stands out
// (PSR >= first_fix_min_psr) replaces the held track by its own place, which
// is published there and then; answers that do not stand out leave the
// track held and unpublished (counted as elsewhere), so nothing is ever
// published at the place the vehicle left.
TEST(LocalizerIntegrity, ASecondLookElsewhereReplacesAHeldFirstFixOnlyWhenItStandsOut) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  config.localizer.search_worker.schedule = "inline";
  config.localizer.first_fix_look_again_s = 1.5;  // the next frame looks
  config.localizer.first_fix_min_psr = 0.0;
  // A blurred first frame: its first fix is right but stands out less
  // (PSR 9.6 against the sharp frame's 12.4) than the kidnapped place will.
  constexpr double kBlurPx = 4.0;
  const Kidnapping probe = fly_kidnapped(config, 500.0, kKidnapAt, kBlurPx);
  const int first = first_with_position(probe);
  ASSERT_GE(first, 0);
  const int jump_at = first + 1;
  const Kidnapping unheld = fly_kidnapped(config, 500.0, jump_at, kBlurPx);
  ASSERT_GE(unheld.recovered, jump_at);
  const double first_psr = unheld.estimates[static_cast<size_t>(first)].psr;
  const double answer_psr = unheld.estimates[static_cast<size_t>(unheld.recovered)].psr;
  std::printf("first fix at frame %d (PSR %.2f); kidnapped at %d, found again at %d (PSR %.2f)\n", first, first_psr,
              jump_at, unheld.recovered, answer_psr);
  ASSERT_GT(answer_psr, first_psr + 0.2) << "the test needs the kidnapped place to stand out more than the first fix";

  config.localizer.first_fix_min_psr = (first_psr + answer_psr) / 2.0;
  const Kidnapping replaced = fly_kidnapped(config, 500.0, jump_at, kBlurPx);
  const int published = first_with_position(replaced);
  std::printf("threshold %.2f: published from frame %d\n", config.localizer.first_fix_min_psr, published);
  EXPECT_EQ(replaced.counts.at("first_fix_not_distinct"), 1);
  EXPECT_EQ(replaced.counts.count("first_fix_confirmed_by_second_look"), 0u);
  EXPECT_EQ(published, jump_at) << "the look on the kidnapped frame replaced the held fix";
  for (size_t k = 0; k < replaced.estimates.size(); ++k) {
    if (replaced.estimates[k].has_position) {
      EXPECT_LT(replaced.error_m[k], 50.0) << "frame " << k;
    }
  }

  config.localizer.first_fix_min_psr = answer_psr + 1.0;
  const Kidnapping held = fly_kidnapped(config, 500.0, jump_at, kBlurPx);
  const auto elsewhere = held.counts.find("first_fix_second_look_elsewhere");
  const int looks_elsewhere = elsewhere == held.counts.end() ? 0 : elsewhere->second;
  std::printf("threshold %.2f: %d looks elsewhere, published from frame %d\n", config.localizer.first_fix_min_psr,
              looks_elsewhere, first_with_position(held));
  EXPECT_GE(looks_elsewhere, 1);
  EXPECT_EQ(first_with_position(held), -1) << "the held track, 500 m from the vehicle, was never published";
  EXPECT_EQ(held.counts.count("first_fix_confirmed_by_second_look"), 0u);
  for (size_t k = 0; k < held.estimates.size(); ++k) {
    if (held.estimates[k].has_position) {
      EXPECT_LT(held.error_m[k], 50.0) << "frame " << k << " published the place left";
    }
  }
}

// Only HOG's MD is held against a jump's (reinit_jump_md_margin): with a
// margin no MD can meet, HOG's track refuses the kidnapped UAV's place, while
// CFOG's, whose right places across dates score no better than a wrong
// track's, takes it as before.
TEST(LocalizerIntegrity, OnlyHogsMdIsHeldAgainstAJump) {
  hopnav::HopConfig hog = hopnav::HopConfig::from_preset("hopnav");
  hog.localizer.matcher = "hop";
  ASSERT_GE(fly_kidnapped(hog).recovered, 0) << "HOG finds the kidnapped UAV with the default margin";
  hog.localizer.reinit_jump_md_margin = 1.0;
  const Kidnapping held = fly_kidnapped(hog);
  EXPECT_EQ(held.recovered, -1);
  EXPECT_GE(held.counts.at("reinit_not_better_than_track"), 1);

  hopnav::HopConfig cfog = hopnav::HopConfig::from_preset("hopnav");
  ASSERT_EQ(cfog.localizer.matcher, "cfog");
  const int recovered = fly_kidnapped(cfog).recovered;
  cfog.localizer.reinit_jump_md_margin = 1.0;
  const Kidnapping taken = fly_kidnapped(cfog);
  EXPECT_EQ(taken.recovered, recovered);
  EXPECT_EQ(taken.counts.count("reinit_not_better_than_track"), 0u);
}

TEST(Localizer, AfterThirtySecondsWithoutFramesTheTrackIsFoundAgainByGlobalSearch) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::Localizer loc(demo().map, config);
  const Flight f = straight_flight(23, 1000, 0.0);
  auto error_m = [&](const hopnav::Estimate& e, int k) {
    return cv::norm(e.map_px - f.truth_px[static_cast<size_t>(k)]) / demo().map.px_per_m();
  };
  for (int k = 0; k < 5; ++k) {
    feed_sensors(loc, k);
    const hopnav::Estimate e = loc.feed_image(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]);
    ASSERT_EQ(e.state, k == 0 ? hopnav::TrackState::initialising : hopnav::TrackState::registered) << k;
    EXPECT_EQ(e.resets, 0) << "the first fix is no reset";
  }
  // Frames 5..19 never come (30 s; the UAV flies 1200 m meanwhile, six
  // times the local search's reach); sensors keep coming.
  for (int k = 5; k < 23; ++k) feed_sensors(loc, k);
  for (int k = 20; k < 23; ++k) {
    const hopnav::Estimate e = loc.feed_image(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]);
    if (k == 20) {
      // The first frame after the gap asks for a global search; the next
      // frame applies it.
      EXPECT_EQ(e.state, hopnav::TrackState::lost);
      EXPECT_TRUE(e.global_search_running);
      EXPECT_EQ(e.resets, 0);
      continue;
    }
    EXPECT_EQ(e.state, hopnav::TrackState::registered) << k;
    EXPECT_LT(error_m(e, k), 50.0) << k;
    if (k == 21) {
      EXPECT_EQ(e.level, hopnav::SearchLevel::global) << "the search's place, confirmed";
    }
    // The published track jumped once: a consumer's filter resets to it.
    EXPECT_EQ(e.resets, 1) << k;
  }
  EXPECT_EQ(loc.rejected().at("frame_gap_track_lost"), 1);
}

TEST(Localizer, BadInputIsRejectedWithACountedReason) {
  auto frame_time = [](int k) { return k * 2 * kSecond + 50000000; };
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::Localizer loc(demo().map, config);
  const Flight f = straight_flight(3, 100, 0.0);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_FALSE(loc.feed_attitude(1, Eigen::Quaterniond(NAN, 0, 0, 0), zero));
  EXPECT_FALSE(loc.feed_attitude(2, Eigen::Quaterniond(1, 0, 0, 0), Eigen::Vector3d(0, NAN, 0)));
  EXPECT_FALSE(loc.feed_altitude(3, 0.0));
  EXPECT_FALSE(loc.feed_altitude(4, -10.0));
  EXPECT_FALSE(loc.feed_altitude(5, NAN));
  // No attitude or altitude around the frame: rejected, not guessed.
  EXPECT_EQ(loc.feed_image(frame_time(0), f.frames[0]).reason, hopnav::Reason::no_attitude_at_frame_time);
  feed_sensors(loc, 0);
  feed_sensors(loc, 1);
  feed_sensors(loc, 2);
  EXPECT_EQ(loc.feed_image(frame_time(0) + 1, cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))).reason,
            hopnav::Reason::frame_blank_or_saturated);
  EXPECT_EQ(loc.feed_image(frame_time(0) + 2, cv::Mat(480, 640, CV_8UC1, cv::Scalar(255))).reason,
            hopnav::Reason::frame_blank_or_saturated);
  EXPECT_EQ(loc.feed_image(frame_time(0) + 3, cv::Mat(100, 640, CV_8UC1, cv::Scalar(9))).reason,
            hopnav::Reason::frame_wrong_format);
  EXPECT_EQ(loc.feed_image(frame_time(0) + 4, cv::Mat(480, 640, CV_8UC3, cv::Scalar(9))).reason,
            hopnav::Reason::frame_wrong_format);
  const hopnav::Estimate good = loc.feed_image(frame_time(0) + 5, f.frames[0]);
  EXPECT_TRUE(good.accepted) << hopnav::name_of(good.reason);
  EXPECT_TRUE(good.global_search_running) << "the first fix's search";
  EXPECT_EQ(loc.feed_image(frame_time(0), f.frames[1]).reason, hopnav::Reason::frame_out_of_order);
  // Still usable: the next frame is registered.
  const hopnav::Estimate next = loc.feed_image(frame_time(1), f.frames[1]);
  EXPECT_EQ(next.state, hopnav::TrackState::registered);
  EXPECT_LT(cv::norm(next.map_px - f.truth_px[1]) / demo().map.px_per_m(), 50.0);
  const auto& counts = loc.rejected();
  EXPECT_EQ(counts.at("attitude_invalid"), 2);
  EXPECT_EQ(counts.at("altitude_invalid"), 3);
  EXPECT_EQ(counts.at("frame_blank_or_saturated"), 2);
  EXPECT_EQ(counts.at("frame_wrong_format"), 2);
  EXPECT_EQ(counts.at("frame_out_of_order"), 1);
  EXPECT_EQ(counts.at("no_attitude_at_frame_time"), 1);
}

// From frame 6 on, 60 % of each frame (its left part) shows a place 700 m
// north of the UAV: the local search's MD rises and is rejected, the global
// search re-finds the track's place until that fails tau_d, and then finds
// the other place, which now explains the frame better (MD 0.53 vs 0.75).
// That jump is published only from the frame whose local search confirms it.
// Inline, the frame of the global fix itself still reports the track and the
// next one confirms; in the background, the frame that applies the search's
// answer confirms it by its own local match there.
int first_jumped_frame(const std::string& schedule) {
  // The MD rise and the jump's MD margin are the HOG matcher's tests.
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  config.localizer.matcher = "hop";
  config.localizer.search_worker.schedule = schedule;
  // The heading is exact here; turned searches of the half-and-half frames
  // would only add places for the jump to go (the heading search has its own test).
  config.localizer.heading_search_deg = 0.0;
  hopnav::Localizer loc(demo().map, config);
  const Flight f = straight_flight(16, 1000, 0.0);
  const Flight other = straight_flight(16, 0, 700.0);
  constexpr double kOtherShare = 0.6;
  int first_jumped = -1;
  for (int k = 0; k < 16; ++k) {
    feed_sensors(loc, k);
    cv::Mat frame = f.frames[static_cast<size_t>(k)].clone();
    if (k >= 6) {
      const cv::Rect part(0, 0, static_cast<int>(kOtherShare * frame.cols), frame.rows);
      other.frames[static_cast<size_t>(k)](part).copyTo(frame(part));
    }
    const hopnav::Estimate e = loc.feed_image(k * 2 * kSecond + 50000000, frame);
    const double to_other_m = cv::norm(e.map_px - other.truth_px[static_cast<size_t>(k)]) / demo().map.px_per_m();
    const double to_track_m = cv::norm(e.map_px - f.truth_px[static_cast<size_t>(k)]) / demo().map.px_per_m();
    if (schedule == "inline" && e.level == hopnav::SearchLevel::global && k > 0) {
      EXPECT_LT(to_track_m, 100.0) << "frame " << k << ": an unconfirmed global fix was published";
    }
    if (first_jumped < 0 && to_other_m < 100.0) {
      first_jumped = k;
      EXPECT_EQ(e.state, hopnav::TrackState::registered) << k;
      EXPECT_EQ(e.level, schedule == "inline" ? hopnav::SearchLevel::coarse : hopnav::SearchLevel::global)
          << k << ": the jump appears with its confirmation";
      EXPECT_GE(e.resets, 1) << k;
    }
  }
  EXPECT_GE(loc.rejected().at("registration_md_rise"), 1);
  return first_jumped;
}

TEST(Localizer, AJumpIsPublishedOnlyOnceAFrameConfirmsIt) {
  EXPECT_GT(first_jumped_frame("inline"), 6) << "the scene must have made the track jump";
  EXPECT_GT(first_jumped_frame("background"), 6) << "the scene must have made the track jump";
}

// The matcher is chosen once; each reports what it measures: HOP a PSR and
// its particles, the keypoint baselines their inliers and no PSR.
TEST(Localizer, EachMatcherReportsItsOwnScores) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Flight f = straight_flight(5, 100, 0.0);
  for (const std::string matcher : {"hop", "ncc", "sift"}) {
    hopnav::HopConfig with_matcher = config;
    with_matcher.localizer.matcher = matcher;
    hopnav::Localizer loc(demo().map, with_matcher);
    int local = 0;  // frames fixed or tried by the local matcher
    for (int k = 0; k < 5; ++k) {
      feed_sensors(loc, k);
      const hopnav::Estimate e = loc.feed_image(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]);
      ASSERT_TRUE(e.accepted) << matcher << ": " << hopnav::name_of(e.reason);
      if (k == 0) {
        EXPECT_EQ(e.state, hopnav::TrackState::initialising) << "the first fix's search runs beside";
        continue;
      }
      // NCC of grey levels often fails across the demo's two dates (9 % of
      // the demo flight); its scores are what this test is about.
      if (matcher != "ncc") {
        ASSERT_EQ(e.state, hopnav::TrackState::registered) << matcher << " frame " << k;
        EXPECT_LT(cv::norm(e.map_px - f.truth_px[static_cast<size_t>(k)]) / demo().map.px_per_m(), 50.0) << matcher;
      }
      // The first fix (and a re-initialisation after NCC's failures) is the
      // global search's for every matcher: a correlation PSR.
      if (k == 1 && matcher != "ncc") {
        EXPECT_EQ(e.level, hopnav::SearchLevel::global) << matcher;
      }
      if (e.level == hopnav::SearchLevel::global) {
        EXPECT_GT(e.psr, 4.0) << matcher;
        continue;
      }
      ++local;
      if (matcher == "hop") {
        EXPECT_GT(e.psr, 0.0);
        EXPECT_GT(e.evaluated, 0);
        EXPECT_EQ(e.inliers, 0);
      } else if (matcher == "ncc") {
        EXPECT_EQ(e.level, hopnav::SearchLevel::coarse);
        EXPECT_TRUE(std::isnan(e.psr)) << e.psr;
        EXPECT_GT(e.md, 0.0);  // 1 - NCC peak
        EXPECT_LT(e.md, 2.0);
      } else {
        EXPECT_TRUE(std::isnan(e.psr)) << e.psr;
        EXPECT_GE(e.inliers, config.localizer.features.min_inliers);
        EXPECT_EQ(e.evaluated, 0);
      }
    }
    EXPECT_GE(local, matcher == "ncc" ? 1 : 3) << matcher;
  }
}

TEST(Reasons, EveryReasonHasItsOwnName) {
  std::set<std::string> names;
  for (hopnav::Reason r : hopnav::all_reasons()) {
    const std::string name = hopnav::name_of(r);
    EXPECT_FALSE(name.empty());
    EXPECT_EQ(name.find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string::npos) << name;
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
  }
  EXPECT_EQ(names.size(), static_cast<size_t>(hopnav::kReasonCount - 1));
  EXPECT_STREQ(hopnav::name_of(hopnav::Reason::none), "");
}

// map.dem: the height above the ground is the altitude input minus the
// terrain under the track. The flight is rendered 2000 m above its ground; the
// barometer reads that plus a ramp of terrain rising 20 m per km eastward.
TEST(LocalizerTerrain, HeightAboveGroundIsTheAltitudeMinusTheTerrainUnderTheTrack) {
  const hopnav::Map& map = demo().map;
  const hopnav::MapGrid tg = hopnav::terrain_grid(map.grid(), 0.05);
  cv::Mat ramp(tg.height, tg.width, CV_32F);
  auto terrain_at = [&](double east) { return 0.02 * (east - tg.origin_east); };
  for (int r = 0; r < tg.height; ++r)
    for (int c = 0; c < tg.width; ++c) ramp.at<float>(r, c) = static_cast<float>(terrain_at(tg.origin_east + (c + 0.5) / tg.px_per_m));
  auto terrain = std::make_shared<const hopnav::Terrain>(tg, ramp);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::Localizer loc(map, config, terrain);
  const Flight f = straight_flight(8, 100, 0.0);
  auto feed = [&](int k) {
    const double east = map.pixel_to_local(f.truth_px[static_cast<size_t>(k)]).x;
    feed_sensors(loc, k, 2000.0 + terrain_at(east));
  };
  feed(0);
  // Before a fix the vehicle may be anywhere: the map's mean ground.
  const hopnav::FrameMotion first = loc.motion(50000000, f.frames[0]);
  const double east0 = map.pixel_to_local(f.truth_px[0]).x;
  EXPECT_NEAR(first.altitude_m, 2000.0 + terrain_at(east0) - cv::mean(ramp)[0], 1.0);
  int registered = 0;
  for (int k = 1; k < 7; ++k) {
    feed(k);
    registered += loc.feed_image(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]).state == hopnav::TrackState::registered;
  }
  EXPECT_GE(registered, 4);
  feed(7);
  // Once tracked, the ground under the track: the true height, to the ramp's
  // change over the 160 m the vehicle moves per frame (3 m).
  const hopnav::FrameMotion tracked = loc.motion(7 * 2 * kSecond + 50000000, f.frames[7]);
  EXPECT_NEAR(tracked.altitude_m, 2000.0, 4.0);
}

// An AHRS heading 6 degrees off turns the rectified frames against the map:
// with the heading search the global search finds the turn, the fix lands on
// the truth and the frames after it are rectified turned by it.
TEST(LocalizerHeading, GlobalSearchFindsTheHeadingErrorAndCorrectsTheFramesAfterIt) {
  const hopnav::Map& map = demo().map;
  const Flight f = straight_flight(8, 100, 0.0);
  auto run = [&](double search_deg) {
    hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
    config.localizer.search_worker.schedule = "inline";
    config.localizer.heading_search_deg = search_deg;
    config.localizer.heading_search_step_deg = 3.0;
    hopnav::Localizer loc(map, config);
    const auto q = hopnav::attitude_quaternion(0, 0, M_PI / 2 + 6.0 * M_PI / 180.0);
    std::vector<double> errors;
    for (int k = 0; k < 8; ++k) {
      feed_sensors(loc, k, 2000.0, q);
      const hopnav::Estimate e = loc.feed_image(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]);
      if (e.state == hopnav::TrackState::registered) {
        errors.push_back(cv::norm(e.map_px - f.truth_px[static_cast<size_t>(k)]) / map.px_per_m());
      }
    }
    return errors;
  };
  const std::vector<double> searched = run(6.0);
  ASSERT_GE(searched.size(), 5u);
  for (double e : searched) EXPECT_LT(e, 60.0);  // 6 map px at 10 m
  const std::vector<double> unsearched = run(0.0);
  std::printf("heading 6 deg off: %zu fixes with the search (largest %.1f m), %zu without\n", searched.size(),
              *std::max_element(searched.begin(), searched.end()), unsearched.size());
  // Measured: 8 of 8 frames registered with it, none without.
  EXPECT_LE(unsearched.size(), 2u);
}

// A barometer reads the height above the take-off ground: here 20 % more than
// the vehicle's true height above the ground it flies over from frame 3 on
// (the ground rose). Frames rectified at that height are too small against
// the map; with the height search a failed local search finds the frame at
// the height it was taken from, and the frames after it take that height.
constexpr int kBaroFrames = 12;
constexpr int kBaroRiseAt = 3;
constexpr double kTrueHeightM = 2000.0, kReadHeightM = 2400.0;
// Heights up to 30 % off tried: the true one (-17 %) lies between two of
// them, -10 % and -20 %, as a height found must.
constexpr double kBaroSearchPercent = 30.0;

struct BaroFlight {
  std::vector<hopnav::Estimate> estimates;
  std::vector<double> heights_m;  // each frame's height above the ground as its motion stage rectified it
  std::vector<double> error_m;    // each estimate's distance from the truth
  std::map<std::string, int> counts;
  int counted(const char* reason) const { return counts.count(reason) ? counts.at(reason) : 0; }
};

// Appends a registered frame's estimate, the height it was rectified at and its error.
void record(BaroFlight& out, const hopnav::Estimate& e, const hopnav::FrameMotion& m, cv::Point2d truth_px) {
  out.estimates.push_back(e);
  out.heights_m.push_back(m.altitude_m);
  out.error_m.push_back(cv::norm(e.map_px - truth_px) / demo().map.px_per_m());
}

// `ahead`: each frame's motion stage runs before the previous frame is
// registered, as the pipelined stages run them.
// `schedule`: localizer.search_worker's ("inline": the height search runs on
// the frame whose local search failed); `threaded`: the searches on their
// own threads.
// `relief_drift`: localizer.flow_drift_from_heights (the preset's true);
// `flow_scale_baseline_m`: localizer's (negative: the preset's).
BaroFlight fly_baro_high(const Flight& f, double search_percent, bool ahead, const std::string& schedule = "inline",
                         bool threaded = false, bool relief_drift = true, double flow_scale_baseline_m = -1.0) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  config.localizer.flow_drift_from_heights = relief_drift;
  if (flow_scale_baseline_m >= 0.0) config.localizer.flow_scale_baseline_m = flow_scale_baseline_m;
  config.localizer.search_worker.schedule = schedule;
  config.localizer.height_search_percent = search_percent;
  // The local search's heights alone: a track lost meanwhile tries none in
  // its re-initialisation (fly_blind_baro_high's flights do).
  config.localizer.lost_track_height_percent = 0.0;
  hopnav::Localizer loc(demo().map, config);
  if (threaded) loc.start_search_thread();
  auto feed = [&](int k) { feed_sensors(loc, k, k >= kBaroRiseAt ? kReadHeightM : kTrueHeightM); };
  auto motion = [&](int k) { return loc.motion(k * 2 * kSecond + 50000000, f.frames[static_cast<size_t>(k)]); };
  BaroFlight out;
  auto register_frame = [&](const hopnav::FrameMotion& m) {
    record(out, loc.register_motion(m), m, f.truth_px[out.estimates.size()]);
  };
  if (ahead) {
    feed(0);
    hopnav::FrameMotion m = motion(0);
    for (int k = 1; k <= kBaroFrames; ++k) {
      std::optional<hopnav::FrameMotion> next;
      if (k < kBaroFrames) {
        feed(k);
        next = motion(k);
      }
      register_frame(m);
      if (next) m = *next;
    }
  } else {
    for (int k = 0; k < kBaroFrames; ++k) {
      feed(k);
      register_frame(motion(k));
    }
  }
  loc.stop_search_thread();
  out.counts = loc.rejected();
  return out;
}

// The first frame rectified at a corrected height.
int first_corrected_frame(const BaroFlight& run) {
  for (int k = kBaroRiseAt; k < kBaroFrames; ++k) {
    if (run.heights_m[static_cast<size_t>(k)] != kReadHeightM) return k;
  }
  return -1;
}

TEST(LocalizerHeight, FailedLocalSearchFindsTheHeightAboveTheGroundAndCorrectsTheFramesAfterIt) {
  const Flight f = straight_flight(kBaroFrames, 100, 0.0);
  // The frames registered after the rise, and the largest error among them.
  struct AfterRise {
    int registered = 0;
    double largest_error_m = 0.0;
  };
  const auto after_rise = [&](const BaroFlight& run) {
    AfterRise out;
    for (int k = kBaroRiseAt; k < kBaroFrames; ++k) {
      const hopnav::Estimate& e = run.estimates[static_cast<size_t>(k)];
      if (e.state != hopnav::TrackState::registered) continue;
      ++out.registered;
      out.largest_error_m = std::max(out.largest_error_m, run.error_m[static_cast<size_t>(k)]);
    }
    return out;
  };
  const BaroFlight searched = fly_baro_high(f, kBaroSearchPercent, false);
  const BaroFlight unsearched = fly_baro_high(f, 0.0, false);
  const AfterRise with = after_rise(searched), without = after_rise(unsearched);
  std::printf("baro 20 %% high: with the search %d of %d frames registered (largest error %.1f m), %d corrections, "
              "last height %.0f m; without %d registered, height %.0f m\n",
              with.registered, kBaroFrames - kBaroRiseAt, with.largest_error_m,
              searched.counted("registration_height_corrected"), searched.heights_m.back(), without.registered,
              unsearched.heights_m.back());
  EXPECT_GE(searched.counted("registration_height_corrected"), 1);
  EXPECT_GT(with.registered, without.registered + 3);
  EXPECT_LT(with.largest_error_m, 60.0);  // 6 map px at 10 m
  // Closer to the true height than the barometer by at least half the way.
  EXPECT_LT(std::abs(searched.heights_m.back() - kTrueHeightM), 0.5 * (kReadHeightM - kTrueHeightM));
  EXPECT_DOUBLE_EQ(unsearched.heights_m.back(), kReadHeightM);
  // Each failed local search is counted with the matcher's reason.
  EXPECT_GE(unsearched.counted("registration_match_weak") + unsearched.counted("registration_match_not_distinct"),
            kBaroFrames - kBaroRiseAt - 2);
}

// The same flight searched only up to 20 %: the true height (-17 %) lies
// between -20 %, the last height tried, and beyond it, so the best height is
// at the end of the range, where the minimum may lie further out. That is no
// measurement, as a peak on a search square's border is no fix: no height is
// taken (before the rule: -20 % taken, twice).
TEST(LocalizerHeight, AHeightAtTheEndOfTheRangeTriedIsNoMeasurement) {
  const Flight f = straight_flight(kBaroFrames, 100, 0.0);
  const BaroFlight short_reach = fly_baro_high(f, 20.0, false);
  std::printf("baro 20 %% high, heights tried up to 20 %%: %d corrections, last height %.0f m\n",
              short_reach.counted("registration_height_corrected"), short_reach.heights_m.back());
  EXPECT_EQ(short_reach.counted("registration_height_corrected"), 0);
  EXPECT_DOUBLE_EQ(short_reach.heights_m.back(), kReadHeightM);
}

// A height found 20 % off says the flow's steps had been scaled as far off:
// from then on a track the flow carries grows its sigma by that share of its
// distance from the fix too (in quadrature with the rest), and nothing else
// changes. Before the first height found the two runs are the same. The UAV
// is kidnapped 500 m at frame 8, after the heights were found, so that the
// flow carries the track over the frames after it.
TEST(LocalizerHeight, AHeightFoundGrowsThePredictionsSigmaByTheReliefsShareOfTheDistanceFromTheFix) {
  const Flight f = straight_flight(kBaroFrames, kBaroFrames - 4, 500.0);
  const BaroFlight with = fly_baro_high(f, kBaroSearchPercent, false, "inline", false, true);
  const BaroFlight without = fly_baro_high(f, kBaroSearchPercent, false, "inline", false, false);
  const int corrected = first_corrected_frame(with);
  ASSERT_GE(corrected, kBaroRiseAt);
  ASSERT_EQ(with.estimates.size(), without.estimates.size());
  int grown = 0;  // predicted frames whose sigma grew more with the relief's drift
  for (size_t k = 0; k < with.estimates.size(); ++k) {
    const hopnav::Estimate& a = with.estimates[k];
    const hopnav::Estimate& b = without.estimates[k];
    EXPECT_EQ(a.state, b.state) << k;
    EXPECT_EQ(a.map_px, b.map_px) << k;
    const double sigma_with = hopnav::horizontal_sigma_m(a.covariance_en_m2);
    const double sigma_without = hopnav::horizontal_sigma_m(b.covariance_en_m2);
    std::printf("frame %zu %s: sigma %.2f m with the relief's drift, %.2f m without\n", k,
                a.state == hopnav::TrackState::registered ? "registered" : "predicted", sigma_with, sigma_without);
    if (static_cast<int>(k) < corrected || a.state == hopnav::TrackState::registered) {
      EXPECT_DOUBLE_EQ(sigma_with, sigma_without) << k;
    } else {
      // The kidnapped frame itself has no flow step, so no distance flown.
      EXPECT_GE(sigma_with, sigma_without) << k;
      if (sigma_with > sigma_without) ++grown;
    }
  }
  EXPECT_GE(grown, 2);
  // Three flow steps of ~115 m: the 3 % alone adds ~10 m, the heights found
  // (10-20 % off) several times that.
  EXPECT_GT(hopnav::horizontal_sigma_m(with.estimates.back().covariance_en_m2),
            1.5 * hopnav::horizontal_sigma_m(without.estimates.back().covariance_en_m2));
}

// The flow's scale against the fixes is a share of the relief for the
// published sigma only: measured across the fixes of the barometer-high
// flight (the frames 80 m apart, every step a baseline), it moves no
// estimate and changes no fix's sigma, only the predicted frames'; with the
// relief's drift off it changes nothing.
TEST(LocalizerHeight, TheFlowsScaleAgainstTheFixesMovesNoEstimate) {
  const Flight f = straight_flight(kBaroFrames, kBaroFrames - 4, 500.0);
  const BaroFlight measured = fly_baro_high(f, kBaroSearchPercent, false, "inline", false, true, 50.0);
  const BaroFlight unmeasured = fly_baro_high(f, kBaroSearchPercent, false, "inline", false, true, 0.0);
  const BaroFlight without_drift = fly_baro_high(f, kBaroSearchPercent, false, "inline", false, false, 50.0);
  const BaroFlight without_either = fly_baro_high(f, kBaroSearchPercent, false, "inline", false, false, 0.0);
  ASSERT_EQ(measured.estimates.size(), unmeasured.estimates.size());
  int registered = 0, changed = 0;
  for (size_t k = 0; k < measured.estimates.size(); ++k) {
    const hopnav::Estimate& a = measured.estimates[k];
    const hopnav::Estimate& b = unmeasured.estimates[k];
    const double sigma_measured = hopnav::horizontal_sigma_m(a.covariance_en_m2);
    const double sigma_unmeasured = hopnav::horizontal_sigma_m(b.covariance_en_m2);
    std::printf("frame %zu %s: sigma %.2f m with the flow's shares, %.2f m without\n", k,
                hopnav::to_string(a.state).c_str(), sigma_measured, sigma_unmeasured);
    changed += sigma_measured != sigma_unmeasured;
    EXPECT_EQ(a.state, b.state) << k;
    EXPECT_EQ(a.map_px, b.map_px) << k;
    EXPECT_EQ(measured.heights_m[k], unmeasured.heights_m[k]) << k;
    EXPECT_EQ(without_drift.estimates[k].covariance_en_m2, without_either.estimates[k].covariance_en_m2) << k;
    if (a.state == hopnav::TrackState::registered) {
      ++registered;
      EXPECT_EQ(a.covariance_en_m2, b.covariance_en_m2) << k;
    }
  }
  EXPECT_GE(registered, 4);
  EXPECT_EQ(measured.counts, unmeasured.counts);
  // The predicted frames after the kidnapping are published with another
  // sigma: the fixes taken at the corrected height measured shares near 0,
  // which thin out the 20 % of the height found (measured: 25.4 -> 24.0,
  // 34.1 -> 29.8, 44.9 -> 37.3 m).
  EXPECT_GE(changed, 2);
}

// The relief's drift is told to the consumer, not to the localiser's own
// gates: it comes from the heights found, and widening the gate that admits
// the next height with it let false heights on flat ground feed each other.
TEST(LocalizerHeight, TheReliefsDriftIsPublishedButWidensNoGate) {
  hopnav::Track track;
  track.covariance_m2 = hopnav::isotropic_covariance(2.0);
  track.drift_m = 3.0;
  const double relief_drift_m = 12.0;
  EXPECT_NEAR(track.sigma_m(), std::hypot(2.0, 3.0), 1e-9);
  EXPECT_NEAR(hopnav::horizontal_sigma_m(track.published_covariance_m2(relief_drift_m)), std::sqrt(4.0 + 9.0 + 144.0), 1e-9);
}

// With the stages pipelined, a frame's motion stage runs before the previous
// frame is registered, so it may rectify with a height the registration has
// just corrected: the registration stage rectifies it again, and the
// positions are those of the stages in turn.
TEST(LocalizerHeight, CorrectionsLandOnTheNextFrameWhenTheMotionStageRunsAFrameAhead) {
  const Flight f = straight_flight(kBaroFrames, 100, 0.0);
  const BaroFlight in_turn = fly_baro_high(f, kBaroSearchPercent, false);
  const BaroFlight ahead = fly_baro_high(f, kBaroSearchPercent, true);
  ASSERT_GE(in_turn.counted("registration_height_corrected"), 1);
  EXPECT_EQ(ahead.counts, in_turn.counts);
  ASSERT_EQ(ahead.estimates.size(), in_turn.estimates.size());
  for (size_t k = 0; k < in_turn.estimates.size(); ++k) {
    EXPECT_EQ(ahead.estimates[k].state, in_turn.estimates[k].state) << k;
    EXPECT_EQ(ahead.estimates[k].map_px, in_turn.estimates[k].map_px) << k;
  }
}

// Beside the tracking (the background schedule) the frame whose local search
// failed does not wait for the four heights' matches: the next frame applies
// what they found, one frame later than the inline search, and its own
// thread gives what the deterministic replay does.
TEST(LocalizerHeight, BesideTheTrackingTheSearchLandsOnTheNextFrameAndItsThreadChangesNothing) {
  const Flight f = straight_flight(kBaroFrames, 100, 0.0);
  const BaroFlight inline_search = fly_baro_high(f, kBaroSearchPercent, false, "inline");
  const BaroFlight beside = fly_baro_high(f, kBaroSearchPercent, false, "background");
  const BaroFlight threaded = fly_baro_high(f, kBaroSearchPercent, false, "background", true);
  ASSERT_GE(beside.counted("registration_height_corrected"), 1);
  ASSERT_GE(first_corrected_frame(inline_search), kBaroRiseAt);
  EXPECT_EQ(first_corrected_frame(beside), first_corrected_frame(inline_search) + 1);
  // Closer to the true height than the barometer by at least half the way.
  EXPECT_LT(std::abs(beside.heights_m.back() - kTrueHeightM), 0.5 * (kReadHeightM - kTrueHeightM));
  // The same counts but for a thread's search not done by its frame (the
  // frames here come as fast as they are registered).
  std::map<std::string, int> threaded_counts = threaded.counts;
  threaded_counts.erase("global_search_late");
  EXPECT_EQ(threaded_counts, beside.counts);
  ASSERT_EQ(threaded.estimates.size(), beside.estimates.size());
  for (size_t k = 0; k < beside.estimates.size(); ++k) {
    EXPECT_EQ(threaded.estimates[k].state, beside.estimates[k].state) << k;
    EXPECT_EQ(threaded.estimates[k].map_px, beside.estimates[k].map_px) << k;
    EXPECT_EQ(threaded.heights_m[k], beside.heights_m[k]) << k;
  }
}

// The blind stretch the two tests below fly: the straight flight with frames 3-5
// blurred and the barometer 20 % high from frame 3 on.
constexpr int kBlindFrames = 14, kBlindTo = kBaroRiseAt + 2;

const Flight& blind_flight() {
  static const Flight f = straight_flight(kBlindFrames, 100, 0.0);
  return f;
}

BaroFlight fly_blind_baro_high(const hopnav::HopConfig& config, const std::string& label) {
  const Flight& f = blind_flight();
  hopnav::Localizer loc(demo().map, config);
  BaroFlight out;
  for (int k = 0; k < kBlindFrames; ++k) {
    feed_sensors(loc, k, k >= kBaroRiseAt ? kReadHeightM : kTrueHeightM);
    cv::Mat frame = f.frames[static_cast<size_t>(k)].clone();
    if (k >= kBaroRiseAt && k <= kBlindTo) cv::GaussianBlur(frame, frame, cv::Size(), 25.0);
    const hopnav::FrameMotion m = loc.motion(k * 2 * kSecond + 50000000, frame);
    record(out, loc.register_motion(m), m, f.truth_px[static_cast<size_t>(k)]);
    const hopnav::Estimate& e = out.estimates.back();
    std::printf("%s frame %d: %s (%s), %.1f m off, rectified at %.0f m\n", label.c_str(), k,
                hopnav::to_string(e.state).c_str(), hopnav::to_string(e.level).c_str(), out.error_m.back(),
                m.altitude_m);
  }
  out.counts = loc.rejected();
  return out;
}

// A lost track tries no heights: they would be tried in its own square,
// which a lost track's may not hold (levir-low seed 2: a lost track 29 m off
// was "fixed" 40 m off there at a sigma of 1.7 m). Here frames 3-5 are
// blurred past registering and the flow, so the track is lost, and from
// frame 3 on the barometer reads 20 % high: every frame after a lost one is
// rectified at the barometer's height, and no lost frame is followed by a
// height correction.
TEST(LocalizerHeight, ALostTrackTriesNoHeightsInItsOwnSquare) {
  for (const std::string schedule : {"inline", "background"}) {
    hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
    config.localizer.search_worker.schedule = schedule;
    config.localizer.height_search_percent = 20.0;
    config.localizer.lost_track_height_percent = 0.0;  // the re-initialisation's heights: the next test
    const BaroFlight run = fly_blind_baro_high(config, schedule);
    int lost = 0;
    for (int k = kBaroRiseAt; k + 1 < kBlindFrames; ++k) {
      if (run.estimates[static_cast<size_t>(k)].state != hopnav::TrackState::lost) continue;
      ++lost;
      EXPECT_EQ(run.heights_m[static_cast<size_t>(k) + 1], kReadHeightM) << schedule << ": frame " << k + 1;
    }
    EXPECT_GE(lost, 4) << schedule;
    EXPECT_EQ(run.counted("registration_height_corrected"), 0) << schedule;
  }
}

// The same blind stretch: the track goes lost while the barometer reads 20 %
// high, and its re-initialisation's global search at that height places
// nothing. With localizer.lost_track_height_percent (the preset's) it also
// tries the frame at other heights and finds the track again; the frames after
// it are rectified half the way (height_search_gain) to the height found,
// -20 %, and the local height searches take them the rest. Without, the track
// stays lost.
TEST(LocalizerHeight, ALostTracksReinitialisationFindsItAtTheHeightItsGroundHas) {
  struct Run {
    int found_again = -1;  // the first frame after the blind stretch registered within 50 m
    double first_other_height_m = 0.0;  // the first height after the blind stretch other than the barometer's
    double last_height_m = 0.0;
    int lost_after = 0;  // frames after the blind stretch the track was lost
  };
  const auto fly = [&](double lost_track_height_percent) {
    hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
    config.localizer.search_worker.schedule = "inline";
    config.localizer.lost_track_height_percent = lost_track_height_percent;
    const BaroFlight flown =
        fly_blind_baro_high(config, "lost-track heights " + std::to_string(static_cast<int>(lost_track_height_percent)) + " %");
    Run out;
    out.last_height_m = flown.heights_m.back();
    for (int k = kBlindTo + 1; k < kBlindFrames; ++k) {
      const hopnav::Estimate& e = flown.estimates[static_cast<size_t>(k)];
      out.lost_after += e.state == hopnav::TrackState::lost;
      if (out.found_again < 0 && e.state == hopnav::TrackState::registered &&
          flown.error_m[static_cast<size_t>(k)] < 50.0) {
        out.found_again = k;
      }
      const double height_m = flown.heights_m[static_cast<size_t>(k)];
      if (out.first_other_height_m == 0.0 && height_m != kReadHeightM) out.first_other_height_m = height_m;
    }
    return out;
  };
  const hopnav::HopConfig preset = hopnav::HopConfig::from_preset("hopnav");
  ASSERT_GT(preset.localizer.lost_track_height_percent, 0.0);
  const Run with = fly(preset.localizer.lost_track_height_percent), without = fly(0.0);
  ASSERT_GE(with.found_again, 0);
  EXPECT_LE(with.found_again, kBlindTo + 3);
  // Half the way to -20 % (2400 m as seen from 1920 m).
  const double found_m = 0.8 * kReadHeightM;
  EXPECT_NEAR(with.first_other_height_m,
              kReadHeightM - preset.localizer.height_search_gain * (kReadHeightM - found_m), 1.0);
  // Rectified within 10 % of the true height from then on.
  EXPECT_LT(std::abs(with.last_height_m - kTrueHeightM), 0.1 * kTrueHeightM);
  EXPECT_EQ(without.found_again, -1);
  EXPECT_DOUBLE_EQ(without.last_height_m, kReadHeightM);
  EXPECT_GT(without.lost_after, with.lost_after);
}

namespace {
struct BlindStretch {
  std::vector<hopnav::Estimate> estimates;
  std::vector<cv::Point2d> truth_px;
  std::map<std::string, int> counts;
  double error_m(size_t k) const {
    return cv::norm(estimates[k].map_px - truth_px[k]) / demo().map.px_per_m();
  }
};

// The straight demo flight whose frames `blurred_from`..`blurred_to` are
// blurred past registering (and past the flow): the track fails, its
// re-initialisation fails, it is lost; the frames after it are sharp again
// but for `blur_after`, if given.
BlindStretch fly_through_a_blind_stretch(bool confirm, int blurred_from, int blurred_to, int blur_after = -1) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  config.localizer.confirm_lost_fixes = confirm;
  hopnav::Localizer loc(demo().map, config);
  const int frames = blurred_to + 6;
  const Flight f = straight_flight(frames, 1000, 0.0);
  BlindStretch out;
  out.truth_px = f.truth_px;
  for (int k = 0; k < frames; ++k) {
    feed_sensors(loc, k);
    cv::Mat frame = f.frames[static_cast<size_t>(k)].clone();
    if ((k >= blurred_from && k <= blurred_to) || k == blur_after) cv::GaussianBlur(frame, frame, cv::Size(), 25.0);
    out.estimates.push_back(loc.feed_image(k * 2 * kSecond + 50000000, frame));
  }
  out.counts = loc.rejected();
  return out;
}
}  // namespace

// A lost track's prediction has drifted beyond what its search square
// holds: a fix there is held back (the lost track is published) until the
// next frame's local search confirms it, and it is not a reset.
TEST(LocalizerIntegrity, ALostTracksLocalFixIsPublishedOnlyOnceTheNextFrameConfirmsIt) {
  const BlindStretch held = fly_through_a_blind_stretch(true, 6, 10);
  const BlindStretch at_once = fly_through_a_blind_stretch(false, 6, 10);
  ASSERT_EQ(held.estimates[10].state, hopnav::TrackState::lost);  // the stretch lost the track
  // Frame 11 is sharp: its local search fixes the lost track.
  EXPECT_EQ(at_once.estimates[11].state, hopnav::TrackState::registered);
  EXPECT_EQ(held.estimates[11].state, hopnav::TrackState::lost);
  EXPECT_GT(cv::norm(held.estimates[11].map_px - at_once.estimates[11].map_px), 0.5);  // the fix is not published
  // Frame 12 confirms it: registered where the track taking fixes at once is.
  EXPECT_EQ(held.estimates[12].state, hopnav::TrackState::registered);
  EXPECT_LT(cv::norm(held.estimates[12].map_px - at_once.estimates[12].map_px), 1.0);
  EXPECT_LT(held.error_m(12), 30.0);  // 3 map px
  EXPECT_EQ(held.estimates[12].resets, held.estimates[10].resets);
  EXPECT_EQ(held.counts.count("registration_lost_fix_not_confirmed"), 0u);
}

TEST(LocalizerIntegrity, ALostTracksFixTheNextFrameDoesNotConfirmIsDropped) {
  // Frame 12 is blurred too: frame 11's fix goes unconfirmed.
  const BlindStretch f = fly_through_a_blind_stretch(true, 6, 10, 12);
  EXPECT_EQ(f.estimates[11].state, hopnav::TrackState::lost);
  EXPECT_EQ(f.estimates[12].state, hopnav::TrackState::lost);
  EXPECT_EQ(f.counts.at("registration_lost_fix_not_confirmed"), 1);
  // The lost track's sigma was kept, not the unconfirmed fix's.
  EXPECT_GT(f.estimates[12].sigma_m(), f.estimates[10].sigma_m());
  // Sharp again: fixed, confirmed, registered.
  EXPECT_EQ(f.estimates[14].state, hopnav::TrackState::registered);
  EXPECT_LT(f.error_m(14), 30.0);
}

// A frame the localiser rejects (here: no attitude sample near its time) is
// no fix, whatever state its track was in; hop-eval counted the last frame of
// every flight (its stamp after the attitude log's end) as a registered one.
// Nothing is scored before the first fix: the report says when it came, and
// a flight where none came scores nothing rather than a perfect 0 m.
TEST(Evaluator, TheFirstFixIsReportedAndAFlightWithoutOneScoresNothing) {
  hopnav::Dataset d = hopnav::test::demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  // The first ten frames lose their attitude: rejected, no fix before frame 10.
  const std::int64_t until = d.frames[10].t_ns - static_cast<std::int64_t>(2e9 * config.localizer.max_sensor_gap_s);
  hopnav::Dataset late = d;
  late.imu.erase(std::remove_if(late.imu.begin(), late.imu.end(), [&](const hopnav::ImuSample& s) { return s.t_ns < until; }),
                 late.imu.end());
  const auto on_time = hopnav::run_method("hop", d, map, config, nullptr);
  const auto delayed = hopnav::run_method("hop", late, map, config, nullptr);
  ASSERT_GE(on_time.first_fix_frame, 0);
  EXPECT_LT(on_time.first_fix_frame, 5);
  EXPECT_GE(delayed.first_fix_frame, 10);
  EXPECT_NEAR(delayed.first_fix_s,
              (d.frames[static_cast<size_t>(delayed.first_fix_frame)].t_ns - d.frames.front().t_ns) * 1e-9, 1e-6);
  EXPECT_LT(delayed.scored, on_time.scored);
  EXPECT_EQ(delayed.to_json()["first_fix_frame"].get<int>(), delayed.first_fix_frame);
  // No attitude at all: every frame rejected, no first fix.
  hopnav::Dataset blind = d;
  blind.imu.clear();
  const auto none = hopnav::run_method("hop", blind, map, config, nullptr);
  EXPECT_EQ(none.first_fix_frame, -1);
  EXPECT_EQ(none.scored, 0);
  EXPECT_TRUE(std::isnan(none.rmse_m));
  EXPECT_DOUBLE_EQ(none.failure_rate, 1.0);
  EXPECT_TRUE(nlohmann::json::parse(none.to_json().dump())["rmse_m"].is_null());  // JSON has no NaN
}

TEST(Evaluator, ARejectedFrameIsNotCountedAsAFix) {
  hopnav::Dataset d = hopnav::test::demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const auto before = hopnav::run_method("hop", d, map, config, nullptr);
  // A registered frame well into the flight loses its attitude samples.
  size_t k = 40;
  while (k < before.frames.size() && before.frames[k].estimate.state != hopnav::TrackState::registered) ++k;
  ASSERT_LT(k, before.frames.size());
  const std::int64_t t = d.frames[k].t_ns, around = static_cast<std::int64_t>(2e9 * config.localizer.max_sensor_gap_s);
  d.imu.erase(std::remove_if(d.imu.begin(), d.imu.end(),
                             [&](const hopnav::ImuSample& s) { return std::llabs(s.t_ns - t) < around; }),
              d.imu.end());
  const auto after = hopnav::run_method("hop", d, map, config, nullptr);
  const hopnav::Estimate& e = after.frames[k].estimate;
  ASSERT_FALSE(e.accepted);
  EXPECT_EQ(e.reason, hopnav::Reason::no_attitude_at_frame_time);
  EXPECT_EQ(e.state, hopnav::TrackState::registered);  // the track it reports was fixed the frame before
  int fixes = 0;
  for (const auto& f : after.frames) fixes += f.estimate.accepted && f.estimate.state == hopnav::TrackState::registered;
  EXPECT_EQ(after.registered, fixes - 1);  // the first fix is not scored
  EXPECT_EQ(after.registered, before.registered - 1);
}

TEST(Reasons, NotesAreTheCountedEventsThatRefusedNothing) {
  // hop-eval prints these as "counted", the rest as "rejected".
  EXPECT_TRUE(hopnav::is_note("registration_height_corrected"));
  EXPECT_TRUE(hopnav::is_note("first_fix_confirmed_by_second_look"));
  EXPECT_TRUE(hopnav::is_note("global_peak_vouched_by_matched_level"));
  EXPECT_FALSE(hopnav::is_note("registration_match_weak"));
  EXPECT_FALSE(hopnav::is_note("global_peak_not_verified"));
  EXPECT_FALSE(hopnav::is_note("frame_out_of_order"));
  EXPECT_FALSE(hopnav::is_note(""));
  EXPECT_FALSE(hopnav::is_note("no_such_reason"));
  int notes = 0;
  for (hopnav::Reason r : hopnav::all_reasons()) notes += hopnav::is_note(hopnav::name_of(r)) ? 1 : 0;
  EXPECT_EQ(notes, 3);
}
