#include "hopnav/sim/dataset.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {

const char* kCamHeader = "#t_ns,filename";
const char* kImuHeader = "#t_ns,qw,qx,qy,qz,wx,wy,wz";
const char* kAltHeader = "#t_ns,altitude_m";
const char* kGtHeader = "#t_ns,lat,lon,alt_m,roll,pitch,yaw,map_x_px,map_y_px";

class CsvWriter {
 public:
  CsvWriter(const std::string& file, const char* header) : file_(file), out_(file) {
    if (!out_) throw Error("dataset: cannot write '" + file + "'");
    out_ << header << "\n";
  }
  void row(const char* format, ...) __attribute__((format(printf, 2, 3))) {
    char buf[512];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    out_ << buf << "\n";
  }
  ~CsvWriter() { out_.flush(); }

 private:
  std::string file_;
  std::ofstream out_;
};

// Splits the data lines of a CSV with the expected header into fields.
std::vector<std::vector<std::string>> read_csv(const std::string& file, const char* header, size_t fields,
                                               std::vector<int>* line_numbers) {
  std::ifstream in(file);
  if (!in) throw Error("dataset: cannot open '" + file + "'");
  std::string line;
  if (!std::getline(in, line) || line != header) {
    throw Error("dataset: '" + file + "' line 1: expected the header '" + std::string(header) + "'");
  }
  std::vector<std::vector<std::string>> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) row.push_back(field);
    if (row.size() != fields) {
      throw Error("dataset: '" + file + "' line " + std::to_string(number) + ": expected " +
                  std::to_string(fields) + " fields, found " + std::to_string(row.size()));
    }
    rows.push_back(row);
    line_numbers->push_back(number);
  }
  return rows;
}

double number(const std::string& text, const std::string& file, int line) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (...) {
  }
  throw Error("dataset: '" + file + "' line " + std::to_string(line) + ": '" + text + "' is not a finite number");
}

std::int64_t stamp(const std::string& text, const std::string& file, int line, std::int64_t previous) {
  try {
    size_t used = 0;
    const long long v = std::stoll(text, &used);
    if (used == text.size() && v > previous) return v;
  } catch (...) {
  }
  throw Error("dataset: '" + file + "' line " + std::to_string(line) + ": time '" + text +
              "' is not an integer after the previous row's");
}

}  // namespace

void prepare_dataset_folder(const std::string& folder) {
  namespace fs = std::filesystem;
  for (const char* sub : {"cam0/data", "imu0", "alt0", "groundtruth"}) fs::create_directories(fs::path(folder) / sub);
}

void write_dataset_tables(const Dataset& d) {
  {
    CsvWriter cam(d.folder + "/cam0/data.csv", kCamHeader);
    for (const auto& f : d.frames) cam.row("%lld,%s", static_cast<long long>(f.t_ns), f.filename.c_str());
  }
  {
    CsvWriter imu(d.folder + "/imu0/data.csv", kImuHeader);
    for (const auto& s : d.imu) {
      imu.row("%lld,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f", static_cast<long long>(s.t_ns), s.attitude.w(),
              s.attitude.x(), s.attitude.y(), s.attitude.z(), s.body_rates.x(), s.body_rates.y(), s.body_rates.z());
    }
  }
  {
    CsvWriter alt(d.folder + "/alt0/data.csv", kAltHeader);
    for (const auto& s : d.altitude) alt.row("%lld,%.4f", static_cast<long long>(s.t_ns), s.altitude_m);
  }
  {
    CsvWriter gt(d.folder + "/groundtruth/data.csv", kGtHeader);
    for (const auto& g : d.groundtruth) {
      gt.row("%lld,%.9f,%.9f,%.4f,%.7f,%.7f,%.7f,%.3f,%.3f", static_cast<long long>(g.t_ns), g.lat, g.lon,
             g.alt_m, g.roll, g.pitch, g.yaw, g.map_x_px, g.map_y_px);
    }
  }
  std::ofstream(d.folder + "/meta.json") << d.meta.dump(2) << "\n";
}

Dataset read_dataset(const std::string& folder) {
  Dataset d;
  d.folder = folder;
  d.meta = read_json_file(folder + "/meta.json");
  std::vector<int> lines;
  std::string file = folder + "/cam0/data.csv";
  std::int64_t previous = -1;
  auto rows = read_csv(file, kCamHeader, 2, &lines);
  for (size_t i = 0; i < rows.size(); ++i) {
    previous = stamp(rows[i][0], file, lines[i], previous);
    if (rows[i][1].empty() || rows[i][1].find('/') != std::string::npos) {
      throw Error("dataset: '" + file + "' line " + std::to_string(lines[i]) + ": bad file name");
    }
    d.frames.push_back({previous, rows[i][1]});
  }
  lines.clear();
  file = folder + "/imu0/data.csv";
  previous = -1;
  rows = read_csv(file, kImuHeader, 8, &lines);
  for (size_t i = 0; i < rows.size(); ++i) {
    ImuSample s;
    previous = s.t_ns = stamp(rows[i][0], file, lines[i], previous);
    double v[7];
    for (int k = 0; k < 7; ++k) v[k] = number(rows[i][static_cast<size_t>(k) + 1], file, lines[i]);
    s.attitude = Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
    s.body_rates = {v[4], v[5], v[6]};
    d.imu.push_back(s);
  }
  lines.clear();
  file = folder + "/alt0/data.csv";
  previous = -1;
  rows = read_csv(file, kAltHeader, 2, &lines);
  for (size_t i = 0; i < rows.size(); ++i) {
    previous = stamp(rows[i][0], file, lines[i], previous);
    d.altitude.push_back({previous, number(rows[i][1], file, lines[i])});
  }
  lines.clear();
  file = folder + "/groundtruth/data.csv";
  previous = -1;
  rows = read_csv(file, kGtHeader, 9, &lines);
  for (size_t i = 0; i < rows.size(); ++i) {
    GroundTruthRecord g;
    previous = g.t_ns = stamp(rows[i][0], file, lines[i], previous);
    double v[8];
    for (int k = 0; k < 8; ++k) v[k] = number(rows[i][static_cast<size_t>(k) + 1], file, lines[i]);
    g.lat = v[0], g.lon = v[1], g.alt_m = v[2], g.roll = v[3], g.pitch = v[4], g.yaw = v[5];
    g.map_x_px = v[6], g.map_y_px = v[7];
    d.groundtruth.push_back(g);
  }
  return d;
}

}  // namespace hopnav
