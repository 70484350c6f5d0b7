// Every raster set of ../shared/data loads onto a metric grid, and its known
// corner coordinates (from the set's NOTES.md) land where the data begins.
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "support/map_checks.hpp"
#include "support/test_data.hpp"

using hopnav::LatLon;
using hopnav::test::valid_at;
using hopnav::test::shared_path;

namespace {

LatLon utm_to_latlon(int epsg, double east, double north) {
  OGRSpatialReference utm, wgs;
  utm.importFromEPSG(epsg);
  wgs.importFromEPSG(4326);
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> t(OGRCreateCoordinateTransformation(&utm, &wgs));
  double x = east, y = north;
  t->Transform(1, &x, &y);
  return {y, x};
}

hopnav::Map load(const std::vector<std::string>& rasters, double px_per_m, std::optional<double> nodata = {}) {
  hopnav::MapOptions o;
  for (const auto& r : rasters) o.rasters.push_back(shared_path(r));
  o.px_per_m = px_per_m;
  o.nodata = nodata;
  return hopnav::build_map(o);
}


// `margin` map px inside the corner is data, `margin` px outside is not.
void expect_corner(const hopnav::Map& map, LatLon corner, cv::Point2d towards_inside, double margin,
                   const std::string& what) {
  const cv::Point2d p = map.latlon_to_pixel(corner);
  const cv::Point2d step = towards_inside / cv::norm(towards_inside) * margin;
  EXPECT_TRUE(valid_at(map, p + step)) << what << " at " << p;
  EXPECT_FALSE(valid_at(map, p - step)) << what << " at " << p;
}

struct TurkuTile {
  const char* name;
  LatLon upper_left, lower_right;  // outer corners, NOTES.md (gdalinfo)
};

const TurkuTile kTurku[] = {
    {"sat_map_00", {60.403962, 22.460441}, {60.402409, 22.464059}},
    {"sat_map_01", {60.403963, 22.464054}, {60.402409, 22.467672}},
    {"sat_map_02", {60.402410, 22.460440}, {60.400857, 22.464058}},
    {"sat_map_03", {60.402412, 22.464056}, {60.400859, 22.467674}},
    {"sat_map_04", {60.402412, 22.467673}, {60.400859, 22.471291}},
    {"sat_map_05", {60.403962, 22.467672}, {60.402408, 22.471290}},
    {"sat_map_06", {60.405516, 22.460443}, {60.403962, 22.464061}},
    {"sat_map_08", {60.405512, 22.467667}, {60.403959, 22.471285}},
    {"sat_map_11", {60.407064, 22.467667}, {60.405511, 22.471285}},
    {"sat_map_12", {60.408617, 22.460445}, {60.407064, 22.464063}},
    {"sat_map_13", {60.408619, 22.464056}, {60.407066, 22.467674}},
    {"sat_map_14", {60.408616, 22.467670}, {60.407063, 22.471288}},
};

}  // namespace

TEST(SharedMaps, TurkuTilesLandOnTheirCorners) {
  HOPNAV_REQUIRE_SHARED_DATA();
  for (const auto& tile : kTurku) {
    // World file + .prj (through GDAL's .aux.xml), Web-Mercator screenshots in lon/lat.
    const hopnav::Map map = load({std::string("turku/") + tile.name + ".png"}, 1.0);
    const cv::Point2d ul = map.latlon_to_pixel(tile.upper_left);
    const cv::Point2d lr = map.latlon_to_pixel(tile.lower_right);
    EXPECT_NEAR(ul.x, -0.5, 0.6) << tile.name;
    EXPECT_NEAR(ul.y, -0.5, 0.6) << tile.name;
    // At 1 px/m, the ground size of the tile (199.4 x 173.0-173.1 m, NOTES.md).
    EXPECT_NEAR(lr.x - ul.x, 199.4, 0.15) << tile.name;
    EXPECT_NEAR(lr.y - ul.y, 173.05, 0.15) << tile.name;
    EXPECT_EQ(map.width(), 200) << tile.name;  // the grid just encloses the tile
    EXPECT_EQ(map.height(), 174) << tile.name;
  }
}

TEST(SharedMaps, TurkuBlockMosaicsTilesOfDifferentScales) {
  HOPNAV_REQUIRE_SHARED_DATA();
  const hopnav::Map map = load({"turku/sat_map_00.png", "turku/sat_map_01.png", "turku/sat_map_05.png",
                                "turku/sat_map_02.png", "turku/sat_map_03.png", "turku/sat_map_04.png"},
                               3.15);
  EXPECT_NEAR(map.width() / 3.15, 597.0, 3.0);
  EXPECT_NEAR(map.height() / 3.15, 346.0, 3.0);
  // Seams meet to within a pixel: the interior has no holes.
  const cv::Rect interior(4, 4, map.width() - 8, map.height() - 8);
  EXPECT_GT(cv::countNonZero(map.valid()(interior)), 0.999 * interior.area());
  const cv::Point2d seam = map.latlon_to_pixel({60.4024, 22.4641});  // the four-tile corner
  EXPECT_TRUE(valid_at(map, seam));
}

TEST(SharedMaps, LevirTilesLandOnTheirUtmCorners) {
  HOPNAV_REQUIRE_SHARED_DATA();
  struct Tile {
    int n;
    double east, north;  // outer UL corner, UTM 14N (NOTES.md)
  };
  for (const Tile t : {Tile{1, 595840.255, 3337065.176}, Tile{2, 596352.255, 3337065.176},
                       Tile{3, 597958.635, 3335864.079}, Tile{4, 596376.818, 3335241.257},
                       Tile{5, 595323.942, 3334623.257}}) {
    for (const char* date : {"A", "B", "label"}) {
      const std::string name = std::string("levir-buda/") + date + "/test_" + std::to_string(t.n) + ".png";
      const hopnav::Map map = load({name}, 0.5);
      EXPECT_NEAR(map.px_per_m(), 0.5, 0.0);
      expect_corner(map, utm_to_latlon(32614, t.east, t.north), {1, 1}, 1.5, name + " UL");
      expect_corner(map, utm_to_latlon(32614, t.east + 512, t.north - 512), {-1, -1}, 1.5, name + " LR");
    }
  }
}

TEST(SharedMaps, LevirPairJoinsIntoOneMapCentredOnItsBoxes) {
  HOPNAV_REQUIRE_SHARED_DATA();
  const hopnav::Map map = load({"levir-buda/A/test_1.png", "levir-buda/A/test_2.png"}, 0.0);
  EXPECT_NEAR(map.px_per_m(), 2.0, 0.002);  // the finest input: 0.5 m (UTM scale 0.9996 at 98 W)
  // The pair is centred on the centre of the union of its STANet boxes (NOTES.md).
  const cv::Point2d c = map.latlon_to_pixel({30.158841, -97.999417});
  const cv::Point2d middle(map.width() / 2.0 - 0.5, map.height() / 2.0 - 0.5);
  EXPECT_LT(cv::norm(c - middle) / map.px_per_m(), 10.0);
  // No gap at the seam between the two tiles.
  const cv::Point2d seam_top = map.latlon_to_pixel(utm_to_latlon(32614, 596352.255, 3337060.0));
  const cv::Point2d seam_bottom = map.latlon_to_pixel(utm_to_latlon(32614, 596352.255, 3336558.0));
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    EXPECT_TRUE(valid_at(map, seam_top + t * (seam_bottom - seam_top))) << t;
  }
}

TEST(SharedMaps, SentinelJpeg2000AndGeoTiffGiveTheSameMap) {
  HOPNAV_REQUIRE_SHARED_DATA();
  struct Pair {
    const char* jp2;
    const char* tif;
    double east0, north0, east1, north1;  // outer corners (NOTES.md)
  };
  for (const Pair p : {Pair{"sentinel2-pair/ref_S2A_20160608T153121_T33UUU_sub.jp2",
                            "sentinel2-pair/geotiff/ref_S2A_20160608T153121_T33UUU_sub.tif", 330000,
                            5862000, 354000, 5830000},
                       Pair{"sentinel2-pair/tgt_S2A_20160529T153631_T33UUU_sub.jp2",
                            "sentinel2-pair/geotiff/tgt_S2A_20160529T153631_T33UUU_sub.tif", 335440,
                            5866490, 356180, 5834970}}) {
    const hopnav::Map jp2 = load({p.jp2}, 0.0, 0.0);
    const hopnav::Map tif = load({p.tif}, 0.0, 0.0);
    EXPECT_NEAR(jp2.px_per_m(), 0.1, 1e-4);
    ASSERT_TRUE(jp2.grid() == tif.grid());
    cv::Mat diff;
    cv::absdiff(jp2.grey(), tif.grey(), diff);
    EXPECT_EQ(cv::countNonZero(diff), 0) << p.jp2;
    // 0 is "no data" outside the footprint, so the corners themselves may be
    // empty: check that the bounds enclose all data, and that the raster's
    // centre has data.
    const cv::Point2d ul = tif.latlon_to_pixel(utm_to_latlon(32633, p.east0, p.north0));
    const cv::Point2d lr = tif.latlon_to_pixel(utm_to_latlon(32633, p.east1, p.north1));
    EXPECT_FALSE(valid_at(tif, ul - cv::Point2d(2, 2)));
    EXPECT_FALSE(valid_at(tif, lr + cv::Point2d(2, 2)));
    EXPECT_TRUE(valid_at(tif, (ul + lr) / 2));
    EXPECT_FALSE(valid_at(tif, tif.latlon_to_pixel(utm_to_latlon(32633, p.east1 + 20, p.north0 + 20))));
    EXPECT_FALSE(valid_at(tif, tif.latlon_to_pixel(utm_to_latlon(32633, p.east0 - 20, p.north1 - 20))));
  }
}

TEST(SharedMaps, PuertoRicoGeoTiffsLandOnTheirCorners) {
  HOPNAV_REQUIRE_SHARED_DATA();
  for (const char* name : {"puerto-rico/pre/tile_0_107.tif", "puerto-rico/post/tile_0_107.tif"}) {
    const hopnav::Map map = load({name}, 0.0);
    EXPECT_NEAR(map.px_per_m(), 1.0 / 0.30518, 0.01);
    expect_corner(map, utm_to_latlon(32619, 796698.000, 2028907.469), {1, 1}, 1.5, name);
    expect_corner(map, utm_to_latlon(32619, 796854.250, 2028751.219), {-1, -1}, 1.5, name);
    EXPECT_NEAR(map.grid().centre.lat, 18.329, 0.001);  // "about 18.329 N, 66.193 W"
    EXPECT_NEAR(map.grid().centre.lon, -66.193, 0.001);
  }
}

TEST(SharedMaps, UnreferencedDroneFrameIsAClearError) {
  HOPNAV_REQUIRE_SHARED_DATA();
  try {
    load({"caliterra-frames/frames/IMG_9354.jpg"}, 0.0);
    FAIL() << "a frame without georeference loaded as a map";
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("IMG_9354.jpg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no georeference"), std::string::npos) << e.what();
  }
}
