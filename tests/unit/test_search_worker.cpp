// The background global search: scheduled by sensor time, the same answer on
// its own thread as on the caller's, and tracking goes on while it runs.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/localizer/localizer.hpp"
#include "hopnav/localizer/search_worker.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/demo_maps.hpp"

namespace {

constexpr std::int64_t kSecond = 1000000000;
using hopnav::test::demo_map;
using hopnav::test::demo_world;

// A straight flight east at 2000 m over the second date, one frame every 2 s;
// from frame `jump_at` on, the UAV is `jump_m` further north than its sensors
// can tell (a kidnapping: the local search's square no longer holds it).
struct Flight {
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> truth_px;
};

Flight straight_flight(int frames, int jump_at, double jump_m) {
  hopnav::FrameRenderer renderer(demo_world());
  Flight f;
  const cv::Point2d start = demo_map().pixel_to_local({250.0, 300.0});
  for (int k = 0; k < frames; ++k) {
    const cv::Point2d en = start + cv::Point2d(80.0 * k, k >= jump_at ? jump_m : 0.0);
    f.frames.push_back(renderer.render(hopnav::CameraOptions{}, {en, 2000.0, hopnav::attitude_quaternion(0, 0, M_PI / 2)}));
    f.truth_px.push_back(demo_map().local_to_pixel(en));
  }
  return f;
}

std::int64_t frame_time(int k) { return k * 2 * kSecond + 50000000; }

// `altitude_m`: what the barometer says (the frames are taken at 2000 m).
void feed_sensors(hopnav::Localizer& loc, int k, double altitude_m = 2000.0) {
  const auto q = hopnav::attitude_quaternion(0, 0, M_PI / 2);
  for (int i = -5; i <= 5; ++i) {
    const std::int64_t t = k * 2 * kSecond + i * 100000000;
    loc.feed_attitude(t, q, Eigen::Vector3d::Zero());
    loc.feed_altitude(t + 1000000, altitude_m);
  }
}

std::vector<hopnav::Estimate> fly(const hopnav::HopConfig& config, const Flight& f, bool threaded,
                                  bool warmed_up = false, double altitude_m = 2000.0) {
  hopnav::Localizer loc(demo_map(), config);
  if (threaded) loc.start_search_thread();
  if (warmed_up) loc.warm_up();
  std::vector<hopnav::Estimate> out;
  for (size_t k = 0; k < f.frames.size(); ++k) {
    feed_sensors(loc, static_cast<int>(k), altitude_m);
    out.push_back(loc.feed_image(frame_time(static_cast<int>(k)), f.frames[k]));
  }
  loc.stop_search_thread();
  return out;
}

double error_m(const hopnav::Estimate& e, const Flight& f, size_t k) {
  return cv::norm(e.map_px - f.truth_px[k]) / demo_map().px_per_m();
}

// One global search request of the first frame, as the localiser makes it,
// rectified at `height_m` (the frame is taken at 2000 m).
hopnav::GlobalSearchRequest first_frame_request(const Flight& f, std::uint64_t id, double height_m = 2000.0) {
  hopnav::GlobalSearchRequest r;
  r.id = id;
  r.t_ns = frame_time(0);
  r.frame = hopnav::rectify_frame(f.frames[0], hopnav::CameraOptions{}, hopnav::attitude_quaternion(0, 0, M_PI / 2),
                                  height_m, demo_map().px_per_m(), 208);
  return r;
}

}  // namespace

// The threaded node and the deterministic replay apply each search's answer
// at the same frame, so they publish the same positions: here through a
// first fix and a 500 m kidnapping (its re-initialisation).
TEST(SearchWorker, ThreadedSearchesGiveTheDeterministicResults) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Flight f = straight_flight(14, 6, 500.0);
  const auto replay = fly(config, f, false);
  const auto node = fly(config, f, true);
  ASSERT_EQ(replay.size(), node.size());
  int searching = 0;
  for (size_t k = 0; k < replay.size(); ++k) {
    EXPECT_EQ(replay[k].state, node[k].state) << k;
    EXPECT_EQ(replay[k].map_px, node[k].map_px) << k;
    EXPECT_EQ(replay[k].level, node[k].level) << k;
    EXPECT_EQ(replay[k].global_search_running, node[k].global_search_running) << k;
    searching += replay[k].global_search_running;
  }
  // The first fix's and the kidnapping's, each one frame (2 s > apply_after_s).
  EXPECT_GE(searching, 2);
  EXPECT_EQ(replay.back().state, hopnav::TrackState::registered);
  EXPECT_LT(error_m(replay.back(), f, replay.size() - 1), 50.0);
  EXPECT_EQ(replay.back().resets, 1) << "the kidnapping's re-initialisation";
}

// The registration thread's warm-up (its local searches run once on the map
// before the first frame) leaves the flight exactly as it was: first fix,
// tracking and the kidnapping's re-initialisation alike.
TEST(SearchWorker, AWarmUpBeforeTheFirstFrameChangesNoEstimate) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Flight f = straight_flight(14, 6, 500.0);
  const auto cold = fly(config, f, false);
  const auto warm = fly(config, f, false, true);
  ASSERT_EQ(cold.size(), warm.size());
  for (size_t k = 0; k < cold.size(); ++k) {
    EXPECT_EQ(cold[k].state, warm[k].state) << k;
    EXPECT_EQ(cold[k].map_px, warm[k].map_px) << k;
    EXPECT_EQ(cold[k].md, warm[k].md) << k;
    EXPECT_EQ(cold[k].covariance_en_m2, warm[k].covariance_en_m2) << k;
  }
  EXPECT_EQ(warm.back().state, hopnav::TrackState::registered);
}

// With a search that takes longer than the frames, the frames in between are
// tracked by the flow (they are not held back), and the answer is applied,
// moved on by that flow, by the first frame apply_after_s later.
TEST(SearchWorker, FramesAreTrackedWhileTheSearchRuns) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  config.localizer.search_worker.apply_after_s = 7.0;  // the fourth frame after the searched one
  const Flight f = straight_flight(16, 6, 500.0);
  const auto e = fly(config, f, true);
  // The first fix: requested by frame 0, applied by frame 4.
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(e[k].state, hopnav::TrackState::initialising) << k;
    EXPECT_TRUE(e[k].global_search_running) << k;
  }
  EXPECT_EQ(e[4].state, hopnav::TrackState::registered);
  EXPECT_EQ(e[4].level, hopnav::SearchLevel::global);
  EXPECT_LT(error_m(e[4], f, 4), 50.0) << "the answer for frame 0, moved on by four flow steps and confirmed";
  // The kidnapping at frame 6: three failed local searches, then the search;
  // the frames while it runs are predicted by the flow, 500 m off.
  int predicted_while_searching = 0;
  size_t recovered = 0;
  for (size_t k = 6; k < e.size(); ++k) {
    if (e[k].global_search_running && e[k].state == hopnav::TrackState::predicted) ++predicted_while_searching;
    if (!recovered && e[k].state == hopnav::TrackState::registered && error_m(e[k], f, k) < 50.0) recovered = k;
  }
  EXPECT_GE(predicted_while_searching, 3);
  ASSERT_GT(recovered, 0u) << "the kidnapped UAV was found again";
  EXPECT_EQ(e[recovered].level, hopnav::SearchLevel::global);
  EXPECT_LE(recovered, 6u + 3u + 4u);
}

// The worker on its own: a result only at its due frame, the same on the
// thread as on the caller's, late when its frame had to wait for it, and a
// cancelled request's answer never handed out.
TEST(SearchWorker, ResultsComeAtTheirFrameWhicheverThreadSearched) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const std::vector<hopnav::HogOptions> layouts = {config.hog};
  const Flight f = straight_flight(1, 100, 0.0);
  hopnav::SearchWorkerOptions options;
  options.apply_after_s = 1.0;
  auto searcher = [&] { return std::make_unique<hopnav::GlobalSearcher>(demo_map(), config, layouts); };

  hopnav::SearchWorker deterministic(searcher(), options);
  deterministic.submit(first_frame_request(f, 1));
  EXPECT_FALSE(deterministic.collect(frame_time(0)).has_value()) << "never the searched frame";
  EXPECT_FALSE(deterministic.collect(frame_time(0) + kSecond - 1).has_value()) << "not before apply_after_s";
  const auto a = deterministic.collect(frame_time(0) + kSecond);
  ASSERT_TRUE(a.has_value());
  EXPECT_FALSE(a->late);
  EXPECT_FALSE(deterministic.pending());
  ASSERT_TRUE(a->result.fixed);
  EXPECT_LT(cv::norm(a->result.position_px - f.truth_px[0]) / demo_map().px_per_m(), 50.0);

  hopnav::SearchWorker threaded(searcher(), options);
  threaded.start_thread();
  threaded.submit(first_frame_request(f, 2));
  threaded.cancel();
  EXPECT_FALSE(threaded.collect(frame_time(0) + kSecond).has_value()) << "cancelled";
  threaded.submit(first_frame_request(f, 3));
  // Asked for at once: the search cannot have finished, this frame waits.
  const auto b = threaded.collect(frame_time(0) + kSecond);
  ASSERT_TRUE(b.has_value());
  EXPECT_TRUE(b->late);
  EXPECT_EQ(b->result.id, 3u);
  EXPECT_EQ(b->result.position_px, a->result.position_px);
  EXPECT_EQ(b->result.md, a->result.md);
  threaded.stop_thread();
}

// The hook the localiser warms the map cache with: on the worker's thread,
// once per threaded search, with the result its frame then collects; never in
// the deterministic mode, where nothing runs beside the frames.
TEST(SearchWorker, TheFoundHookSeesEachThreadedResultOnTheWorkersThread) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Flight f = straight_flight(1, 100, 0.0);
  hopnav::SearchWorkerOptions options;
  options.apply_after_s = 1.0;
  struct Seen {
    std::mutex mutex;
    std::vector<std::uint64_t> ids;
    std::vector<std::thread::id> threads;
  };
  const auto hooked = [&](Seen& seen) {
    auto worker = std::make_unique<hopnav::SearchWorker>(
        std::make_unique<hopnav::GlobalSearcher>(demo_map(), config, std::vector<hopnav::HogOptions>{config.hog}),
        options);
    worker->on_found([&seen](const hopnav::GlobalSearchResult& r) {
      const std::lock_guard<std::mutex> lock(seen.mutex);
      seen.ids.push_back(r.id);
      seen.threads.push_back(std::this_thread::get_id());
    });
    return worker;
  };

  Seen inline_seen;
  auto deterministic = hooked(inline_seen);
  deterministic->submit(first_frame_request(f, 1));
  ASSERT_TRUE(deterministic->collect(frame_time(0) + kSecond).has_value());
  EXPECT_TRUE(inline_seen.ids.empty());

  Seen threaded_seen;
  auto threaded = hooked(threaded_seen);
  threaded->start_thread();
  threaded->submit(first_frame_request(f, 7));
  const auto collected = threaded->collect(frame_time(0) + kSecond);
  threaded->stop_thread();
  ASSERT_TRUE(collected.has_value());
  const std::lock_guard<std::mutex> lock(threaded_seen.mutex);
  ASSERT_EQ(threaded_seen.ids.size(), 1u);
  EXPECT_EQ(threaded_seen.ids[0], 7u);
  EXPECT_EQ(collected->result.id, 7u);
  EXPECT_NE(threaded_seen.threads[0], std::this_thread::get_id());
}

// A barometer zeroed on a hilltop says 1600 m where the ground below is 2000 m
// down: the frame rectified at 1600 m shows the ground 20 % too small and the
// global search finds no place; tried from the heights around, it finds the
// place at the height scale that undoes it (2000 / 1600 = 1.25).
TEST(GlobalSearcher, AFrameRectifiedAtTheWrongHeightIsFoundAtTheHeightScaleThatUndoesIt) {
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Flight f = straight_flight(1, 100, 0.0);
  hopnav::GlobalSearcher searcher(demo_map(), config, {config.hog});
  hopnav::GlobalSearchRequest request = first_frame_request(f, 1, 1600.0);
  const hopnav::GlobalSearchResult as_is = searcher.search(request);
  EXPECT_FALSE(as_is.fixed && cv::norm(as_is.position_px - f.truth_px[0]) / demo_map().px_per_m() < 50.0)
      << "at one height the frame is not found";
  request.scales = {1.0, 1.1, 0.9, 1.2, 0.8, 1.3, 0.7};
  const hopnav::GlobalSearchResult r = searcher.search(request);
  ASSERT_TRUE(r.fixed);
  EXPECT_NEAR(r.scale, 1.25, 0.051);
  EXPECT_LT(cv::norm(r.position_px - f.truth_px[0]) / demo_map().px_per_m(), 50.0);
}

// The same flight through the localiser: its first fix comes from the height
// trials, and the frames after it, rectified at the height found, are fixed
// by their local searches; without the trials no frame is ever placed.
TEST(SearchWorker, AFirstFixUnderAWrongBarometricHeightIsFoundAndTheHeightCorrected) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const Flight f = straight_flight(8, 100, 0.0);
  for (const std::string schedule : {"inline", "background"}) {
    SCOPED_TRACE(schedule);
    config.localizer.search_worker.schedule = schedule;
    const auto e = fly(config, f, false, false, 1600.0);
    size_t first = e.size();
    for (size_t k = 0; k < e.size() && first == e.size(); ++k) {
      if (e[k].has_position) first = k;
    }
    ASSERT_LT(first, e.size()) << "a first fix";
    EXPECT_LT(error_m(e[first], f, first), 50.0);
    int fine = 0;
    for (size_t k = first + 1; k < e.size(); ++k) {
      EXPECT_LT(error_m(e[k], f, k), 50.0) << k;
      fine += e[k].state == hopnav::TrackState::registered && e[k].level == hopnav::SearchLevel::fine;
    }
    EXPECT_GE(fine, static_cast<int>(e.size() - first) - 2) << "the local searches fix the frames at the height found";
  }

  config.localizer.first_fix_height_percent = 0.0;
  for (const auto& estimate : fly(config, f, false, false, 1600.0)) EXPECT_FALSE(estimate.has_position);
}
