#include "hopnav/sim/dataset_timeline.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {

void keep_first_frames(Dataset& d, size_t frames, std::int64_t sensor_margin_ns) {
  if (d.frames.size() <= frames) return;
  keep_frames(d, 0, frames, sensor_margin_ns);
}

void keep_frames(Dataset& d, size_t first, size_t count, std::int64_t sensor_margin_ns) {
  first = std::min(first, d.frames.size());
  count = std::min(count, d.frames.size() - first);
  const bool from_start = first == 0;
  const std::int64_t begin = count == 0 ? 0 : d.frames[first].t_ns - sensor_margin_ns;
  const std::int64_t end = count == 0 ? 0 : d.frames[first + count - 1].t_ns + sensor_margin_ns;
  // From the start, every sensor sample before the first frame stays.
  auto outside = [&](const auto& s) { return (!from_start && s.t_ns < begin) || s.t_ns > end; };
  d.imu.erase(std::remove_if(d.imu.begin(), d.imu.end(), outside), d.imu.end());
  d.altitude.erase(std::remove_if(d.altitude.begin(), d.altitude.end(), outside), d.altitude.end());
  // Ground truth is per frame, in the same order.
  const size_t truth_end = std::min(d.groundtruth.size(), first + count);
  const size_t truth_first = std::min(first, truth_end);
  d.groundtruth = std::vector<GroundTruthRecord>(d.groundtruth.begin() + static_cast<std::ptrdiff_t>(truth_first),
                                           d.groundtruth.begin() + static_cast<std::ptrdiff_t>(truth_end));
  d.frames = std::vector<FrameRecord>(d.frames.begin() + static_cast<std::ptrdiff_t>(first),
                                      d.frames.begin() + static_cast<std::ptrdiff_t>(first + count));
}

std::vector<TimelineEvent> dataset_timeline(const Dataset& d) {
  std::vector<TimelineEvent> events;
  events.reserve(d.imu.size() + d.altitude.size() + d.frames.size());
  for (size_t i = 0; i < d.imu.size(); ++i) events.push_back({d.imu[i].t_ns, TimelineEvent::Kind::attitude, i});
  for (size_t i = 0; i < d.altitude.size(); ++i) {
    events.push_back({d.altitude[i].t_ns, TimelineEvent::Kind::altitude, i});
  }
  for (size_t i = 0; i < d.frames.size(); ++i) events.push_back({d.frames[i].t_ns, TimelineEvent::Kind::image, i});
  // Stable: within a kind the dataset's own order stays.
  std::stable_sort(events.begin(), events.end(), [](const TimelineEvent& a, const TimelineEvent& b) {
    if (a.t_ns != b.t_ns) return a.t_ns < b.t_ns;
    return (a.kind == TimelineEvent::Kind::image) < (b.kind == TimelineEvent::Kind::image);
  });
  return events;
}

void replay_dataset(const Dataset& d, const std::function<void(PipelineInput)>& push) {
  for (const TimelineEvent& e : dataset_timeline(d)) {
    switch (e.kind) {
      case TimelineEvent::Kind::attitude: {
        const ImuSample& s = d.imu[e.index];
        push(AttitudeInput{s.t_ns, s.attitude, s.body_rates});
        break;
      }
      case TimelineEvent::Kind::altitude:
        push(AltitudeInput{d.altitude[e.index].t_ns, d.altitude[e.index].altitude_m});
        break;
      case TimelineEvent::Kind::image: {
        const FrameRecord& f = d.frames[e.index];
        cv::Mat grey = cv::imread(d.frame_path(f), cv::IMREAD_GRAYSCALE);
        if (grey.empty()) throw Error("dataset: frame " + d.frame_path(f) + " does not load");
        push(ImageInput{f.t_ns, std::move(grey), std::chrono::steady_clock::now()});
        break;
      }
    }
  }
}

}  // namespace hopnav
