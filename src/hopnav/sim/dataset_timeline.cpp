#include "hopnav/sim/dataset_timeline.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {

void keep_first_frames(Dataset& d, size_t frames, std::int64_t sensor_margin_ns) {
  if (d.frames.size() <= frames) return;
  d.frames.resize(frames);
  const std::int64_t end = (frames == 0 ? 0 : d.frames.back().t_ns) + sensor_margin_ns;
  auto after_end = [end](const auto& s) { return s.t_ns > end; };
  d.imu.erase(std::remove_if(d.imu.begin(), d.imu.end(), after_end), d.imu.end());
  d.altitude.erase(std::remove_if(d.altitude.begin(), d.altitude.end(), after_end), d.altitude.end());
  d.groundtruth.resize(std::min(d.groundtruth.size(), frames));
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
