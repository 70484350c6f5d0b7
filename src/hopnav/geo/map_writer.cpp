#include "hopnav/geo/map_writer.hpp"

#include <vector>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/gdal_handles.hpp"

namespace hopnav {

void write_map_geotiff(const Map& map, const std::string& path) {
  gdal::register_drivers_once();
  gdal::QuietErrors quiet;
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (gtiff == nullptr) throw Error("geo: GDAL has no GTiff driver");
  const char* creation[] = {"TILED=YES", "COMPRESS=DEFLATE", "PREDICTOR=2", "NUM_THREADS=ALL_CPUS",
                            "BIGTIFF=IF_SAFER", nullptr};
  GDALDatasetUniquePtr out(gtiff->Create(path.c_str(), map.width(), map.height(), 1, GDT_Byte,
                                         const_cast<char**>(creation)));
  if (!out) throw Error("geo: cannot create '" + path + "': " + gdal::QuietErrors::last_message());
  const MapGrid& g = map.grid();
  double gt[6] = {g.origin_east, 1.0 / g.px_per_m, 0.0, g.origin_north, 0.0, -1.0 / g.px_per_m};
  out->SetGeoTransform(gt);
  OGRSpatialReference local;
  local.importFromProj4(g.proj_definition().c_str());
  out->SetSpatialRef(&local);
  // Invalid pixels become the nodata value; a valid 0 is lifted to 1 so it
  // stays data.
  cv::Mat grey = cv::max(map.grey(), 1);
  grey.setTo(0, map.valid() == 0);
  GDALRasterBand* band = out->GetRasterBand(1);
  band->SetNoDataValue(0.0);
  if (band->RasterIO(GF_Write, 0, 0, map.width(), map.height(), grey.data, map.width(), map.height(),
                     GDT_Byte, 0, static_cast<GSpacing>(grey.step)) != CE_None) {
    throw Error("geo: writing '" + path + "' failed: " + gdal::QuietErrors::last_message());
  }
  CPLErrorReset();
  out.reset();  // closing writes the last tiles
  if (CPLGetLastErrorType() >= CE_Failure) {
    throw Error("geo: closing '" + path + "' failed: " + gdal::QuietErrors::last_message());
  }
}

}  // namespace hopnav
