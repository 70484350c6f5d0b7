// hop-locate: registers one north-up, map-scale frame on a georeferenced map.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "hopnav/cli/args.hpp"
#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/search/registrar.hpp"

namespace {

constexpr int kExitFixed = 0;
constexpr int kExitError = 1;
constexpr int kExitOutlier = 2;

const char* kUsage = R"(usage: hop-locate --map RASTER... --image FRAME [options]

Registers one frame (already north-up and at the map's scale) on the map and
prints the lat/lon of the frame's centre, MD, PSR and the search level that
decided. Without --near the whole map is searched (FFT correlation).

  --map RASTER...     map rasters (GeoTIFF, JP2, VRT, PNG/JPEG + world file)
  --image FRAME       the frame (any format OpenCV reads; converted to grey)
  --near LAT,LON      predicted position of the frame centre: local search
  --px-per-m K        map grid resolution (default: the config's, else finest input)
  --config FILE       options (JSON, see config/); --map overrides its rasters
  --preset NAME       paper | hopnav, when no --config is given (default hopnav)
  --json              print one JSON object instead of text
  --help

exit codes: 0 fixed, 2 rejected as outlier, 1 error (message on stderr)
)";

hopnav::LatLon near_option(const hopnav::cli::Args& args) {
  const std::string usage = "--near expects LAT,LON in degrees, got '" + args.one("near") + "'";
  std::vector<double> v;
  try {
    v = args.numbers("near", 2);
  } catch (const hopnav::Error&) {
    throw hopnav::Error(usage);
  }
  if (!(std::abs(v[0]) <= 90.0) || !(std::abs(v[1]) <= 180.0)) throw hopnav::Error(usage);
  return {v[0], v[1]};
}

// Table only what a local search can reach around the prediction.
cv::Rect search_area(const hopnav::Map& map, const hopnav::HopConfig& c, cv::Point2d top_left) {
  const int reach = std::max(c.search.coarse_side, c.search.fine_side) / 2 + c.search.coarse_step + 2;
  const cv::Rect wanted(static_cast<int>(top_left.x) - reach, static_cast<int>(top_left.y) - reach,
                        c.hog.window + 2 * reach + 1, c.hog.window + 2 * reach + 1);
  const cv::Rect area = wanted & cv::Rect(0, 0, map.width(), map.height());
  if (area.width < c.hog.window || area.height < c.hog.window) {
    throw hopnav::Error("--near lies outside the map (or too close to its edge for the window)");
  }
  return area;
}

int run(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv,
                               {"map", "image", "near", "px-per-m", "config", "preset", "json", "help"});
  if (args.has("help")) {
    std::cout << kUsage;
    return kExitFixed;
  }
  hopnav::HopConfig config = args.has("config")
                                 ? hopnav::HopConfig::load(args.one("config"))
                                 : hopnav::HopConfig::from_preset(args.one("preset", "hopnav"));
  if (args.has("map")) config.map.rasters = args.all("map");
  config.map.px_per_m = args.number("px-per-m", config.map.px_per_m);
  if (config.map.rasters.empty()) throw hopnav::Error("--map is required (see --help)");
  if (!args.has("image")) throw hopnav::Error("--image is required (see --help)");

  const std::string image_path = args.one("image");
  const cv::Mat frame = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (frame.empty()) throw hopnav::Error("cannot read image '" + image_path + "'");

  const hopnav::Map map = hopnav::build_map(config.map);
  hopnav::Registration r;
  if (args.has("near")) {
    const cv::Point2d centre = map.latlon_to_pixel(near_option(args));
    const double half = (config.hog.window - 1) / 2.0;
    hopnav::Registrar registrar(map, config,
                                search_area(map, config, {centre.x - half, centre.y - half}));
    r = registrar.locate_near(frame, centre);
  } else {
    hopnav::Registrar registrar(map, config);
    r = registrar.locate_global(frame);
  }

  const std::string status = r.fixed ? "fixed" : "outlier";
  if (args.has("json")) {
    const nlohmann::json j = {{"status", status},        {"lat", r.position.lat},
                              {"lon", r.position.lon},   {"map_x", r.centre.x},
                              {"map_y", r.centre.y},     {"md", r.md},
                              {"psr", r.psr},            {"level", hopnav::to_string(r.level)}};
    std::cout << j.dump() << "\n";
  } else {
    std::printf("status: %s\nlat: %.8f\nlon: %.8f\nmap_x: %.2f\nmap_y: %.2f\nmd: %.4f\npsr: %.3f\nlevel: %s\n",
                status.c_str(), r.position.lat, r.position.lon, r.centre.x, r.centre.y, r.md,
                r.psr, hopnav::to_string(r.level).c_str());
  }
  return r.fixed ? kExitFixed : kExitOutlier;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-locate", argc, argv, run, kExitError); }
