#include "hopnav/geo/georaster.hpp"

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/gdal_handles.hpp"
#include "hopnav/geo/tile_folder.hpp"

namespace hopnav {
namespace gdal {

namespace {
// Source files a virtual raster keeps open at once (GDAL's default 100). A
// tile folder's strip reads every tile of one or two tile rows (124 for a
// 250 Mpx map at zoom 18); a tile closed by the pool drops its decoded
// pixels from the block cache and is inflated again by the next strip:
// 16.2 s with 100 against 13.0 s with 256 for a 250 Mpx folder (215 MiB
// peak RSS). 512 leaves room for maps 2x as wide, within the usual 1024 open files.
constexpr const char* kDatasetPoolSize = "512";
}  // namespace

void register_drivers_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Before any virtual raster opens its pool, and unless the user chose a size.
    if (CPLGetConfigOption("GDAL_MAX_DATASET_POOL_SIZE", nullptr) == nullptr) {
      CPLSetConfigOption("GDAL_MAX_DATASET_POOL_SIZE", kDatasetPoolSize);
    }
    GDALAllRegister();
  });
}

GDALDatasetUniquePtr open_raster(const std::string& path) {
  register_drivers_once();
  return GDALDatasetUniquePtr(GDALDataset::FromHandle(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
}

namespace {
std::mutex thread_errors_lock;
std::string thread_errors_first;

void record_thread_error(CPLErr level, CPLErrorNum, const char* message) {
  if (level < CE_Failure) return;
  const std::lock_guard<std::mutex> guard(thread_errors_lock);
  if (thread_errors_first.empty() && message != nullptr) thread_errors_first = message;
}
}  // namespace

ThreadErrors::ThreadErrors() {
  {
    const std::lock_guard<std::mutex> guard(thread_errors_lock);
    thread_errors_first.clear();
  }
  CPLSetErrorHandler(record_thread_error);
}

ThreadErrors::~ThreadErrors() { CPLSetErrorHandler(CPLDefaultErrorHandler); }

std::string ThreadErrors::first_failure() const {
  const std::lock_guard<std::mutex> guard(thread_errors_lock);
  return thread_errors_first;
}

OGRSpatialReference wgs84_lonlat() {
  OGRSpatialReference srs;
  srs.importFromEPSG(4326);
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

TransformPtr make_transform(const OGRSpatialReference& from, const OGRSpatialReference& to) {
  QuietErrors quiet;
  TransformPtr t(OGRCreateCoordinateTransformation(&from, &to));
  if (!t) throw Error("geo: no coordinate transformation available: " + QuietErrors::last_message());
  return t;
}

}  // namespace gdal

namespace {

// GDAL's PNG/JPEG drivers read a world file but not the .prj beside it; a
// reader that accepts "PNG + world file + .prj" must look for it itself.
std::string crs_from_prj_sidecar(const std::filesystem::path& raster) {
  std::filesystem::path prj = raster;
  prj.replace_extension(".prj");
  if (!std::filesystem::exists(prj)) return {};
  std::ifstream in(prj);
  std::stringstream text;
  text << in.rdbuf();
  OGRSpatialReference srs;
  gdal::QuietErrors quiet;
  if (srs.SetFromUserInput(text.str().c_str()) != OGRERR_NONE) {
    throw Error("geo: '" + raster.string() + "': CRS in '" + prj.string() +
                "' is not understood: " + gdal::QuietErrors::last_message());
  }
  char* wkt = nullptr;
  srs.exportToWkt(&wkt);
  std::string out = wkt == nullptr ? "" : wkt;
  CPLFree(wkt);
  return out;
}

}  // namespace

namespace {

// A tile folder as a GDAL virtual raster in memory (/vsimem/), kept for the
// process: every later open of the source reads it.
std::string tile_folder_dataset(const std::string& folder, double px_per_m) {
  const TileFolder tiles = read_tile_folder(folder, px_per_m);
  const std::string xml = tile_folder_vrt(tiles);
  static std::mutex lock;
  static int next = 0;
  const std::lock_guard<std::mutex> guard(lock);
  const std::string name = "/vsimem/hopnav_tiles_" + std::to_string(next++) + ".vrt";
  gdal::register_drivers_once();
  auto* buffer = static_cast<GByte*>(CPLMalloc(xml.size()));
  std::copy(xml.begin(), xml.end(), buffer);
  VSIFCloseL(VSIFileFromMemBuffer(name.c_str(), buffer, static_cast<vsi_l_offset>(xml.size()), TRUE));
  return name;
}

}  // namespace

RasterInfo inspect_raster(const std::string& path, double px_per_m) {
  if (!std::filesystem::exists(path)) throw Error("geo: map raster '" + path + "' does not exist");
  RasterInfo info;
  info.path = path;
  info.dataset = is_tile_folder(path) ? tile_folder_dataset(path, px_per_m) : path;
  gdal::QuietErrors quiet;
  GDALDatasetUniquePtr ds = gdal::open_raster(info.dataset);
  if (!ds) {
    throw Error("geo: '" + path + "' is not a raster GDAL can read: " +
                gdal::QuietErrors::last_message());
  }
  info.width = ds->GetRasterXSize();
  info.height = ds->GetRasterYSize();
  const int bands = ds->GetRasterCount();
  if (bands < 1 || info.width < 1 || info.height < 1) throw Error("geo: '" + path + "' has no pixels");
  info.has_alpha = bands > 1 && ds->GetRasterBand(bands)->GetColorInterpretation() == GCI_AlphaBand;
  info.colour_bands = bands - (info.has_alpha ? 1 : 0);
  for (int b = 1; b <= bands; ++b) {
    if (ds->GetRasterBand(b)->GetRasterDataType() != GDT_Byte) info.is_8bit = false;
  }
  if (ds->GetGeoTransform(info.geotransform.data()) != CE_None) {
    throw Error("geo: '" + path + "' has no georeference (no embedded geotransform, no world file)");
  }
  const double det = info.geotransform[1] * info.geotransform[5] -
                     info.geotransform[2] * info.geotransform[4];
  if (det == 0.0) throw Error("geo: '" + path + "' has a degenerate geotransform");

  if (const OGRSpatialReference* srs = ds->GetSpatialRef(); srs != nullptr && !srs->IsEmpty()) {
    char* wkt = nullptr;
    srs->exportToWkt(&wkt);
    info.crs_wkt = wkt == nullptr ? "" : wkt;
    CPLFree(wkt);
  } else {
    info.crs_wkt = crs_from_prj_sidecar(path);
  }
  if (info.crs_wkt.empty()) {
    throw Error("geo: '" + path + "' has a geotransform but no CRS (no embedded CRS, no .prj)");
  }
  return info;
}

}  // namespace hopnav
