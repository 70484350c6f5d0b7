#include "hopnav/geo/strip_remapper.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// Map pixels between exactly transformed ones: the places between are
// interpolated bilinearly. Over 16 px of a map (5 m at 3 px/m) web Mercator
// or UTM against the map's local transverse Mercator bends by far less than
// the 1/32 px to which cv::remap resolves a place.
constexpr int kLatticePx = 16;
// A strip is resampled in blocks of at most this many map columns, so that
// a block's source window stays within the 16-bit coordinates cv::remap
// works in, and its buffers small.
constexpr int kBlockColumns = 4096;
// A source finer than the map by more than this (bilinear asked for it
// anyway) goes to GDAL's warper, which reads it at the resolution it needs:
// remap would read a window of up to its square times the block's pixels.
constexpr double kMaxSourceFinerBy = 1.5;
// The window a block may read, in the block's pixels: that square and the
// transformation's local stretch, a guard against an unforeseen geometry.
constexpr double kMaxWindowShare = 4.0;
// Spherical ("web") Mercator, the CRS of MBTiles, GeoPackage tiles and tile folders.
constexpr int kWebMercatorEpsg = 3857;

// Lattice positions along one axis of n pixels: 0, step, 2 step, ..., n - 1.
std::vector<int> lattice_of(int n) {
  std::vector<int> at;
  for (int i = 0; i < n - 1; i += kLatticePx) at.push_back(i);
  at.push_back(n - 1);
  if (at.size() == 1) at.push_back(n - 1);  // one pixel: a degenerate interval
  return at;
}

// Where each lattice node of a block (map columns [first_col, first_col + cols)
// of the strip) falls on the source, in GDAL pixel coordinates (0: the outer
// edge of the first pixel). Empty when PROJ cannot transform every node.
struct Lattice {
  std::vector<int> rows, cols;      // in the block
  std::vector<double> x, y;         // rows.size() x cols.size(), row-major
};

bool place_lattice(Lattice& l, const MapGrid& grid, int first_col, int cols, OGRCoordinateTransformation& to_source,
                   const std::array<double, 6>& inverse) {
  l.rows = lattice_of(grid.height);
  l.cols = lattice_of(cols);
  const size_t n = l.rows.size() * l.cols.size();
  l.x.resize(n), l.y.resize(n);
  std::vector<int> ok(n, 0);
  for (size_t i = 0; i < l.rows.size(); ++i) {
    for (size_t j = 0; j < l.cols.size(); ++j) {
      const size_t k = i * l.cols.size() + j;
      l.x[k] = grid.origin_east + (first_col + l.cols[j] + 0.5) / grid.px_per_m;
      l.y[k] = grid.origin_north - (l.rows[i] + 0.5) / grid.px_per_m;
    }
  }
  if (!to_source.Transform(static_cast<int>(n), l.x.data(), l.y.data(), nullptr, ok.data())) return false;
  if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return false;
  for (size_t k = 0; k < n; ++k) {
    const double e = l.x[k], north = l.y[k];
    l.x[k] = inverse[0] + inverse[1] * e + inverse[2] * north;
    l.y[k] = inverse[3] + inverse[4] * e + inverse[5] * north;
  }
  return true;
}

// The source pixels a block reads: the lattice's box (bilinear interpolation
// stays inside its nodes' box) and the interpolation's neighbours, on the raster.
cv::Rect window_of(const Lattice& l, int source_width, int source_height) {
  const auto [min_x, max_x] = std::minmax_element(l.x.begin(), l.x.end());
  const auto [min_y, max_y] = std::minmax_element(l.y.begin(), l.y.end());
  const int x0 = std::max(0, static_cast<int>(std::floor(*min_x)) - 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(*min_y)) - 1);
  const int x1 = std::min(source_width, static_cast<int>(std::ceil(*max_x)) + 2);
  const int y1 = std::min(source_height, static_cast<int>(std::ceil(*max_y)) + 2);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

// The lattice interpolated to every pixel of the block: cv::remap's maps
// (OpenCV pixel coordinates in the window: pixel centres at integers) and
// whether each pixel's centre lies on the source raster.
void fill_maps(const Lattice& l, cv::Rect window, cv::Size source, cv::Mat& map_x, cv::Mat& map_y, cv::Mat& inside) {
  const int rows = l.rows.back() + 1, cols = l.cols.back() + 1;
  map_x.create(rows, cols, CV_32F), map_y.create(rows, cols, CV_32F), inside.create(rows, cols, CV_8U);
  const size_t nc = l.cols.size();
  std::vector<double> row_x(nc), row_y(nc);
  size_t i = 0;
  for (int r = 0; r < rows; ++r) {
    while (i + 2 < l.rows.size() && r > l.rows[i + 1]) ++i;
    const int span = l.rows[i + 1] - l.rows[i];
    const double t = span > 0 ? static_cast<double>(r - l.rows[i]) / span : 0.0;
    for (size_t j = 0; j < nc; ++j) {
      const size_t a = i * nc + j, b = (i + 1) * nc + j;
      row_x[j] = l.x[a] + t * (l.x[b] - l.x[a]);
      row_y[j] = l.y[a] + t * (l.y[b] - l.y[a]);
    }
    float* mx = map_x.ptr<float>(r);
    float* my = map_y.ptr<float>(r);
    uchar* in = inside.ptr<uchar>(r);
    size_t j = 0;
    for (int c = 0; c < cols; ++c) {
      while (j + 2 < nc && c > l.cols[j + 1]) ++j;
      const int width = l.cols[j + 1] - l.cols[j];
      const double u = width > 0 ? static_cast<double>(c - l.cols[j]) / width : 0.0;
      const double px = row_x[j] + u * (row_x[j + 1] - row_x[j]);
      const double py = row_y[j] + u * (row_y[j + 1] - row_y[j]);
      in[c] = (px >= 0.0 && px < source.width && py >= 0.0 && py < source.height) ? 255 : 0;
      mx[c] = static_cast<float>(px - 0.5 - window.x);
      my[c] = static_cast<float>(py - 0.5 - window.y);
    }
  }
}

// The bands asked, of one window, in one read: a tile format decodes each
// tile once for all of them (band by band, PNG tiles are inflated again).
std::vector<cv::Mat> read_bands(const SourceRaster& r, GDALDataset* src, std::vector<int> bands, cv::Rect w) {
  cv::Mat all(static_cast<int>(bands.size()) * w.height, w.width, CV_32F);
  const GSpacing pixel = sizeof(float), line = pixel * w.width, band = line * w.height;
  if (src->RasterIO(GF_Read, w.x, w.y, w.width, w.height, all.data, w.width, w.height, GDT_Float32,
                    static_cast<int>(bands.size()), bands.data(), pixel, line, band, nullptr) != CE_None) {
    throw Error("geo: '" + r.info.path + "' cannot be read (truncated or damaged?): " +
                gdal::QuietErrors::last_message());
  }
  std::vector<cv::Mat> out;
  for (size_t b = 0; b < bands.size(); ++b) out.push_back(all.rowRange(static_cast<int>(b) * w.height,
                                                                       static_cast<int>(b + 1) * w.height));
  return out;
}

cv::Mat resampled(const cv::Mat& source, const cv::Mat& fixed_xy, const cv::Mat& fixed_fraction) {
  cv::Mat out;
  cv::remap(source, out, fixed_xy, fixed_fraction, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}
}  // namespace

bool is_web_mercator(const OGRSpatialReference& crs) {
  OGRSpatialReference web;
  web.importFromEPSG(kWebMercatorEpsg);
  return crs.IsSame(&web) != 0;
}

bool can_remap(const SourceRaster& r, GDALDataset* src, const MapOptions& options, const std::string& method,
               double source_finer_by) {
  if (method != "bilinear" || options.nodata || src == nullptr || !(source_finer_by <= kMaxSourceFinerBy)) return false;
  if (!is_web_mercator(r.crs)) return false;
  const int bands = src->GetRasterCount();
  if (bands < 1 || bands > 4 || r.info.colour_bands < 1) return false;
  for (int b = 1; b <= bands; ++b) {
    int has_nodata = 0;
    src->GetRasterBand(b)->GetNoDataValue(&has_nodata);
    if (has_nodata != 0) return false;
  }
  // A mask of the file's own (an internal or .msk mask) is a validity GDAL honours.
  const int flags = src->GetRasterBand(1)->GetMaskFlags();
  const bool expected = r.info.has_alpha ? (flags & GMF_ALPHA) != 0 : flags == GMF_ALL_VALID;
  return expected;
}

Warped remap_onto(const SourceRaster& r, GDALDataset* src, const MapGrid& grid, const OGRSpatialReference& local,
                  const MapOptions& options) {
  gdal::QuietErrors quiet;
  const gdal::TransformPtr to_source = gdal::make_transform(local, r.crs);
  std::array<double, 6> inverse{};
  if (!GDALInvGeoTransform(const_cast<double*>(r.info.geotransform.data()), inverse.data())) {
    throw Error("geo: '" + r.info.path + "' has a geotransform that cannot be inverted");
  }
  const bool colour = r.info.colour_bands >= 3;
  const cv::Size source(src->GetRasterXSize(), src->GetRasterYSize());
  Warped w;
  w.grey = cv::Mat(grid.height, grid.width, CV_32F, cv::Scalar(0));
  w.valid = cv::Mat(grid.height, grid.width, CV_8U, cv::Scalar(0));
  if (colour && options.colour) w.bgr = cv::Mat(grid.height, grid.width, CV_32FC3, cv::Scalar::all(0));
  for (int first_col = 0; first_col < grid.width; first_col += kBlockColumns) {
    const int cols = std::min(kBlockColumns, grid.width - first_col);
    const cv::Rect block(first_col, 0, cols, grid.height);
    Lattice lattice;
    if (!place_lattice(lattice, grid, first_col, cols, *to_source, inverse)) {
      throw Error("geo: '" + r.info.path + "': the map grid cannot be transformed into its CRS");
    }
    const cv::Rect window = window_of(lattice, source.width, source.height);
    if (window.area() == 0) continue;  // the block misses the source
    if (window.area() > kMaxWindowShare * block.area()) {
      throw Error("geo: '" + r.info.path + "' maps onto a source window of " + std::to_string(window.area()) +
                  " px for a block of " + std::to_string(block.area()) + " (internal: can_remap should have refused it)");
    }
    cv::Mat map_x, map_y, inside, fixed_xy, fixed_fraction;
    fill_maps(lattice, window, source, map_x, map_y, inside);
    // One conversion to remap's fixed-point form serves every band.
    cv::convertMaps(map_x, map_y, fixed_xy, fixed_fraction, CV_16SC2);
    std::vector<int> bands = {1};
    if (colour) bands = {1, 2, 3};
    if (r.info.has_alpha) bands.push_back(src->GetRasterCount());
    const std::vector<cv::Mat> read = read_bands(r, src, bands, window);
    cv::Mat valid = inside;
    if (r.info.has_alpha) valid = inside & (resampled(read.back(), fixed_xy, fixed_fraction) >= kOpaqueResampledAlpha);
    valid.copyTo(w.valid(block));
    if (colour) {
      const cv::Mat &red = read[0], &green = read[1], &blue = read[2];
      // Luma before resampling: both are linear, so it equals luma after.
      resampled(luma_of(red, green, blue), fixed_xy, fixed_fraction).copyTo(w.grey(block));
      if (options.colour) {
        cv::Mat bgr;
        cv::merge(std::vector<cv::Mat>{resampled(blue, fixed_xy, fixed_fraction),
                                       resampled(green, fixed_xy, fixed_fraction),
                                       resampled(red, fixed_xy, fixed_fraction)},
                  bgr);
        bgr.copyTo(w.bgr(block));
      }
    } else {
      resampled(read[0], fixed_xy, fixed_fraction).copyTo(w.grey(block));
    }
  }
  return w;
}

}  // namespace hopnav
