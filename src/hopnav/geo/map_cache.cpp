#include "hopnav/geo/map_cache.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "hopnav/core/error.hpp"
#include "hopnav/search/global_search.hpp"

namespace hopnav {
namespace {

constexpr char kMagic[8] = {'H', 'O', 'P', 'M', 'A', 'P', '1', '\n'};
constexpr size_t kPage = 4096;  // raster offsets are page-aligned for mmap
constexpr size_t kMaxHeader = 16 * 1024 * 1024;

size_t round_up(size_t n) { return (n + kPage - 1) / kPage * kPage; }

// Unmaps when the last Map sharing it goes.
struct Mapping {
  void* address = MAP_FAILED;
  size_t length = 0;
  ~Mapping() {
    if (address != MAP_FAILED) munmap(address, length);
  }
};

MapGrid grid_from_json(const nlohmann::json& j) {
  MapGrid g;
  g.centre = {j.at("lat").get<double>(), j.at("lon").get<double>()};
  g.px_per_m = j.at("px_per_m").get<double>();
  g.width = j.at("width").get<int>();
  g.height = j.at("height").get<int>();
  g.origin_east = j.at("origin_east").get<double>();
  g.origin_north = j.at("origin_north").get<double>();
  return g;
}

// The header's JSON and the file's mapping, after checking the preamble.
struct OpenedFile {
  std::shared_ptr<Mapping> mapping;
  nlohmann::json header;
  size_t header_start = 0, header_length = 0;
};

// Nothing when the file does not exist; raises on a file that is not a map file.
std::optional<OpenedFile> open_map_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  OpenedFile f;
  f.mapping = std::make_shared<Mapping>();
  if (stat_ok && st.st_size > 0) {
    f.mapping->length = static_cast<size_t>(st.st_size);
    // Private: a write through a pixel header copies the page, never the file.
    f.mapping->address = ::mmap(nullptr, f.mapping->length, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
  }
  const int map_errno = errno;
  ::close(fd);
  const std::string where = "geo: map file '" + path + "'";
  if (f.mapping->address == MAP_FAILED) {
    throw Error(where + " cannot be mapped: " + (stat_ok && st.st_size > 0 ? std::strerror(map_errno) : "it is empty"));
  }
  const auto* bytes = static_cast<const char*>(f.mapping->address);
  uint64_t header_length = 0;
  if (f.mapping->length < sizeof kMagic + sizeof header_length || std::memcmp(bytes, kMagic, sizeof kMagic) != 0) {
    throw Error(where + " is not a hopnav map file");
  }
  std::memcpy(&header_length, bytes + sizeof kMagic, sizeof header_length);
  f.header_start = sizeof kMagic + sizeof header_length;
  if (header_length > kMaxHeader || f.header_start + header_length > f.mapping->length) {
    throw Error(where + " has a damaged header");
  }
  f.header_length = static_cast<size_t>(header_length);
  try {
    f.header = nlohmann::json::parse(bytes + f.header_start, bytes + f.header_start + header_length);
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + " has a damaged header: " + e.what());
  }
  return f;
}

// The map over an opened file's pixels.
Map map_of(const OpenedFile& f, const std::string& path) {
  const std::string where = "geo: map file '" + path + "'";
  MapGrid grid;
  bool colour = false;
  int levels = 0;
  std::vector<std::string> sources;
  try {
    grid = grid_from_json(f.header.at("grid"));
    colour = f.header.value("colour", false);
    levels = f.header.value("levels", 0);
    sources = f.header.value("sources", std::vector<std::string>{});
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + " has a damaged header: " + e.what());
  }
  if (grid.width <= 0 || grid.height <= 0) throw Error(where + " has an empty grid");
  constexpr int kMostLevels = 30;
  if (levels < 0 || levels > kMostLevels) throw Error(where + " has a damaged header: levels " + std::to_string(levels));
  const MapFileLayout at = MapFileLayout::of(grid, f.header_length, colour, levels);
  if (at.total > f.mapping->length) throw Error(where + " is cut short");
  auto* base = static_cast<uchar*>(f.mapping->address);
  cv::Mat grey(grid.height, grid.width, CV_8UC1, base + at.grey_at);
  cv::Mat valid(grid.height, grid.width, CV_8UC1, base + at.valid_at);
  Map map(grid, grey, valid, std::move(sources), f.mapping);
  if (colour) map.set_colour(cv::Mat(grid.height, grid.width, CV_8UC3, base + at.colour_at));
  std::vector<PyramidLevel> halved;
  for (size_t k = 0; k < at.levels.size(); ++k) {
    const auto& l = at.levels[k];
    halved.push_back({static_cast<int>(k) + 1, cv::Mat(l.size, CV_8UC1, base + l.grey_at), cv::Mat(l.size, CV_8UC1, base + l.valid_at)});
  }
  map.set_levels(std::move(halved));
  return map;
}

}  // namespace

nlohmann::json map_grid_to_json(const MapGrid& g) {
  return {{"lat", g.centre.lat}, {"lon", g.centre.lon}, {"px_per_m", g.px_per_m}, {"width", g.width},
          {"height", g.height}, {"origin_east", g.origin_east}, {"origin_north", g.origin_north}};
}

MapFileLayout MapFileLayout::of(const MapGrid& grid, size_t header_bytes, bool colour, int levels) {
  const size_t pixels = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  MapFileLayout l;
  l.header_start = sizeof kMagic + sizeof(uint64_t);
  l.grey_at = round_up(l.header_start + header_bytes);
  l.valid_at = round_up(l.grey_at + pixels);
  l.colour_at = round_up(l.valid_at + pixels);
  l.total = colour ? l.colour_at + 3 * pixels : l.valid_at + pixels;
  cv::Size size(grid.width, grid.height);
  for (int k = 1; k <= levels; ++k) {
    size = cv::Size((size.width + 1) / 2, (size.height + 1) / 2);
    const size_t n = static_cast<size_t>(size.area());
    Level level{size, round_up(l.total), 0};
    level.valid_at = round_up(level.grey_at + n);
    l.total = level.valid_at + n;
    l.levels.push_back(level);
  }
  l.terrain_at = round_up(l.total);
  return l;
}

int map_file_levels(const MapGrid& grid) {
  return GlobalSearch::levels_for(cv::Size(grid.width, grid.height), GlobalSearchOptions());
}

std::string map_file_preamble(const std::string& header) {
  const uint64_t length = header.size();
  std::string out(kMagic, sizeof kMagic);
  out.append(reinterpret_cast<const char*>(&length), sizeof length);
  return out;
}

bool is_map_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[sizeof kMagic] = {};
  return in.read(magic, sizeof magic) && std::memcmp(magic, kMagic, sizeof kMagic) == 0;
}

std::string map_file_named(const MapOptions& options) {
  if (!options.file.empty()) return options.file;
  if (options.rasters.size() == 1 && is_map_file(options.rasters.front())) return options.rasters.front();
  return {};
}

nlohmann::json read_map_file_header(const std::string& path) {
  auto f = open_map_file(path);
  if (!f) throw Error("geo: map file '" + path + "' does not exist");
  (void)map_of(*f, path);  // checks the grid and the size
  return f->header;
}

Map load_map_file(const std::string& path) {
  auto f = open_map_file(path);
  if (!f) throw Error("geo: map file '" + path + "' does not exist");
  return map_of(*f, path);
}

std::optional<Terrain> load_map_file_terrain(const std::string& path) {
  auto f = open_map_file(path);
  if (!f) throw Error("geo: map file '" + path + "' does not exist");
  const Map map = map_of(*f, path);  // checks the rest of the file
  if (!f->header.contains("terrain")) return std::nullopt;
  const std::string where = "geo: map file '" + path + "'";
  MapGrid grid;
  try {
    grid = grid_from_json(f->header.at("terrain").at("grid"));
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + " has a damaged terrain header: " + e.what());
  }
  if (grid.width <= 0 || grid.height <= 0) throw Error(where + " has an empty terrain grid");
  const MapFileLayout at = MapFileLayout::of(map.grid(), f->header_length, f->header.value("colour", false),
                                             f->header.value("levels", 0));
  const size_t bytes = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height) * sizeof(float);
  if (at.terrain_at + bytes > f->mapping->length) throw Error(where + " is cut short (its terrain)");
  const auto* base = static_cast<const uchar*>(f->mapping->address);
  // A copy: the heights are a small share of the map, and Terrain owns its own.
  cv::Mat heights = cv::Mat(grid.height, grid.width, CV_32F, const_cast<uchar*>(base + at.terrain_at)).clone();
  return Terrain(grid, heights);
}

namespace {
// A source as the key knows it: where it is, its size and modification time.
nlohmann::json input_of(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto time = std::filesystem::last_write_time(path, ec);
  return {{"path", std::filesystem::absolute(path).lexically_normal().string()},
          {"size", ec ? -1 : static_cast<long long>(size)},
          {"mtime_ns", ec ? 0 : static_cast<long long>(time.time_since_epoch().count())}};
}
}  // namespace

nlohmann::json map_cache_key(const MapOptions& o) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& path : o.rasters) inputs.push_back(input_of(path));
  nlohmann::json key = {{"format", 2},
          {"area", o.area ? map_area_text(*o.area) : ""},
          {"colour", o.colour},
          {"inputs", inputs},
          {"px_per_m", o.px_per_m},
          {"nodata", o.nodata ? nlohmann::json(*o.nodata) : nlohmann::json(nullptr)},
          {"resampling", o.resampling}};
  // A map file made with a DEM holds it (hopnav-map ingest --dem): another DEM, another file.
  if (!o.dem.empty()) key["dem"] = input_of(o.dem);
  return key;
}

std::optional<Map> load_map_cache(const std::string& path, const nlohmann::json& key) {
  auto f = open_map_file(path);
  if (!f) return std::nullopt;
  if (!f->header.contains("key") || f->header["key"] != key) return std::nullopt;  // made from other inputs or options
  return map_of(*f, path);
}

void write_map_cache(const Map& map, const std::string& path, const nlohmann::json& key) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("geo: cannot write the map file '" + tmp + "'");
    const bool colour = !map.colour().empty();
    const int levels = map_file_levels(map.grid());
    const std::string header = nlohmann::json{{"key", key},
                                              {"grid", map_grid_to_json(map.grid())},
                                              {"sources", map.sources()},
                                              {"colour", colour},
                                              {"levels", levels}}
                                   .dump();
    const MapFileLayout at = MapFileLayout::of(map.grid(), header.size(), colour, levels);
    std::vector<PyramidLevel> halved;
    for (int k = 1; k <= levels; ++k) {
      const PyramidLevel& before = halved.empty() ? PyramidLevel{0, map.grey(), map.valid()} : halved.back();
      PyramidLevel next = halve_map(before.grey, before.valid, 1);
      next.halvings = k;
      halved.push_back(next);
    }
    out << map_file_preamble(header) << header;
    auto pad_to = [&](size_t offset) {
      const auto here = static_cast<size_t>(out.tellp());
      const std::string zeros(offset - here, '\0');
      out.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
    };
    std::vector<std::pair<const cv::Mat*, size_t>> rasters = {
        {&map.grey(), at.grey_at}, {&map.valid(), at.valid_at}, {&map.colour(), at.colour_at}};
    for (size_t k = 0; k < halved.size(); ++k) {
      rasters.emplace_back(&halved[k].grey, at.levels[k].grey_at);
      rasters.emplace_back(&halved[k].valid, at.levels[k].valid_at);
    }
    for (const auto& [m, offset] : rasters) {
      if (m->empty()) continue;
      pad_to(offset);
      for (int y = 0; y < m->rows; ++y) out.write(m->ptr<char>(y), static_cast<std::streamsize>(m->cols * m->elemSize()));
    }
    if (!out.flush()) throw Error("geo: writing the map file '" + tmp + "' failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("geo: cannot move the map file into '" + path + "': " + ec.message());
}

}  // namespace hopnav
