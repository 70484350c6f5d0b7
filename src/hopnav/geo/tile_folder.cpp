#include "hopnav/geo/tile_folder.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>
#include <vector>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/gdal_handles.hpp"

namespace hopnav {
namespace {

namespace fs = std::filesystem;

// Spherical Mercator's half extent (EPSG:3857), m: the world is the square
// +-this in x and y, split into 2^z x 2^z tiles at zoom z.
constexpr double kMercatorHalfExtent = 20037508.342789244;
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxZoom = 30;  // 2^30 tiles across: finer than any imagery
// A zoom counts as fine enough when within this share of the resolution asked.
constexpr double kZoomTolerance = 1e-3;

std::optional<int> number_of(const std::string& text) {
  if (text.empty() || text.size() > 9 || !std::all_of(text.begin(), text.end(), ::isdigit)) return std::nullopt;
  return std::stoi(text);
}

bool is_tile_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".webp";
}

using Tile = TileFolder::Tile;

// Every tile under folder/z, in XYZ numbering (TMS rows flipped).
std::vector<Tile> tiles_at(const fs::path& zoom_dir, int zoom, bool tms) {
  std::vector<Tile> tiles;
  for (const auto& column : fs::directory_iterator(zoom_dir)) {
    const auto x = number_of(column.path().filename().string());
    if (!column.is_directory() || !x) continue;
    for (const auto& file : fs::directory_iterator(column.path())) {
      const auto y = number_of(file.path().stem().string());
      if (!file.is_regular_file() || !y || !is_tile_image(file.path())) continue;
      const int row = tms ? (1 << zoom) - 1 - *y : *y;
      tiles.push_back({*x, row, fs::absolute(file.path()).lexically_normal().string()});
    }
  }
  std::sort(tiles.begin(), tiles.end(), [](const Tile& a, const Tile& b) { return std::tie(a.y, a.x) < std::tie(b.y, b.x); });
  return tiles;
}

struct TileShape {
  int width = 0, height = 0, bands = 0;
};

TileShape shape_of(const std::string& path) {
  gdal::QuietErrors quiet;
  GDALDatasetUniquePtr ds = gdal::open_raster(path);
  if (!ds) throw Error("geo: tile '" + path + "' cannot be read: " + gdal::QuietErrors::last_message());
  return {ds->GetRasterXSize(), ds->GetRasterYSize(), ds->GetRasterCount()};
}

// Mercator metres of one tile pixel at a zoom (true on the equator).
double mercator_metres_per_px(int zoom, int tile_px) {
  return 2.0 * kMercatorHalfExtent / (tile_px * std::ldexp(1.0, zoom));
}

// Pixels per metre on the ground of a zoom's tiles at latitude `lat_deg`.
double ground_px_per_m(int zoom, int tile_px, double lat_deg) {
  return 1.0 / (mercator_metres_per_px(zoom, tile_px) * std::cos(lat_deg * kPi / 180.0));
}

// Latitude of the middle of tile rows [min_y, max_y] at a zoom.
double latitude_of_rows(int zoom, int min_y, int max_y) {
  const double n = std::ldexp(1.0, zoom);
  const double y = (min_y + max_y + 1) / 2.0;
  return std::atan(std::sinh(kPi * (1.0 - 2.0 * y / n))) * 180.0 / kPi;
}

std::string xml_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// gdal2tiles writes tilemapresource.xml for TMS folders (not with --xyz).
// Its SRS says Mercator or geodetic; only Mercator is read here.
bool is_tms(const fs::path& folder) {
  const fs::path resource = folder / "tilemapresource.xml";
  if (!fs::exists(resource)) return false;
  std::ifstream in(resource);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find("EPSG:4326") != std::string::npos) {
    throw Error("geo: tile folder '" + folder.string() +
                "' is geodetic (EPSG:4326, gdal2tiles -p geodetic); only Mercator tiles (the default) are read");
  }
  return true;
}

}  // namespace

bool is_tile_folder(const std::string& path) { return fs::is_directory(path); }

TileFolder read_tile_folder(const std::string& folder, double px_per_m) {
  const fs::path root(folder);
  std::map<int, fs::path> zooms;
  for (const auto& entry : fs::directory_iterator(root)) {
    const auto z = number_of(entry.path().filename().string());
    if (entry.is_directory() && z && *z <= kMaxZoom) zooms[*z] = entry.path();
  }
  const std::string where = "geo: tile folder '" + folder + "'";
  TileFolder out;
  out.folder = folder;
  out.tms = is_tms(root);
  std::vector<Tile> tiles;
  // From the coarsest zoom up, the first fine enough; else the finest.
  for (const auto& [zoom, dir] : zooms) {
    std::vector<Tile> here = tiles_at(dir, zoom, out.tms);
    if (here.empty()) continue;
    tiles = std::move(here);
    out.zoom = zoom;
    const double lat = latitude_of_rows(zoom, tiles.front().y, tiles.back().y);
    if (px_per_m > 0.0 &&
        ground_px_per_m(zoom, shape_of(tiles.front().path).width, lat) >= px_per_m * (1.0 - kZoomTolerance)) {
      break;
    }
  }
  if (tiles.empty()) throw Error(where + " holds no {z}/{x}/{y}.png (or .jpg, .webp) tiles");
  const TileShape first = shape_of(tiles.front().path);
  if (first.width != first.height || first.width < 1) {
    throw Error(where + ": tile '" + tiles.front().path + "' is not square");
  }
  out.tile_px = first.width;
  out.bands = first.bands;
  out.min_x = out.max_x = tiles.front().x;
  out.min_y = out.max_y = tiles.front().y;
  for (const Tile& t : tiles) {
    const TileShape s = shape_of(t.path);
    if (s.width != first.width || s.height != first.height || s.bands != first.bands) {
      std::ostringstream msg;
      msg << where << ": tiles of mixed size or bands at zoom " << out.zoom << " ('" << tiles.front().path << "' is "
          << first.width << " x " << first.height << " px, " << first.bands << " bands; '" << t.path << "' is "
          << s.width << " x " << s.height << ", " << s.bands << "): tiles of another zoom or source mixed in";
      throw Error(msg.str());
    }
    out.min_x = std::min(out.min_x, t.x), out.max_x = std::max(out.max_x, t.x);
    out.min_y = std::min(out.min_y, t.y), out.max_y = std::max(out.max_y, t.y);
  }
  out.tiles = std::move(tiles);
  return out;
}

std::string tile_folder_vrt(const TileFolder& f) {
  const std::vector<Tile>& tiles = f.tiles;
  const double res = mercator_metres_per_px(f.zoom, f.tile_px);
  const int width = (f.max_x - f.min_x + 1) * f.tile_px, height = (f.max_y - f.min_y + 1) * f.tile_px;
  const bool alpha_in_tiles = f.bands == 2 || f.bands == 4;
  const int colour_bands = alpha_in_tiles ? f.bands - 1 : f.bands;
  static const char* const kGrey[] = {"Gray"};
  static const char* const kRgb[] = {"Red", "Green", "Blue"};
  std::ostringstream x;
  x << std::setprecision(17);
  x << "<VRTDataset rasterXSize=\"" << width << "\" rasterYSize=\"" << height << "\">\n";
  x << "  <SRS>EPSG:3857</SRS>\n";
  x << "  <GeoTransform>" << -kMercatorHalfExtent + f.min_x * f.tile_px * res << ", " << res << ", 0, "
    << kMercatorHalfExtent - f.min_y * f.tile_px * res << ", 0, " << -res << "</GeoTransform>\n";
  const auto rect = [&](const Tile& t) {
    std::ostringstream r;
    r << "<SrcRect xOff=\"0\" yOff=\"0\" xSize=\"" << f.tile_px << "\" ySize=\"" << f.tile_px << "\"/>"
      << "<DstRect xOff=\"" << (t.x - f.min_x) * f.tile_px << "\" yOff=\"" << (t.y - f.min_y) * f.tile_px
      << "\" xSize=\"" << f.tile_px << "\" ySize=\"" << f.tile_px << "\"/>";
    return r.str();
  };
  for (int b = 1; b <= colour_bands + 1; ++b) {
    const bool alpha = b == colour_bands + 1;
    const char* interp = alpha ? "Alpha" : (colour_bands >= 3 ? kRgb[std::min(b, 3) - 1] : kGrey[0]);
    x << "  <VRTRasterBand dataType=\"Byte\" band=\"" << b << "\"><ColorInterp>" << interp << "</ColorInterp>\n";
    for (const Tile& t : tiles) {
      const std::string file = "<SourceFilename relativeToVRT=\"0\">" + xml_escaped(t.path) + "</SourceFilename>";
      if (alpha && !alpha_in_tiles) {
        // A tile without alpha is data wherever it is: 0 x band 1 + 255.
        x << "    <ComplexSource>" << file << "<SourceBand>1</SourceBand>" << rect(t)
          << "<ScaleOffset>255</ScaleOffset><ScaleRatio>0</ScaleRatio></ComplexSource>\n";
      } else {
        x << "    <SimpleSource>" << file << "<SourceBand>" << (alpha ? f.bands : b) << "</SourceBand>" << rect(t)
          << "</SimpleSource>\n";
      }
    }
    x << "  </VRTRasterBand>\n";
  }
  x << "</VRTDataset>\n";
  return x.str();
}

}  // namespace hopnav
