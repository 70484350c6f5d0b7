#include "hopnav/geo/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "hopnav/core/error.hpp"

namespace hopnav {

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("geo: cannot write '" + path_ + "': " + std::strerror(errno));
}

OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!kept_) {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
}

void OutputFile::resize(size_t bytes) {
  if (::ftruncate(fd_, static_cast<off_t>(bytes)) != 0) fail("cannot size");
}

void OutputFile::write(size_t offset, const void* data, size_t bytes) {
  const auto* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd_, p, bytes, static_cast<off_t>(offset));
    if (n <= 0) fail("cannot write");
    p += n, offset += static_cast<size_t>(n), bytes -= static_cast<size_t>(n);
  }
}

void OutputFile::read(size_t offset, void* data, size_t bytes) const {
  auto* p = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pread(fd_, p, bytes, static_cast<off_t>(offset));
    if (n <= 0) fail("cannot read back");
    p += n, offset += static_cast<size_t>(n), bytes -= static_cast<size_t>(n);
  }
}

void OutputFile::write_rows(size_t base, int first_row, const cv::Mat& rows) {
  const size_t row_bytes = static_cast<size_t>(rows.cols) * rows.elemSize();
  for (int y = 0; y < rows.rows; ++y) write(base + static_cast<size_t>(first_row + y) * row_bytes, rows.ptr(y), row_bytes);
}

void OutputFile::read_rows(size_t base, int first_row, cv::Mat& rows) const {
  const size_t row_bytes = static_cast<size_t>(rows.cols) * rows.elemSize();
  for (int y = 0; y < rows.rows; ++y) read(base + static_cast<size_t>(first_row + y) * row_bytes, rows.ptr(y), row_bytes);
}

void OutputFile::keep_as(const std::string& final_path) {
  if (::fsync(fd_) != 0) fail("cannot flush");
  ::close(fd_);
  fd_ = -1;
  std::error_code ec;
  std::filesystem::rename(path_, final_path, ec);
  if (ec) throw Error("geo: cannot move the map file into '" + final_path + "': " + ec.message());
  kept_ = true;
}

void OutputFile::fail(const char* what) const {
  throw Error("geo: " + std::string(what) + " '" + path_ + "': " + std::strerror(errno));
}

}  // namespace hopnav
