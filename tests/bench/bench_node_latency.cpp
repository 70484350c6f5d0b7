// hopnav-bench-latency: latency from an image's publication to the reception
// of its geo-pose, and frames lost, through a real hopnav-node process, for
// 640 x 480 and 1280 x 960 mono8 frames over shared memory and UDP, at 5 Hz,
// 30 Hz and as fast as possible. A measuring program: prints a table, asserts
// nothing. Frames are rendered from the demo map (a straight flight at 2000 m,
// 80 m/s) with IMU at 50 Hz and altitude at 20 Hz of the same sensor time.
// Halfway the UAV is kidnapped 600 m north (its sensors cannot tell), so that
// a re-initialisation's global search runs while frames keep coming: the
// frames it runs beside are reported on their own.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "hopnav/cli/args.hpp"
#include "dds/ros_endpoints.hpp"
#include "dds/qos.hpp"
#include "geographic_msgs/msg/GeoPoseWithCovarianceStampedPubSubTypes.h"
#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/statistics.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "hopnav_msgs/msg/RegistrationStatusPubSubTypes.h"
#include "mavros_msgs/msg/AltitudePubSubTypes.h"
#include "messages/dataset_messages.hpp"
#include "messages/stamp.hpp"
#include "node_config.hpp"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "support/child_process.hpp"

namespace {

using hopnav::dds::ImageWriter;
using hopnav::dds::ImuWriter;
using hopnav::dds::AltitudeWriter;
using hopnav::dds::GeoPoseReader;
using hopnav::dds::StatusReader;

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const char* kUsage = R"(usage: hopnav-bench-latency [--frames N] [--domain D] [--sizes 640,1280] [--transports shm,udp]
                            [--rates 5,30,max] [--kidnap-m M] [--frames-csv FILE] [--quick]
  --frames N      frames per run (default 150; the 5 Hz runs use N/3)
  --sizes W,...   frame widths to run (640: 640 x 480, 1280: 1280 x 960; default both)
  --transports    shm, udp or both (default both)
  --rates         5, 30, max or a list of them (default all three)
  --kidnap-m M    halfway the UAV jumps M metres north unseen (default 600; 0: no jump)
  --frames-csv F  every measured frame of every run: its latency, the node's own, state, search level
  --quick         one run: 640 x 480, shared memory, 30 Hz
)";

// Keeps the entries whose key the option lists (all of them when it is
// absent); Args::list refuses an unknown key.
template <typename T>
std::vector<T> select(const std::vector<T>& all, const std::vector<std::string>& keys, const hopnav::cli::Args& args,
                      const char* option) {
  if (!args.has(option)) return all;
  std::vector<T> kept;
  for (const auto& word : args.list(option, "", keys)) {
    kept.push_back(all[static_cast<std::size_t>(std::find(keys.begin(), keys.end(), word) - keys.begin())]);
  }
  return kept;
}

constexpr double kHeight = 2000.0, kSpeed = 80.0;       // m, m/s
// Beyond the local search's reach (200 m at 0.1 px/m), within the
// re-initialisation's radius.
constexpr double kDefaultKidnapM = 600.0;
constexpr double kImuHz = 50.0, kAltitudeHz = 20.0;
constexpr std::int64_t kNanos = 1000000000;

struct Size {
  int width, height;
  hopnav::CameraOptions camera() const {
    hopnav::CameraOptions c;  // the paper's 1280 x 960 calibration, scaled
    const double s = width / 1280.0;
    c.width = width;
    c.height = height;
    c.fx = 929.056 * s;
    c.fy = 928.078 * s;
    c.cx = 622.05 * s;
    c.cy = 435.844 * s;
    return c;
  }
};

struct Flight {
  std::vector<cv::Mat> frames;
  std::vector<std::int64_t> frame_t;
  std::vector<hopnav::ImuSample> imu;
  std::vector<hopnav::AltitudeSample> altitude;
};

// A straight eastward flight with one frame per 1/30 s of sensor time, the
// second half of it kidnap_m further north.
Flight render_flight(const hopnav::Map& world, const Size& size, int count, double kidnap_m) {
  Flight f;
  hopnav::FrameRenderer renderer(world);
  const hopnav::CameraOptions camera = size.camera();
  const cv::Point2d start = world.pixel_to_local({world.width() * 0.3, world.height() * 0.5});
  const Eigen::Quaterniond heading_east = hopnav::attitude_quaternion(0, 0, M_PI / 2);
  const double frame_dt = 1.0 / 30.0;
  const double duration = (count + 1) * frame_dt;
  for (int k = 0; k < count; ++k) {
    const double t = (k + 1) * frame_dt;
    f.frame_t.push_back(static_cast<std::int64_t>(t * kNanos));
    const double north = k > count / 2 ? kidnap_m : 0.0;
    f.frames.push_back(renderer.render(camera, {start + cv::Point2d(kSpeed * t, north), kHeight, heading_east}));
  }
  for (double t = 0; t <= duration + 0.1; t += 1.0 / kImuHz) {
    f.imu.push_back({static_cast<std::int64_t>(t * kNanos), heading_east, Eigen::Vector3d::Zero()});
  }
  for (double t = 0; t <= duration + 0.1; t += 1.0 / kAltitudeHz) {
    f.altitude.push_back({static_cast<std::int64_t>(t * kNanos), kHeight});
  }
  return f;
}

// One measured frame, as the node answered it.
struct FrameRecord {
  std::int64_t t_ns = 0;
  double latency_ms = -1.0;  // write() to the geo-pose's reception; -1: no pose
  double node_ms = -1.0;     // the status's own (arrival to publication)
  std::string state, level;
  bool searching = false;    // a global search ran beside it
  // The node's stages (its status): where a slow frame spent its time.
  double rectify_ms = -1.0, flow_ms = -1.0, search_ms = -1.0, global_ms = -1.0;
};

struct RunResult {
  std::vector<FrameRecord> frames;
  int published = 0, statuses = 0, poses = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0;
  // Frames whose own registration was a global search (first fix,
  // re-initialisation), and the frames around them: the worst latency of the
  // global ones, the p99 of all others.
  int global_frames = 0;
  double global_max_ms = 0, others_p99_ms = 0;
  // Frames registered while a background global search ran beside them.
  int searching_frames = 0;
  double searching_max_ms = 0;
  double node_p50_ms = 0;  // of it, inside the node: from the image's arrival to publication
};


RunResult run(const Flight& flight, const Size& size, const std::string& profile, double rate_hz, int frames,
              int domain) {
  // The node's configuration: the default one with this camera and transport.
  const std::string config_file = "/tmp/hopnav_bench_latency_" + std::to_string(::getpid()) + ".json";
  {
    nlohmann::json j = hopnav::read_json_file(hopnav::source_dir() + "/config/default.json");
    j["map"]["rasters"] = {hopnav::source_dir() + "/data/demo/s2_ref_2016-06-08.tif"};
    j["node"]["profiles_file"] = hopnav::source_dir() + "/config/fastdds_profiles.xml";
    j["node"]["participant_profile"] = profile;
    j["node"]["domain_id"] = domain;
    j["camera"] = size.camera().to_json();
    std::ofstream(config_file) << j.dump(2);
  }
  const hopnav::NodeConfig config = hopnav::NodeConfig::load(config_file);
  const hopnav::NodeOptions& n = config.node;
  hopnav::dds::Participant participant(n.participant("hopnav_bench"));
  std::mutex mutex;
  std::map<std::int64_t, Clock::time_point> sent;
  std::vector<double> latencies;
  std::map<std::int64_t, double> latency_of;       // by frame stamp
  std::map<std::int64_t, std::string> level_of;    // the status's search level
  std::map<std::int64_t, bool> searching_at;       // ... and whether a global search ran beside
  std::map<std::int64_t, FrameRecord> status_of;   // the status's fields, by frame stamp
  std::vector<double> node_ms;                     // the status's own latency (arrival to publication)
  int statuses = 0;
  GeoPoseReader poses(participant, hopnav::dds_topic_name("uav0", n.topics.geopose), hopnav::dds::reliable_reader_qos(),
                   [&](const geographic_msgs::msg::GeoPoseWithCovarianceStamped& m) {
                     const auto now = Clock::now();
                     std::lock_guard<std::mutex> lock(mutex);
                     const auto it = sent.find(hopnav::messages::to_nanoseconds(m.header().stamp()));
                     if (it != sent.end()) {
                       latencies.push_back(std::chrono::duration<double, std::milli>(now - it->second).count());
                       latency_of[it->first] = latencies.back();
                     }
                   });
  StatusReader status(participant, hopnav::dds_topic_name("uav0", n.topics.status), hopnav::dds::reliable_reader_qos(),
                      [&](const hopnav_msgs::msg::RegistrationStatus& m) {
                        std::lock_guard<std::mutex> lock(mutex);
                        ++statuses;
                        const std::int64_t t = hopnav::messages::to_nanoseconds(m.header().stamp());
                        level_of[t] = m.search_level();
                        searching_at[t] = m.global_search_running();
                        node_ms.push_back(m.latency_total_ms());
                        status_of[t] = {t,
                                        -1.0,
                                        m.latency_total_ms(),
                                        m.state(),
                                        m.search_level(),
                                        m.global_search_running(),
                                        m.latency_rectify_ms(),
                                        m.latency_flow_ms(),
                                        m.latency_search_ms(),
                                        m.latency_global_ms()};
                      });
  ImageWriter images(participant, hopnav::dds_topic_name("uav0", n.topics.image), hopnav::dds::sensor_data_writer_qos());
  ImuWriter imu(participant, hopnav::dds_topic_name("uav0", n.topics.imu), hopnav::dds::sensor_data_writer_qos());
  AltitudeWriter altitude(participant, hopnav::dds_topic_name("uav0", n.topics.altitude),
                          hopnav::dds::sensor_data_writer_qos());
  hopnav::test::ChildProcess node({std::string(HOPNAV_BIN_DIR) + "/hopnav-node", "--no-http", "--config", config_file, "--quiet"},
                                  "/tmp/hopnav_bench_latency_node.log");
  RunResult r;
  if (!poses.matched().wait_for(1, 30s) || !images.matched().wait_for(1, 30s) || !imu.matched().wait_for(1, 30s) ||
      !altitude.matched().wait_for(1, 30s)) {
    std::fprintf(stderr, "hopnav-bench-latency: the node never matched\n");
    return r;
  }
  // Sensors ahead of the frames, as an autopilot streams them.
  size_t next_imu = 0, next_alt = 0;
  auto sensors_until = [&](std::int64_t t) {
    for (; next_imu < flight.imu.size() && flight.imu[next_imu].t_ns <= t; ++next_imu) {
      imu.write(hopnav::messages::to_imu_message(flight.imu[next_imu], hopnav::messages::ImuFrame::enu_flu));
    }
    for (; next_alt < flight.altitude.size() && flight.altitude[next_alt].t_ns <= t; ++next_alt) {
      altitude.write(hopnav::messages::to_altitude_message(flight.altitude[next_alt]));
    }
  };
  // Frame 0 until the node answers: discovery settled, first fix (global
  // search) done; it is not measured. Then a second for late answers to
  // repeated probes, before counting starts.
  const std::int64_t lead = kNanos / 10;
  sensors_until(flight.frame_t[0] + lead);
  for (int attempt = 0; attempt < 30; ++attempt) {
    images.write(hopnav::messages::to_image_message(flight.frame_t[0], flight.frames[0], "camera"));
    std::this_thread::sleep_for(500ms);
    std::lock_guard<std::mutex> lock(mutex);
    if (statuses > 0) break;
  }
  std::this_thread::sleep_for(1s);
  {
    std::lock_guard<std::mutex> lock(mutex);
    statuses = 0;
    latencies.clear();
    latency_of.clear();
    node_ms.clear();
    status_of.clear();
  }
  const auto start = Clock::now();
  for (int k = 1; k <= frames && k < static_cast<int>(flight.frames.size()); ++k) {
    if (rate_hz > 0) std::this_thread::sleep_until(start + std::chrono::duration<double>(k / rate_hz));
    sensors_until(flight.frame_t[k] + lead);
    auto msg = hopnav::messages::to_image_message(flight.frame_t[k], flight.frames[k], "camera");
    {
      std::lock_guard<std::mutex> lock(mutex);
      sent[flight.frame_t[k]] = Clock::now();
    }
    images.write(msg);
    ++r.published;
  }
  // Every frame answered (a status each), or 3 s of silence.
  for (int last = -1, same = 0; same < 30;) {
    std::this_thread::sleep_for(100ms);
    std::lock_guard<std::mutex> lock(mutex);
    if (statuses >= r.published) break;
    same = statuses == last ? same + 1 : 0;
    last = statuses;
  }
  node.signal(SIGTERM);
  node.wait(20s);
  std::lock_guard<std::mutex> lock(mutex);
  r.statuses = statuses;
  r.poses = static_cast<int>(latencies.size());
  if (!latencies.empty()) {
    r.p50_ms = hopnav::percentile(latencies, 50);
    r.p99_ms = hopnav::percentile(latencies, 99);
    r.max_ms = *std::max_element(latencies.begin(), latencies.end());
  }
  std::vector<double> others;
  for (const auto& [t, ms] : latency_of) {
    const auto level = level_of.find(t);
    if (level != level_of.end() && level->second == "global") {
      ++r.global_frames;
      r.global_max_ms = std::max(r.global_max_ms, ms);
    } else {
      others.push_back(ms);
    }
    const auto searching = searching_at.find(t);
    if (searching != searching_at.end() && searching->second) {
      ++r.searching_frames;
      r.searching_max_ms = std::max(r.searching_max_ms, ms);
    }
  }
  if (!others.empty()) r.others_p99_ms = hopnav::percentile(others, 99);
  for (auto [t, record] : status_of) {
    const auto latency = latency_of.find(t);
    if (latency != latency_of.end()) record.latency_ms = latency->second;
    r.frames.push_back(record);
  }
  if (!node_ms.empty()) r.node_p50_ms = hopnav::percentile(node_ms, 50);
  std::remove(config_file.c_str());
  return r;
}

int bench(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv,
                               {"frames", "domain", "sizes", "transports", "rates", "kidnap-m", "frames-csv", "quick", "help"});
  if (args.has("help")) {
    std::printf("%s", kUsage);
    return 0;
  }
  const int frames = static_cast<int>(args.number("frames", 150));
  const double kidnap_m = args.number("kidnap-m", kDefaultKidnapM);
  const int domain = static_cast<int>(args.integer("domain", 90, 0, hopnav::kMaxDomainId));
  hopnav::MapOptions o;
  o.rasters = {hopnav::source_dir() + "/data/demo/s2_tgt_2016-05-29.tif"};
  o.nodata = 0.0;
  const hopnav::Map world = hopnav::build_map(o);
  std::vector<Size> sizes = {{640, 480}, {1280, 960}};
  std::vector<std::pair<std::string, std::string>> transports = {{"shared memory", "hopnav_participant"},
                                                                 {"UDP", "hopnav_participant_udp"}};
  std::vector<std::pair<std::string, double>> rates = {{"5 Hz", 5.0}, {"30 Hz", 30.0}, {"max", 0.0}};
  sizes = select(sizes, {"640", "1280"}, args, "sizes");
  transports = select(transports, {"shm", "udp"}, args, "transports");
  rates = select(rates, {"5", "30", "max"}, args, "rates");
  if (args.has("quick")) {
    sizes.resize(1);
    transports.resize(1);
    rates = {{"30 Hz", 30.0}};
  }
  std::ofstream csv;
  if (args.has("frames-csv")) {
    csv.open(args.one("frames-csv"));
    if (!csv) throw std::runtime_error("cannot write '" + args.one("frames-csv") + "'");
    csv << "size,transport,rate,t_ns,latency_ms,node_ms,state,search_level,global_search_running,"
           "rectify_ms,flow_ms,search_ms,global_ms\n";
  }
  std::printf("%-10s %-14s %-6s %9s %9s %7s %7s %9s %9s %9s %7s %11s %11s %10s %14s %12s\n", "frames",
              "transport", "rate", "published", "answered", "lost", "poses", "p50 ms", "p99 ms", "max ms", "global",
              "global max", "others p99", "searching", "searching max", "node p50 ms");
  for (const Size& size : sizes) {
    std::fprintf(stderr, "hopnav-bench-latency: rendering %d frames of %d x %d\n", frames + 1, size.width, size.height);
    const Flight flight = render_flight(world, size, frames + 1, kidnap_m);
    for (const auto& [transport, profile] : transports) {
      for (const auto& [rate_name, rate] : rates) {
        const int n = rate == 5.0 ? frames / 3 : frames;
        const RunResult r = run(flight, size, profile, rate, n, domain);
        std::printf("%4d x %-4d %-14s %-6s %9d %9d %7d %7d %9.1f %9.1f %9.1f %7d %11.1f %11.1f %10d %14.1f %12.1f\n",
                    size.width, size.height, transport.c_str(), rate_name.c_str(), r.published, r.statuses,
                    r.published - r.statuses, r.poses, r.p50_ms, r.p99_ms, r.max_ms, r.global_frames,
                    r.global_max_ms, r.others_p99_ms, r.searching_frames, r.searching_max_ms,
                    r.node_p50_ms);
        std::fflush(stdout);
        for (const FrameRecord& f : r.frames) {
          if (!csv.is_open()) break;
          csv << size.width << "x" << size.height << "," << transport << "," << rate_name << "," << f.t_ns << ","
              << f.latency_ms << "," << f.node_ms << "," << f.state << "," << f.level << "," << f.searching << ","
              << f.rectify_ms << "," << f.flow_ms << "," << f.search_ms << "," << f.global_ms << "\n";
        }
      }
    }
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hopnav-bench-latency", argc, argv, bench); }
