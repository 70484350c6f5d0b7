#pragma once
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hopnav/search/map_pyramid.hpp"

namespace hopnav {

struct LatLon {
  double lat = 0.0;  // degrees WGS84
  double lon = 0.0;
};

// The one metric grid every input is resampled onto: a transverse Mercator
// projection centred on the map (scale 1 at its centre), so grid north is
// true north at the centre and a pixel is 1/px_per_m metres there.
struct MapGrid {
  LatLon centre;          // origin of the local projection
  double px_per_m = 1.0;
  int width = 0;
  int height = 0;
  double origin_east = 0.0;   // local metres of the OUTER upper-left corner
  double origin_north = 0.0;

  std::string proj_definition() const;  // PROJ string of the local CRS
  bool operator==(const MapGrid& other) const;
};

// A georeferenced 8-bit grey map. Pixel coordinates follow OpenCV: integer
// (x, y) is the centre of column x, row y; (-0.5, -0.5) is the outer corner.
class Map {
 public:
  Map(MapGrid grid, cv::Mat grey, cv::Mat valid, std::vector<std::string> sources);
  // The same over pixels that `storage` keeps alive (a memory-mapped cache file).
  Map(MapGrid grid, cv::Mat grey, cv::Mat valid, std::vector<std::string> sources,
      std::shared_ptr<const void> storage);
  ~Map();
  Map(Map&&) noexcept;
  Map& operator=(Map&&) noexcept;
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  const MapGrid& grid() const { return grid_; }
  const cv::Mat& grey() const { return grey_; }    // CV_8UC1
  const cv::Mat& valid() const { return valid_; }  // CV_8UC1, 255 where some input covers
  // BGR 8-bit when built with MapOptions::colour from colour inputs, else empty.
  const cv::Mat& colour() const { return colour_; }
  void set_colour(cv::Mat bgr);
  // Halved copies kept with the map (a map file's), for the global search's
  // coarse level; empty when the map has none (the search then makes its own).
  const std::vector<PyramidLevel>& levels() const { return levels_; }
  void set_levels(std::vector<PyramidLevel> levels);
  const std::vector<std::string>& sources() const { return sources_; }
  int width() const { return grid_.width; }
  int height() const { return grid_.height; }
  double px_per_m() const { return grid_.px_per_m; }

  // Local projected metres (east, north) of a map pixel, and back.
  cv::Point2d pixel_to_local(cv::Point2d pixel) const;
  cv::Point2d local_to_pixel(cv::Point2d east_north) const;

  // Through PROJ, both directions; safe from several threads (serialised).
  LatLon pixel_to_latlon(cv::Point2d pixel) const;
  cv::Point2d latlon_to_pixel(LatLon position) const;
  // Many at once (one lock, one PROJ call); NaN where a point cannot be projected.
  std::vector<cv::Point2d> latlon_to_pixels(const std::vector<LatLon>& positions) const;

 private:
  struct Projection;
  MapGrid grid_;
  cv::Mat grey_;
  cv::Mat valid_;
  cv::Mat colour_;
  std::vector<PyramidLevel> levels_;
  std::vector<std::string> sources_;
  std::shared_ptr<const void> storage_;  // owns grey_/valid_'s pixels when they are not cv-owned
  std::unique_ptr<Projection> projection_;
};

}  // namespace hopnav
