// hop-make-large-map: a city-sized test map of real texture (issue "scale").
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "hopnav/cli/args.hpp"
#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/map_cache.hpp"
#include "hopnav/geo/map_writer.hpp"
#include "hopnav/sim/mosaic.hpp"

namespace {

const char* kUsage = R"(usage: hop-make-large-map --out DIR [--megapixels 250] [--px-per-m 3.15]
                          [--cell 320] [--seed 1] [--data ../shared/data]

Writes DIR/map.tif and DIR/world.tif: one square mosaic of MEGAPIXELS at
PX_PER_M, a patchwork of rotated and mirrored cuts of the real imagery in
DATA (LEVIR-CD test_1..5: map from date A, world from date B; the Turku tiles:
one date for both), DIR/map.hopmap and DIR/world.hopmap (map caches for them:
"map": {"rasters": ["DIR/map.tif"], "px_per_m": PX_PER_M, "cache_file":
"DIR/map.hopmap"} loads without resampling), and DIR/mosaic.json. 250 Mpx at 3.15
px/m is a 5 km x 5 km area. Same arguments, same files.
)";

hopnav::MosaicSource source_of(const std::string& name, const std::string& first,
                               const std::string& second, double px_per_m) {
  hopnav::MapOptions o;
  o.rasters = {first};
  o.px_per_m = px_per_m;
  const hopnav::Map a = hopnav::build_map(o);
  hopnav::MosaicSource s;
  s.name = name;
  s.first = a.grey();
  if (second.empty()) {
    s.second = a.grey();
    s.valid = a.valid();
  } else {
    o.rasters = {second};
    const hopnav::Map b = hopnav::build_map_on_grid(o, a.grid());
    s.second = b.grey();
    s.valid = a.valid() & b.valid();
  }
  return s;
}

int run(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv, {"out", "megapixels", "px-per-m", "cell", "seed", "data", "help"});
  if (args.has("help")) {
    std::cout << kUsage;
    return 0;
  }
  if (!args.has("out")) {
    std::cerr << kUsage;
    return 1;
  }
  hopnav::MosaicOptions o;
  o.megapixels = args.number("megapixels", o.megapixels);
  o.px_per_m = args.number("px-per-m", o.px_per_m);
  o.cell_px = static_cast<int>(args.integer("cell", o.cell_px, 1, 100000));
  o.seed = static_cast<unsigned>(args.integer("seed", o.seed, 0, UINT32_MAX));
  const std::filesystem::path data = args.one("data", hopnav::source_dir() + "/../shared/data");
  const std::filesystem::path out = args.one("out");
  std::filesystem::create_directories(out);
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  std::vector<hopnav::MosaicSource> sources;
  for (int i = 1; i <= 5; ++i) {
    const std::string tile = "test_" + std::to_string(i) + ".png";
    sources.push_back(source_of("levir-buda " + tile, (data / "levir-buda/A" / tile).string(),
                                (data / "levir-buda/B" / tile).string(), o.px_per_m));
  }
  for (const char* n : {"00", "01", "02", "03", "04", "05", "06", "08", "11", "12", "13", "14"}) {
    const std::string tile = std::string("sat_map_") + n + ".png";
    sources.push_back(source_of("turku " + tile, (data / "turku" / tile).string(), "", o.px_per_m));
  }
  std::fprintf(stderr, "hop-make-large-map: %zu sources at %.3g px/m (%.1f s)\n", sources.size(), o.px_per_m, seconds());
  int last = -1;
  const hopnav::Mosaic m = hopnav::make_mosaic(sources, o, [&](int done, int total) {
    const int percent = 100 * done / total;
    if (percent / 10 != last / 10) std::fprintf(stderr, "hop-make-large-map: patches %d %%\n", percent);
    last = percent;
  });
  std::fprintf(stderr, "hop-make-large-map: %d patches (%.1f s); writing GeoTIFFs\n", m.patches, seconds());
  // The GeoTIFFs are the maps' portable form; the caches beside them let hopnav
  // load either at this px_per_m in milliseconds, on the mosaic's own grid
  // (building from the GeoTIFF would resample 250 Mpx onto a grid centred a
  // little differently, for the same georeference).
  for (const auto& [map, name] : {std::pair{&m.map, "map"}, std::pair{&m.world, "world"}}) {
    const std::string tif = (out / (std::string(name) + ".tif")).string();
    hopnav::write_map_geotiff(*map, tif);
    hopnav::MapOptions as_built;
    as_built.rasters = {tif};
    as_built.px_per_m = o.px_per_m;
    hopnav::write_map_cache(*map, (out / (std::string(name) + ".hopmap")).string(), hopnav::map_cache_key(as_built));
  }
  nlohmann::json info = {{"megapixels", m.map.width() * static_cast<double>(m.map.height()) / 1e6},
                         {"width", m.map.width()}, {"height", m.map.height()}, {"px_per_m", o.px_per_m},
                         {"metres", {m.map.width() / o.px_per_m, m.map.height() / o.px_per_m}},
                         {"cell_px", o.cell_px}, {"seed", o.seed}, {"patches", m.patches},
                         {"centre", {o.centre.lat, o.centre.lon}}, {"sources", m.map.sources()},
                         {"terms", "the sources' own: see ../shared/data/*/NOTES.md (research use, no redistribution)"}};
  std::ofstream(out / "mosaic.json") << info.dump(2) << "\n";
  std::printf("map: %s (%d x %d px, %.1f Mpx, %.0f x %.0f m)\nworld: %s\n%.1f s\n", (out / "map.tif").c_str(),
              m.map.width(), m.map.height(), info["megapixels"].get<double>(), m.map.width() / o.px_per_m,
              m.map.height() / o.px_per_m, (out / "world.tif").c_str(), seconds());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-make-large-map", argc, argv, run); }
