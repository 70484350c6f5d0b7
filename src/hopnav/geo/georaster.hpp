#pragma once
#include <array>
#include <string>

namespace hopnav {

// What the map builder needs to know of one input raster before warping it.
struct RasterInfo {
  std::string path;     // as the user named it (in messages)
  std::string dataset;  // what GDAL opens: the path, or a tile folder's virtual raster
  int width = 0;
  int height = 0;
  int colour_bands = 0;    // bands without the alpha band
  bool has_alpha = false;  // last band is an alpha (transparency) band
  bool is_8bit = true;     // every band is Byte
  std::array<double, 6> geotransform{};  // GDAL convention: outer pixel corners
  std::string crs_wkt;                   // from the file, or from a .prj beside it
};

// Opens `path` with GDAL and reads its georeference: any raster GDAL reads
// (GeoTIFF/COG, VRT, JPEG2000, PNG/JPEG + world file + .prj, MBTiles,
// GeoPackage tiles), or a folder of {z}/{x}/{y} tiles (geo/tile_folder.hpp;
// its zoom chosen for `px_per_m`, 0: the finest). Raises hopnav::Error naming
// the file when it is missing, unreadable, has no geotransform (no embedded
// georeference and no world file), or no known CRS.
RasterInfo inspect_raster(const std::string& path, double px_per_m = 0.0);

}  // namespace hopnav
