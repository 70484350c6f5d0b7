// hopnav-replay: publishes a dataset folder (made by hop-sim, EuRoC layout)
// on a vehicle's input topics with its recorded timing, as the vehicle would.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "hopnav/cli/args.hpp"
#include "dds/ros_endpoints.hpp"
#include "dds/qos.hpp"
#include "hopnav/sim/dataset_timeline.hpp"
#include "mavros_msgs/msg/AltitudePubSubTypes.h"
#include "messages/dataset_messages.hpp"
#include "node_config.hpp"
#include "node_config_args.hpp"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "sensor_msgs/msg/NavSatFixPubSubTypes.h"
#include "stop_signal.hpp"

namespace {

using hopnav::dds::ImageWriter;
using hopnav::dds::ImuWriter;
using hopnav::dds::AltitudeWriter;
using hopnav::dds::FixWriter;
constexpr double kMinRate = 1e-3, kMaxRate = 1e4;        // times real time
constexpr std::int64_t kMaxFrames = 1000000000, kMaxLaps = 100000;
constexpr double kMaxSeconds = 3600.0;
const char* kUsage = R"(usage: hopnav-replay DATASET [--rate R|max] [--ns NAMESPACE] [--domain N] [--gps]
                     [--config FILE] [--mono] [--start K] [--frames N] [--topics LIST]
                     [--loop N] [--wait S] [--linger S] [--settle S]

Publishes the dataset's frames (sensor_msgs/Image), attitude (sensor_msgs/Imu,
ROS ENU/FLU) and altitude (mavros_msgs/Altitude) in time order on
rt/<ns>/camera/image_raw, rt/<ns>/imu/data and rt/<ns>/altitude; with --gps
also the ground truth as sensor_msgs/NavSatFix on rt/<ns>/gps/fix.
  --rate R    R times real time (default 1); max: as fast as possible
  --mono      frames as mono8 even when stored in colour
  --start K   begin at frame K (0-based; the sensors from 1 s before it)
  --frames N  stop after N frames
  --topics L  which inputs to publish, of image,imu,altitude (default all;
              e.g. image,altitude: the IMU is down)
  --loop N    fly the flight N times, each lap's stamps after the last's
              (long runs: soak and load tests)
  --wait S    wait up to S s for a subscriber of the images (default 20)
  --linger S  keep the writers S s after the last sample (default 1)
  --settle S  after matching, wait S s for the subscriber's side (default 0.5)
Topic names, namespace and domain come from --config (default
config/default.json), overridden by --ns and --domain.
)";

constexpr double kGpsSigmaM = 3.0;  // what a consumer GPS fix is good to


int run(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cout << kUsage;
    return argc < 2 ? 1 : 0;
  }
  const std::string folder = argv[1];
  const hopnav::cli::Args args(argc - 1, argv + 1,
                               {"rate", "ns", "domain", "gps", "config", "mono", "start", "frames", "topics", "loop", "wait",
                                "linger", "settle"});
  hopnav::NodeConfig config = hopnav::cli::node_config_from(args);
  hopnav::NodeOptions& n = config.node;
  const bool max_rate = args.one("rate", "1") == "max";
  const double rate = max_rate ? 0.0 : args.number("rate", 1.0, kMinRate, kMaxRate);
  const auto first_frame = static_cast<size_t>(args.integer("start", 0, 0, kMaxFrames));
  const auto max_frames = static_cast<size_t>(args.integer("frames", kMaxFrames, 1, kMaxFrames));
  const std::vector<std::string> topics = args.list("topics", "image,imu,altitude", {"image", "imu", "altitude"});
  auto publishes = [&](const char* topic) { return std::find(topics.begin(), topics.end(), topic) != topics.end(); };
  const hopnav::messages::ImuFrame imu_frame = hopnav::messages::imu_frame_from_string(n.imu_frame);

  hopnav::Dataset d = hopnav::read_dataset(folder);
  hopnav::keep_frames(d, first_frame, max_frames);
  const auto timeline = hopnav::dataset_timeline(d);

  hopnav::dds::Participant participant(n.participant("hopnav_replay"));
  const std::string& ns = n.vehicle_namespace;
  ImageWriter images(participant, hopnav::dds_topic_name(ns, n.topics.image), hopnav::dds::sensor_data_writer_qos());
  ImuWriter imu(participant, hopnav::dds_topic_name(ns, n.topics.imu), hopnav::dds::sensor_data_writer_qos());
  AltitudeWriter altitude(participant, hopnav::dds_topic_name(ns, n.topics.altitude),
                          hopnav::dds::sensor_data_writer_qos());
  std::unique_ptr<FixWriter> gps;
  if (args.has("gps")) {
    gps = std::make_unique<FixWriter>(participant, hopnav::dds_topic_name(ns, n.topics.gps),
                                      hopnav::dds::sensor_data_writer_qos());
  }
  const auto wait = std::chrono::milliseconds(static_cast<int>(1000 * args.number("wait", 20, 0, kMaxSeconds)));
  std::printf("hopnav-replay: %s, %zu frames, waiting for a subscriber of %s\n", folder.c_str(), d.frames.size(),
              hopnav::dds_topic_name(ns, n.topics.image).c_str());
  std::fflush(stdout);
  // Every input topic published must be matched, or its first samples are lost.
  if ((publishes("image") && !images.matched().wait_for(1, wait)) || (publishes("imu") && !imu.matched().wait_for(1, wait)) ||
      (publishes("altitude") && !altitude.matched().wait_for(1, wait))) {
    std::fprintf(stderr, "hopnav-replay: no subscriber within %.0f s\n", wait.count() / 1000.0);
    return 2;
  }
  // Our writers learn of the node's readers before its readers learn of our
  // writers, and best-effort samples sent in between are dropped; DDS offers
  // the writer no signal for the reader's side, so give discovery a moment.
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(1000 * args.number("settle", 0.5, 0, kMaxSeconds))));

  hopnav::cli::install_stop_signals();
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t t0 = timeline.empty() ? 0 : timeline.front().t_ns;
  const int laps = static_cast<int>(args.integer("loop", 1, 1, kMaxLaps));
  // A lap lasts the flight plus one frame interval, so stamps keep rising.
  const std::int64_t frame_interval = d.frames.size() > 1 ? d.frames[1].t_ns - d.frames[0].t_ns : 1000000000;
  const std::int64_t lap_ns = (timeline.empty() ? 0 : timeline.back().t_ns - t0) + frame_interval;
  size_t frames = 0;
  const size_t total = d.frames.size() * static_cast<size_t>(laps);
  const size_t report_every = std::max<size_t>(1, total / 10);
  for (int lap = 0; lap < laps && !hopnav::cli::stop_requested(); ++lap) {
    const std::int64_t shift = lap * lap_ns;
    size_t k_gps = 0;
    for (const hopnav::TimelineEvent& e : timeline) {
      if (hopnav::cli::stop_requested()) break;
      if (!max_rate) {
        const auto due = start + std::chrono::nanoseconds(static_cast<std::int64_t>((e.t_ns + shift - t0) / rate));
        std::this_thread::sleep_until(due);
      }
      switch (e.kind) {
        case hopnav::TimelineEvent::Kind::attitude:
          if (publishes("imu")) {
            hopnav::ImuSample sample = d.imu[e.index];
            sample.t_ns += shift;
            imu.write(hopnav::messages::to_imu_message(sample, imu_frame));
          }
          break;
        case hopnav::TimelineEvent::Kind::altitude:
          if (publishes("altitude")) {
            hopnav::AltitudeSample sample = d.altitude[e.index];
            sample.t_ns += shift;
            altitude.write(hopnav::messages::to_altitude_message(sample));
          }
          break;
        case hopnav::TimelineEvent::Kind::image: {
          const hopnav::FrameRecord& f = d.frames[e.index];
          if (!publishes("image")) break;
          const cv::Mat image =
              cv::imread(d.frame_path(f), args.has("mono") ? cv::IMREAD_GRAYSCALE : cv::IMREAD_UNCHANGED);
          if (image.empty()) throw hopnav::Error("replay: frame " + d.frame_path(f) + " does not load");
          images.write(hopnav::messages::to_image_message(f.t_ns + shift, image, "camera"));
          // The ground truth of this frame, as a GPS would give it.
          while (gps && k_gps < d.groundtruth.size() && d.groundtruth[k_gps].t_ns <= f.t_ns) {
            hopnav::GroundTruthRecord truth = d.groundtruth[k_gps++];
            truth.t_ns += shift;
            gps->write(hopnav::messages::to_gps_message(truth, kGpsSigmaM));
          }
          if (++frames % report_every == 0) {
            std::printf("hopnav-replay: %zu / %zu frames\n", frames, total);
            std::fflush(stdout);
          }
          break;
        }
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("hopnav-replay: published %zu frames in %.1f s\n", frames, seconds);
  // Best-effort samples still in the transport when the writers go are lost.
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(1000 * args.number("linger", 1, 0, kMaxSeconds))));
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hopnav-replay", argc, argv, run); }
