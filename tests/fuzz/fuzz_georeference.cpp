// A raster's georeference sidecars (world file and .prj), cut from the input
// at a NUL byte, beside a small valid PNG: inspection and the map built on
// them (GDAL reads the files; hopnav checks what it got).
#include <opencv2/imgcodecs.hpp>

#include "fuzz_support.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/georaster.hpp"
#include "hopnav/geo/map_builder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = hopnav::fuzz::scratch_folder("georeference");
  static const std::string png = [] {
    const std::string path = dir + "/tile.png";
    cv::Mat grey(16, 16, CV_8UC1);
    cv::randu(grey, 0, 255);
    cv::imwrite(path, grey);
    return path;
  }();
  const auto parts = hopnav::fuzz::split_parts(data, size, 2);
  hopnav::fuzz::write_file(dir + "/tile.pgw", parts[0]);
  hopnav::fuzz::write_file(dir + "/tile.prj", parts[1]);
  std::error_code ec;
  std::filesystem::remove(dir + "/tile.png.aux.xml", ec);  // GDAL's cache of the last run's answer
  try {
    (void)hopnav::inspect_raster(png);
    hopnav::MapOptions options;
    options.rasters = {png};
    // The fuzzer's memory budget (2 GiB): the bound itself is what is under
    // test when a sidecar asks for a huge grid.
    options.max_megapixels = 4.0;
    (void)hopnav::build_map(options);
  } catch (const hopnav::Error&) {
  }
  return 0;
}
