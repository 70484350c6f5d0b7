#pragma once
// Private to geo/: RAII around GDAL/OGR objects and GDAL's error reporting.
#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <memory>
#include <string>

namespace hopnav::gdal {

// GDAL prints errors to stderr by default; while one of these lives they are
// only recorded, so that we can put them into our own message.
class QuietErrors {
 public:
  QuietErrors() { CPLPushErrorHandler(CPLQuietErrorHandler); CPLErrorReset(); }
  ~QuietErrors() { CPLPopErrorHandler(); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  static std::string last_message() {
    const char* msg = CPLGetLastErrorMsg();
    return msg == nullptr ? std::string() : std::string(msg);
  }
};

// GDAL's errors on other threads (the warper's workers) go to its global
// handler, not to a QuietErrors of the calling thread: while one of these
// lives they are recorded instead of printed. One at a time per process.
class ThreadErrors {
 public:
  ThreadErrors();
  ~ThreadErrors();
  ThreadErrors(const ThreadErrors&) = delete;
  ThreadErrors& operator=(const ThreadErrors&) = delete;
  // The first failure recorded (empty: none).
  std::string first_failure() const;
};

struct TransformDeleter {
  void operator()(OGRCoordinateTransformation* t) const {
    OGRCoordinateTransformation::DestroyCT(t);
  }
};
using TransformPtr = std::unique_ptr<OGRCoordinateTransformation, TransformDeleter>;

void register_drivers_once();

// Opens a raster read-only; nullptr when GDAL cannot.
GDALDatasetUniquePtr open_raster(const std::string& path);

// Longitude first, latitude second, whatever the CRS's official axis order.
OGRSpatialReference wgs84_lonlat();

// A transform between two CRSs; raises hopnav::Error if PROJ has none.
TransformPtr make_transform(const OGRSpatialReference& from, const OGRSpatialReference& to);

}  // namespace hopnav::gdal
