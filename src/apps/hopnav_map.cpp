// hopnav-map: makes map files from the imagery users have, and describes them.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "hopnav/cli/args.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/map_cache.hpp"

namespace {

const char* kUsage = R"(usage: hopnav-map ingest SOURCE... --px-per-m K --out MAP [options]
       hopnav-map info MAP

ingest  builds the map file MAP from the SOURCE rasters, streamed window by
        window (bounded memory whatever their size), written atomically.
        Re-running with the same inputs and options reuses MAP. A SOURCE is
        any raster GDAL reads (GeoTIFF/COG, VRT, JPEG2000, PNG/JPEG + world
        file + .prj, MBTiles, GeoPackage) or a folder of {z}/{x}/{y}.png tiles
        (gdal2tiles.py; XYZ, or TMS when it holds tilemapresource.xml). Several
        are mosaicked, the first listed wins where they overlap; any CRS.
  --px-per-m K          map resolution (0: the finest source's)
  --out MAP             the map file to write (e.g. city.hopmap)
  --area S,W,N,E        only this lat/lon box of the sources (degrees)
  --nodata V            source value meaning "no data" when a file declares none
  --resampling M        auto (default), nearest, bilinear, cubic, average
  --max-megapixels N    refuse a larger map (default 2000)
  --dem DEM             ground heights (any GDAL raster, metres) kept in MAP on
                        a post every 2 m: the localiser's map.dem when its
                        configuration names none
info    prints a map file's extent, resolution, coverage, sources, size and
        how it was made.

The node, hop-locate, hop-eval and hop-sim take MAP as "map": {"file": MAP}
or as their only raster.
)";

// A bar on a terminal, a line per tenth otherwise (logs).
class ProgressBar {
 public:
  ProgressBar() : terminal_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(const std::string& step, double done) {
    constexpr int kWidth = 30;
    const int percent = static_cast<int>(std::floor(done * 100.0));
    if (terminal_) {
      const int filled = static_cast<int>(done * kWidth);
      std::fprintf(stderr, "\r  [%s%s] %3d %% %-24s", std::string(static_cast<size_t>(filled), '#').c_str(),
                   std::string(static_cast<size_t>(kWidth - filled), ' ').c_str(), percent, step.c_str());
      if (done >= 1.0) std::fprintf(stderr, "\n");
    } else if (step != last_step_ || percent / 10 != last_tenth_) {
      std::fprintf(stderr, "  %s %d %%\n", step.c_str(), percent);
    }
    last_step_ = step;
    last_tenth_ = percent / 10;
  }

 private:
  bool terminal_;
  std::string last_step_;
  int last_tenth_ = -1;
};

int ingest(const hopnav::cli::Args& args, const std::vector<std::string>& sources) {
  if (sources.empty()) throw hopnav::Error("ingest needs at least one SOURCE (see --help)");
  if (!args.has("out")) throw hopnav::Error("ingest needs --out MAP (see --help)");
  if (!args.has("px-per-m")) throw hopnav::Error("ingest needs --px-per-m K (0: the finest source's)");
  hopnav::MapOptions o;
  o.rasters = sources;
  o.px_per_m = args.number("px-per-m", 0.0, 0.0, 1000.0);
  o.area = hopnav::parse_map_area(args.one("area"));
  if (args.has("nodata")) o.nodata = args.number("nodata", 0.0);
  const std::vector<std::string> resampling = args.list("resampling", o.resampling, hopnav::map_resampling_methods());
  if (resampling.size() != 1) throw hopnav::Error("--resampling takes one method");
  o.resampling = resampling.front();
  o.max_megapixels = args.number("max-megapixels", 2000.0, 0.001, 100000.0);
  if (args.has("dem")) {
    o.dem = args.one("dem");
    if (!std::filesystem::exists(o.dem)) throw hopnav::Error("--dem '" + o.dem + "' does not exist");
  }
  const std::string out = args.one("out");
  const auto started = std::chrono::steady_clock::now();
  ProgressBar bar;
  const bool written = hopnav::ingest_map(o, out, [&](const std::string& step, double done) { bar(step, done); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const nlohmann::json header = hopnav::read_map_file_header(out);
  const auto& g = header.at("grid");
  std::printf("%s %s: %d x %d px at %.4g px/m, coverage %.1f %% (%.1f s)\n", written ? "wrote" : "reused (same inputs)",
              out.c_str(), g.at("width").get<int>(), g.at("height").get<int>(), g.at("px_per_m").get<double>(),
              100.0 * header.at("made").value("coverage", 0.0), seconds);
  return 0;
}

int info(const std::string& path) {
  const nlohmann::json header = hopnav::read_map_file_header(path);
  const hopnav::Map map = hopnav::load_map_file(path);
  const auto corner = [&](double x, double y) {
    const hopnav::LatLon p = map.pixel_to_latlon(cv::Point2d(x, y));
    char text[64];
    std::snprintf(text, sizeof text, "%.6f, %.6f", p.lat, p.lon);
    return std::string(text);
  };
  const double w_m = map.width() / map.px_per_m(), h_m = map.height() / map.px_per_m();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  std::printf("map file     %s (%.1f MiB)\n", path.c_str(), ec ? 0.0 : static_cast<double>(bytes) / (1 << 20));
  std::printf("size         %d x %d px (%.1f Mpx)%s\n", map.width(), map.height(),
              static_cast<double>(map.width()) * map.height() / 1e6, map.colour().empty() ? "" : ", with colour");
  std::printf("resolution   %.4g px/m (%.3g m/px)\n", map.px_per_m(), 1.0 / map.px_per_m());
  std::printf("extent       %.3f x %.3f km; NW corner %s, SE corner %s (lat, lon)\n", w_m / 1000.0, h_m / 1000.0,
              corner(-0.5, -0.5).c_str(), corner(map.width() - 0.5, map.height() - 0.5).c_str());
  std::printf("centre       %.6f, %.6f (its local transverse Mercator's origin)\n", map.grid().centre.lat,
              map.grid().centre.lon);
  const nlohmann::json made = header.value("made", nlohmann::json::object());
  if (made.contains("coverage")) std::printf("coverage     %.2f %% of the pixels hold data\n", 100.0 * made["coverage"].get<double>());
  std::printf("sources      %zu\n", map.sources().size());
  for (const auto& s : map.sources()) std::printf("  %s\n", s.c_str());
  if (header.contains("terrain")) {
    const std::optional<hopnav::Terrain> dem = hopnav::load_map_file_terrain(path);
    std::printf("terrain      %d x %d posts every %.3g m from %s, heights %.1f to %.1f m (the DEM's own)\n",
                dem->grid().width, dem->grid().height, 1.0 / dem->grid().px_per_m,
                header["terrain"].value("source", std::string("?")).c_str(), dem->lowest(), dem->highest());
  }
  if (!made.empty()) std::printf("made         %s\n", made.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hopnav::cli::run_main("hopnav-map", argc, argv, [](int n, char** v) {
    if (n < 2 || std::string(v[1]) == "--help" || std::string(v[1]) == "-h") {
      std::cout << kUsage;
      return n < 2 ? 2 : 0;
    }
    const std::string command = v[1];
    // The words before the first option are the command's operands.
    std::vector<std::string> operands;
    int first_option = 2;
    while (first_option < n && std::string(v[first_option]).rfind("--", 0) != 0) operands.emplace_back(v[first_option++]);
    std::vector<char*> rest{v[0]};
    for (int i = first_option; i < n; ++i) rest.push_back(v[i]);
    const hopnav::cli::Args args(static_cast<int>(rest.size()), rest.data(),
                                 {"px-per-m", "out", "area", "nodata", "resampling", "max-megapixels", "dem", "help"});
    if (command == "ingest") return ingest(args, operands);
    if (command == "info") {
      if (operands.size() != 1) throw hopnav::Error("info takes one MAP (see --help)");
      return info(operands.front());
    }
    throw hopnav::Error("unknown command '" + command + "': ingest or info (see --help)");
  });
}
