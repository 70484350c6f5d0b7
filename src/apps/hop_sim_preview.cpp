// hop-sim-preview: one picture of a dataset: the map with the ground-truth
// path and a few frame footprints, above a strip of sample frames.
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hopnav/cli/args.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/frame/camera_model.hpp"
#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/trajectory.hpp"

namespace {

const char* kUsage = R"(usage: hop-sim-preview DATASET OUT.png [--footprints N] [--samples N]

Draws the dataset's map with the ground-truth path (green), N frame
footprints (yellow, default 12) and a strip of N sample frames (default 6).
)";

constexpr int kMaxWidth = 1600;

int run(int argc, char** argv) {
  if (argc < 3 || std::string(argv[1]) == "--help") {
    std::cout << kUsage;
    return argc < 3 ? 1 : 0;
  }
  const hopnav::cli::Args args(argc - 2, argv + 2, {"footprints", "samples"});
  const int footprints = static_cast<int>(args.integer("footprints", 12, 0, 10000));
  const int samples = static_cast<int>(args.integer("samples", 6, 1, 1000));
  const hopnav::Dataset d = hopnav::read_dataset(argv[1]);
  if (d.frames.empty()) throw hopnav::Error("the dataset has no frames");

  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::CameraOptions camera = hopnav::dataset_camera(d);

  const double scale = std::min(1.0, static_cast<double>(kMaxWidth) / map.width());
  cv::Mat canvas;
  cv::cvtColor(map.grey(), canvas, cv::COLOR_GRAY2BGR);
  cv::resize(canvas, canvas, cv::Size(), scale, scale, cv::INTER_AREA);
  const cv::Scalar path_colour(0, 220, 0), footprint_colour(0, 220, 255);
  std::vector<cv::Point> path;
  for (const auto& g : d.groundtruth) path.emplace_back(cv::Point2d(g.map_x_px, g.map_y_px) * scale);
  cv::polylines(canvas, path, false, path_colour, 2, cv::LINE_AA);
  const size_t step = std::max<size_t>(1, d.groundtruth.size() / static_cast<size_t>(std::max(footprints, 1)));
  for (size_t i = 0; i < d.groundtruth.size(); i += step) {
    const auto& g = d.groundtruth[i];
    const hopnav::CameraPose pose{map.pixel_to_local({g.map_x_px, g.map_y_px}), g.alt_m,
                                  hopnav::attitude_quaternion(g.roll, g.pitch, g.yaw)};
    const auto corners = hopnav::footprint(camera, pose);
    if (!corners) continue;
    std::vector<cv::Point> poly;
    for (const auto& e : *corners) poly.emplace_back(map.local_to_pixel(e) * scale);
    cv::polylines(canvas, poly, true, footprint_colour, 1, cv::LINE_AA);
    cv::line(canvas, poly[0], poly[1], footprint_colour, 3, cv::LINE_AA);  // the image's top edge
  }
  const std::string title = d.meta.value("name", std::string("dataset")) + ": " + std::to_string(d.frames.size()) +
                            " frames; green = ground truth path, yellow = footprints (thick edge = image top)";
  cv::rectangle(canvas, cv::Rect(0, 0, canvas.cols, 24), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(canvas, title, {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);

  // The strip of sample frames, evenly spread over the flight.
  const int n = std::max(1, samples);
  const int tile_w = canvas.cols / n;
  const int tile_h = tile_w * camera.height / camera.width;
  cv::Mat strip(tile_h, canvas.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int k = 0; k < n; ++k) {
    const auto& f = d.frames[static_cast<size_t>(k) * (d.frames.size() - 1) / static_cast<size_t>(std::max(n - 1, 1))];
    cv::Mat img = cv::imread(d.frame_path(f), cv::IMREAD_COLOR);
    if (img.empty()) throw hopnav::Error("cannot read frame " + d.frame_path(f));
    cv::resize(img, img, cv::Size(tile_w - 4, tile_h - 4), 0, 0, cv::INTER_AREA);
    img.copyTo(strip(cv::Rect(k * tile_w + 2, 2, img.cols, img.rows)));
    char label[64];
    std::snprintf(label, sizeof label, "t = %.1f s", (f.t_ns - d.frames.front().t_ns) * 1e-9);
    cv::putText(strip, label, {k * tile_w + 8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 255), 1,
                cv::LINE_AA);
  }
  cv::Mat out;
  cv::vconcat(canvas, strip, out);
  if (!cv::imwrite(argv[2], out)) throw hopnav::Error(std::string("cannot write ") + argv[2]);
  std::printf("%s: %d x %d\n", argv[2], out.cols, out.rows);
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-sim-preview", argc, argv, run); }
