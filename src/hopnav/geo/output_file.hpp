#pragma once
// Private to geo/: a file written and read back at byte offsets (the map
// file while it is made), removed unless kept under its final name.
#include <opencv2/core.hpp>
#include <string>

namespace hopnav {

class OutputFile {
 public:
  explicit OutputFile(std::string path);  // created (truncated) now
  ~OutputFile();                          // removes the file unless kept
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void resize(size_t bytes);
  void write(size_t offset, const void* data, size_t bytes);
  void read(size_t offset, void* data, size_t bytes) const;
  // Rows of a raster stored row after row at `base` (rows.cols x elemSize bytes each).
  void write_rows(size_t base, int first_row, const cv::Mat& rows);
  void read_rows(size_t base, int first_row, cv::Mat& rows) const;
  // Flushed to disk and renamed to `final_path` (atomic on one file system).
  void keep_as(const std::string& final_path);

 private:
  [[noreturn]] void fail(const char* what) const;
  std::string path_;
  int fd_ = -1;
  bool kept_ = false;
};

}  // namespace hopnav
