#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopnav/sim/sensors.hpp"

namespace hopnav {

// The dataset folder (../shared/docs/evaluation.md), EuRoC/ASL-style:
//   meta.json, cam0/data.csv + cam0/data/<t_ns>.png, imu0/data.csv,
//   alt0/data.csv, groundtruth/data.csv.
struct FrameRecord {
  std::int64_t t_ns = 0;
  std::string filename;  // relative to cam0/data/
};

struct GroundTruthRecord {
  std::int64_t t_ns = 0;
  double lat = 0, lon = 0, alt_m = 0;
  double roll = 0, pitch = 0, yaw = 0;
  double map_x_px = 0, map_y_px = 0;
};

struct Dataset {
  std::string folder;
  nlohmann::json meta;
  std::vector<FrameRecord> frames;
  std::vector<ImuSample> imu;
  std::vector<AltitudeSample> altitude;
  std::vector<GroundTruthRecord> groundtruth;

  std::string frame_path(const FrameRecord& f) const { return folder + "/cam0/data/" + f.filename; }
};

// Writes the CSVs and meta.json of `d` into d.folder (frames are written by
// the caller as it renders them, into cam0/data/). Numbers are printed with
// fixed precision, so equal inputs give byte-identical files.
void write_dataset_tables(const Dataset& d);
void prepare_dataset_folder(const std::string& folder);

// The first `frames` frames of a flight: their ground truth, and the sensor
// samples up to `sensor_margin_ns` after the last of them (so it ends there,
// and the last frame still has samples after it to interpolate with).
void keep_first_frames(Dataset& d, size_t frames, std::int64_t sensor_margin_ns = 1000000000);
// Keeps frames [first, first + count) with their ground truth, and the
// sensor samples from `sensor_margin_ns` before the first to as long after
// the last (a replay that starts mid-flight).
void keep_frames(Dataset& d, size_t first, size_t count, std::int64_t sensor_margin_ns = 1000000000);

// Reads a dataset folder back, checking every header, field count, number
// and time order; errors name the file and line.
Dataset read_dataset(const std::string& folder);

}  // namespace hopnav
