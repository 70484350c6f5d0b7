#pragma once
#include <filesystem>
#include <string>

namespace hopnav {

// A path from a configuration file: relative ones resolve from the file's
// folder `base_dir`; empty and absolute paths stay as they are.
inline std::string resolve_path(const std::string& path, const std::string& base_dir) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace hopnav
