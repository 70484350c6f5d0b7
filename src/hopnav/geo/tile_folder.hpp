#pragma once
#include <string>
#include <vector>

namespace hopnav {

// A folder of web-map tiles, `{z}/{x}/{y}.png` (or .jpg/.jpeg/.webp), as
// gdal2tiles.py and field tools export them: spherical Mercator (EPSG:3857),
// y counted from the north (XYZ) or, when the folder holds gdal2tiles'
// tilemapresource.xml, from the south (TMS).
struct TileFolder {
  struct Tile {
    int x = 0, y = 0;  // XYZ numbering (TMS rows already flipped)
    std::string path;  // absolute
  };
  std::string folder;
  int zoom = 0;
  bool tms = false;
  int tile_px = 0;  // tiles are square, all of one size
  int bands = 0;    // of every tile
  int min_x = 0, max_x = 0, min_y = 0, max_y = 0;  // XYZ numbering at `zoom`
  std::vector<Tile> tiles;  // those present at `zoom` (missing ones are no data)
};

// True when `path` is a directory (then it can only be a tile folder).
bool is_tile_folder(const std::string& path);

// Reads a tile folder's layout at the coarsest zoom at least as fine as
// `px_per_m` (0: the finest zoom it holds). Raises hopnav::Error naming the
// folder or tile: no tiles, a geodetic (non-Mercator) tile set, tiles of
// mixed size or band count (tiles of another zoom mixed in), an unreadable tile.
TileFolder read_tile_folder(const std::string& folder, double px_per_m);

// A GDAL virtual raster (VRT XML) mosaicking the folder's tiles at their
// place, with an alpha band that is 0 where a tile is missing (or where the
// tile's own alpha says so). Open it with GDAL from a /vsimem/ file.
std::string tile_folder_vrt(const TileFolder& tiles);

}  // namespace hopnav
