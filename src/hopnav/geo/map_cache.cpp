#include "hopnav/geo/map_cache.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "hopnav/core/error.hpp"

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

nlohmann::json grid_to_json(const MapGrid& g) {
  return {{"lat", g.centre.lat}, {"lon", g.centre.lon}, {"px_per_m", g.px_per_m}, {"width", g.width},
          {"height", g.height}, {"origin_east", g.origin_east}, {"origin_north", g.origin_north}};
}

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

}  // namespace

nlohmann::json map_cache_key(const MapOptions& o) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& path : o.rasters) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    const auto time = std::filesystem::last_write_time(path, ec);
    inputs.push_back({{"path", std::filesystem::absolute(path).lexically_normal().string()},
                      {"size", ec ? -1 : static_cast<long long>(size)},
                      {"mtime_ns", ec ? 0 : static_cast<long long>(time.time_since_epoch().count())}});
  }
  return {{"format", 1},
          {"inputs", inputs},
          {"px_per_m", o.px_per_m},
          {"nodata", o.nodata ? nlohmann::json(*o.nodata) : nlohmann::json(nullptr)},
          {"resampling", o.resampling}};
}

std::optional<Map> load_map_cache(const std::string& path, const nlohmann::json& key) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st {};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  auto mapping = std::make_shared<Mapping>();
  if (stat_ok && st.st_size > 0) {
    mapping->length = static_cast<size_t>(st.st_size);
    // Private: a write through a pixel header copies the page, never the file.
    mapping->address = ::mmap(nullptr, mapping->length, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
  }
  ::close(fd);
  const std::string where = "geo: map cache '" + path + "'";
  if (mapping->address == MAP_FAILED) throw Error(where + " cannot be mapped");
  const auto* bytes = static_cast<const char*>(mapping->address);
  uint64_t header_length = 0;
  if (mapping->length < sizeof kMagic + sizeof header_length ||
      std::memcmp(bytes, kMagic, sizeof kMagic) != 0) {
    throw Error(where + " is not a hopnav map cache");
  }
  std::memcpy(&header_length, bytes + sizeof kMagic, sizeof header_length);
  const size_t header_start = sizeof kMagic + sizeof header_length;
  if (header_length > kMaxHeader || header_start + header_length > mapping->length) {
    throw Error(where + " has a damaged header");
  }
  nlohmann::json header;
  MapGrid grid;
  try {
    header = nlohmann::json::parse(bytes + header_start, bytes + header_start + header_length);
    if (header.at("key") != key) return std::nullopt;  // made from other inputs or options
    grid = grid_from_json(header.at("grid"));
  } catch (const nlohmann::json::exception& e) {
    throw Error(where + " has a damaged header: " + e.what());
  }
  if (grid.width <= 0 || grid.height <= 0) throw Error(where + " has an empty grid");
  const size_t pixels = static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height);
  const size_t grey_at = round_up(header_start + header_length);
  const size_t valid_at = round_up(grey_at + pixels);
  if (valid_at + pixels > mapping->length) throw Error(where + " is cut short");
  auto* base = static_cast<uchar*>(mapping->address);
  cv::Mat grey(grid.height, grid.width, CV_8UC1, base + grey_at);
  cv::Mat valid(grid.height, grid.width, CV_8UC1, base + valid_at);
  std::vector<std::string> sources = header.value("sources", std::vector<std::string>{});
  return Map(grid, grey, valid, std::move(sources), mapping);
}

void write_map_cache(const Map& map, const std::string& path, const nlohmann::json& key) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("geo: cannot write the map cache '" + tmp + "'");
    const std::string header =
        nlohmann::json{{"key", key}, {"grid", grid_to_json(map.grid())}, {"sources", map.sources()}}.dump();
    const uint64_t header_length = header.size();
    out.write(kMagic, sizeof kMagic);
    out.write(reinterpret_cast<const char*>(&header_length), sizeof header_length);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    auto pad_to_page = [&] {
      const auto at = static_cast<size_t>(out.tellp());
      const std::string zeros(round_up(at) - at, '\0');
      out.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
    };
    for (const cv::Mat* m : {&map.grey(), &map.valid()}) {
      pad_to_page();
      for (int y = 0; y < m->rows; ++y) out.write(m->ptr<char>(y), m->cols);
    }
    if (!out.flush()) throw Error("geo: writing the map cache '" + tmp + "' failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("geo: cannot move the map cache into '" + path + "': " + ec.message());
}

}  // namespace hopnav
