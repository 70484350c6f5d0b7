#include "hopnav/geo/map_ingest.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <sstream>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_cache.hpp"
#include "hopnav/geo/output_file.hpp"
#include "hopnav/geo/strip_remapper.hpp"
#include "hopnav/geo/strip_warper.hpp"
#include "hopnav/geo/terrain_io.hpp"
#include "hopnav/search/map_pyramid.hpp"

namespace hopnav {
namespace {

// Warp buffers of one strip (every band of one input in 32-bit floats):
// what bounds the ingestion's memory besides GDAL's block cache.
constexpr double kStripBytes = 64.0 * 1024 * 1024;
// GDAL's block cache while ingesting (its default is 5 % of the RAM).
constexpr GIntBig kGdalCacheBytes = 256LL * 1024 * 1024;
// Percentiles of the linear stretch that brings >8-bit inputs to 8 bits:
// robust to a few saturated or dark outliers.
constexpr double kStretchLowPercent = 0.5;
constexpr double kStretchHighPercent = 99.5;
// The percentiles are found in a histogram of this many bins, then exactly
// among the values of their bins.
constexpr int kHistogramBins = 1 << 16;
// A JSON header is rewritten at the end (coverage, time) into this much room
// beyond its first version.
constexpr size_t kHeaderRoom = 1024;

// GDAL's block cache bounded while one of these lives.
class BoundedGdalCache {
 public:
  BoundedGdalCache() : before_(GDALGetCacheMax64()) {
    if (before_ > kGdalCacheBytes) GDALSetCacheMax64(kGdalCacheBytes);
  }
  ~BoundedGdalCache() { GDALSetCacheMax64(before_); }
  BoundedGdalCache(const BoundedGdalCache&) = delete;
  BoundedGdalCache& operator=(const BoundedGdalCache&) = delete;

 private:
  GIntBig before_;
};

// Whether a box of local metres reaches the grid (a strip of the map).
bool reaches(const Bounds& local_metres, const MapGrid& g) {
  const Bounds grid{g.origin_east, g.origin_east + g.width / g.px_per_m, g.origin_north - g.height / g.px_per_m,
                    g.origin_north};
  return local_metres.min_x <= grid.max_x && local_metres.max_x >= grid.min_x && local_metres.min_y <= grid.max_y &&
         local_metres.max_y >= grid.min_y;
}

struct Strip {
  int first_row = 0;
  MapGrid grid;  // the strip's rows of the map grid
};

// The exact low and high percentiles of the valid grey values, read back
// strip by strip: a histogram finds each one's bin, a second pass its value
// among that bin's values.
class StretchFinder {
 public:
  StretchFinder(double lo, double hi, long long count) : lo_(lo), hi_(hi), count_(count), bins_(kHistogramBins, 0) {}
  int bin_of(float v) const {
    if (!(hi_ > lo_)) return 0;
    const double b = (static_cast<double>(v) - lo_) / (hi_ - lo_) * kHistogramBins;
    return std::clamp(static_cast<int>(b), 0, kHistogramBins - 1);
  }
  void count(float v) { ++bins_[static_cast<size_t>(bin_of(v))]; }
  // The rank (0-based, as nth_element) of a percentile, its bin and the rank within it.
  struct Target {
    long long rank = 0;
    int bin = 0;
    long long within = 0;
    std::vector<float> values;
  };
  Target target(double percent) const {
    Target t;
    t.rank = static_cast<long long>(percent / 100.0 * static_cast<double>(count_ - 1));
    long long before = 0;
    for (int b = 0; b < kHistogramBins; ++b) {
      if (before + bins_[static_cast<size_t>(b)] > t.rank) {
        t.bin = b;
        t.within = t.rank - before;
        return t;
      }
      before += bins_[static_cast<size_t>(b)];
    }
    t.bin = kHistogramBins - 1;
    return t;
  }
  static double value_of(Target& t) {
    std::nth_element(t.values.begin(), t.values.begin() + t.within, t.values.end());
    return t.values[static_cast<size_t>(t.within)];
  }

 private:
  double lo_, hi_;
  long long count_;
  std::vector<long long> bins_;
};

// The map's halvings for the global search, each made strip by strip from
// the one before it as the file holds it (map_pyramid.hpp: the strips equal
// the whole image halved at once).
void write_levels(OutputFile& out, const MapFileLayout& at, cv::Size full,
                  const std::function<void(const std::string&, double)>& report) {
  for (size_t k = 0; k < at.levels.size(); ++k) {
    const cv::Size in = k == 0 ? full : at.levels[k - 1].size;
    const size_t in_grey = k == 0 ? at.grey_at : at.levels[k - 1].grey_at;
    const size_t in_valid = k == 0 ? at.valid_at : at.levels[k - 1].valid_at;
    const MapFileLayout::Level& level = at.levels[k];
    // Input strips of about kStripBytes / 8 (grey and validity, pyrDown's buffers).
    const int rows = std::clamp(static_cast<int>(kStripBytes / 8.0 / (2.0 * in.width)), 1, level.size.height);
    for (int first = 0; first < level.size.height; first += rows) {
      const int n = std::min(rows, level.size.height - first);
      const cv::Range need = halving_support(first, n, in.height);
      cv::Mat grey(need.size(), in.width, CV_8U), valid(need.size(), in.width, CV_8U), g, v;
      out.read_rows(in_grey, need.start, grey);
      out.read_rows(in_valid, need.start, valid);
      halve_map_rows(grey, valid, need.start, in.height, first, n, g, v);
      out.write_rows(level.grey_at, first, g);
      out.write_rows(level.valid_at, first, v);
    }
    report("pyramid", static_cast<double>(k + 1) / static_cast<double>(at.levels.size()));
  }
}

std::string iso_time_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::ostringstream s;
  s << std::put_time(&utc, "%Y-%m-%dT%H:%M:%SZ");
  return s.str();
}

}  // namespace

void ingest_map_file(const IngestRequest& request) {
  const auto started = std::chrono::steady_clock::now();
  const std::vector<SourceRaster>& inputs = *request.inputs;
  const MapOptions& options = *request.options;
  const MapGrid& grid = request.grid;
  const auto report = [&](const std::string& step, double done) {
    if (request.progress) request.progress(step, done);
  };
  BoundedGdalCache bounded_cache;
  const OGRSpatialReference local = local_crs(grid);

  bool all_8bit = true, colour = options.colour;
  std::vector<std::string> sources, methods;
  std::vector<Bounds> extents;  // in local metres, with a margin: to skip the strips an input misses
  std::vector<GDALDatasetUniquePtr> opened;
  std::vector<bool> remapped;  // resampled by remap_onto rather than GDAL's warper
  const double margin_m = 2.0 / grid.px_per_m;
  for (const auto& r : inputs) {
    {
      gdal::QuietErrors quiet;
      opened.push_back(gdal::open_raster(r.info.dataset));
    }
    if (!opened.back()) throw Error("geo: '" + r.info.path + "' cannot be reopened");
    all_8bit = all_8bit && r.info.is_8bit;
    colour = colour && r.info.colour_bands >= 3;
    sources.push_back(r.info.path);
    const double input_m_per_px = input_metres_per_pixel(r, local);
    methods.push_back(resampling_for(options, input_m_per_px, grid.px_per_m));
    const double finer_by = (1.0 / grid.px_per_m) / input_m_per_px;
    remapped.push_back(can_remap(r, opened.back().get(), options, methods.back(), finer_by));
    extents.push_back(bounds_in(r, local).grown(margin_m));
  }
  colour = colour && all_8bit;  // deeper colour inputs would need their own stretch: keep grey

  nlohmann::json made = request.made;
  made["at"] = iso_time_now();
  made["resampling"] = methods;
  std::vector<std::string> resampled_by;  // per input: OpenCV's remap or GDAL's warper
  for (const bool r : remapped) resampled_by.emplace_back(r ? "remap" : "gdal-warp");
  made["resampled_by"] = resampled_by;
  made["coverage"] = 0.0;
  made["seconds"] = 0.0;
  const int levels = map_file_levels(grid);
  // A DEM given with the map is kept in the file after the rest, on the grid
  // the localiser reads heights from (a post every 2 m at most: 1/40 of a
  // 3.15 px/m map's pixels, resampled whole).
  const MapGrid dem_grid = map_terrain_grid(grid);
  const auto header_of = [&] {
    nlohmann::json h{{"key", request.key}, {"grid", map_grid_to_json(grid)}, {"sources", sources},
                     {"colour", colour}, {"levels", levels}, {"made", made}};
    if (!options.dem.empty()) h["terrain"] = {{"grid", map_grid_to_json(dem_grid)}, {"source", options.dem}};
    return h.dump();
  };
  const size_t header_bytes = header_of().size() + kHeaderRoom;
  const MapFileLayout at = MapFileLayout::of(grid, header_bytes, colour, levels);
  OutputFile out(request.path + ".tmp." + std::to_string(::getpid()));
  out.resize(at.total);
  // A >8-bit map is stretched once every value is known: its float grey waits here.
  std::unique_ptr<OutputFile> deep;
  if (!all_8bit) {
    deep = std::make_unique<OutputFile>(request.path + ".grey32.tmp." + std::to_string(::getpid()));
    deep->resize(static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height) * sizeof(float));
  }

  const double px_bytes = sizeof(float) * 4.0 * 2.0;  // up to 3 colour bands + alpha, warped and composed
  const int rows_per_strip = std::clamp(static_cast<int>(kStripBytes / (px_bytes * grid.width)), 1, grid.height);
  const int strips = (grid.height + rows_per_strip - 1) / rows_per_strip;
  long long valid_pixels = 0;
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (int s = 0; s < strips; ++s) {
    Strip strip;
    strip.first_row = s * rows_per_strip;
    strip.grid = grid;
    strip.grid.height = std::min(rows_per_strip, grid.height - strip.first_row);
    strip.grid.origin_north = grid.origin_north - strip.first_row / grid.px_per_m;
    cv::Mat grey(strip.grid.height, grid.width, CV_32F, cv::Scalar(0));
    cv::Mat valid(strip.grid.height, grid.width, CV_8U, cv::Scalar(0));
    cv::Mat bgr;
    if (colour) bgr = cv::Mat(strip.grid.height, grid.width, CV_32FC3, cv::Scalar::all(0));
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (!reaches(extents[i], strip.grid)) continue;
      Warped w = remapped[i] ? remap_onto(inputs[i], opened[i].get(), strip.grid, local, options)
                             : warp_onto(inputs[i], opened[i].get(), strip.grid, local, options, methods[i]);
      const cv::Mat take = w.valid & ~valid;  // the first listed input wins in overlaps
      w.grey.copyTo(grey, take);
      if (colour) w.bgr.copyTo(bgr, take);
      valid |= w.valid;
    }
    grey.setTo(0, ~valid);
    const int strip_valid = cv::countNonZero(valid);
    valid_pixels += strip_valid;
    out.write_rows(at.valid_at, strip.first_row, valid);
    if (colour) {
      cv::Mat bgr8;
      bgr.convertTo(bgr8, CV_8UC3);
      out.write_rows(at.colour_at, strip.first_row, bgr8);
    }
    if (all_8bit) {
      cv::Mat grey8;
      grey.convertTo(grey8, CV_8U);  // rounds and saturates
      out.write_rows(at.grey_at, strip.first_row, grey8);
    } else {
      if (strip_valid > 0) {
        double strip_lo = 0, strip_hi = 0;
        cv::minMaxLoc(grey, &strip_lo, &strip_hi, nullptr, nullptr, valid);
        lo = std::min(lo, strip_lo), hi = std::max(hi, strip_hi);
      }
      deep->write_rows(0, strip.first_row, grey);
    }
    report("resampling", static_cast<double>(s + 1) / strips);
  }
  if (valid_pixels == 0) throw Error("geo: no input raster covers the map grid (or the area asked)");

  if (!all_8bit) {
    // Read the float grey back strip by strip: the histogram, the percentiles'
    // bins' values, then the stretch.
    StretchFinder finder(lo, hi, valid_pixels);
    const auto each_strip = [&](const std::string& step, const std::function<void(int, cv::Mat&, cv::Mat&)>& f) {
      for (int s = 0; s < strips; ++s) {
        const int first = s * rows_per_strip, rows = std::min(rows_per_strip, grid.height - first);
        cv::Mat grey(rows, grid.width, CV_32F), valid(rows, grid.width, CV_8U);
        deep->read_rows(0, first, grey);
        out.read_rows(at.valid_at, first, valid);
        f(first, grey, valid);
        report(step, static_cast<double>(s + 1) / strips);
      }
    };
    const auto each_valid = [](const cv::Mat& grey, const cv::Mat& valid, const std::function<void(float)>& f) {
      for (int y = 0; y < grey.rows; ++y) {
        const float* g = grey.ptr<float>(y);
        const uchar* v = valid.ptr<uchar>(y);
        for (int x = 0; x < grey.cols; ++x) {
          if (v[x]) f(g[x]);
        }
      }
    };
    each_strip("stretch: histogram", [&](int, cv::Mat& g, cv::Mat& v) { each_valid(g, v, [&](float x) { finder.count(x); }); });
    StretchFinder::Target low = finder.target(kStretchLowPercent), high = finder.target(kStretchHighPercent);
    each_strip("stretch: percentiles", [&](int, cv::Mat& g, cv::Mat& v) {
      each_valid(g, v, [&](float x) {
        const int b = finder.bin_of(x);
        if (b == low.bin) low.values.push_back(x);
        if (b == high.bin) high.values.push_back(x);
      });
    });
    const double from = StretchFinder::value_of(low);
    const double to = std::max<double>(StretchFinder::value_of(high), from + 1e-6);
    made["stretch"] = {from, to};
    each_strip("stretch: 8 bits", [&](int first, cv::Mat& g, cv::Mat&) {
      cv::Mat grey8;
      g.convertTo(grey8, CV_8U, 255.0 / (to - from), -from * 255.0 / (to - from));
      out.write_rows(at.grey_at, first, grey8);
    });
  }
  write_levels(out, at, cv::Size(grid.width, grid.height), report);
  if (!options.dem.empty()) {
    const Terrain dem = load_terrain(options.dem, dem_grid);  // names the file when it cannot
    const cv::Mat& heights = dem.heights();
    CV_Assert(heights.isContinuous() && heights.type() == CV_32F);
    const size_t bytes = heights.total() * sizeof(float);
    out.resize(at.terrain_at + bytes);
    out.write(at.terrain_at, heights.data, bytes);
    report("terrain", 1.0);
  }
  made["coverage"] = static_cast<double>(valid_pixels) / (static_cast<double>(grid.width) * grid.height);
  made["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::string header = header_of();
  if (header.size() > header_bytes) throw Error("geo: map file header outgrew its room");
  header.append(header_bytes - header.size(), ' ');  // JSON allows trailing blanks
  const std::string preamble = map_file_preamble(header);
  out.write(0, preamble.data(), preamble.size());
  out.write(at.header_start, header.data(), header.size());
  out.keep_as(request.path);
}

}  // namespace hopnav
