#pragma once
#include <stdexcept>
#include <string>

namespace hopnav {

// Raised at the library's edges (files, configuration, arguments) with a
// message that names what was wrong, so callers can print it as it is.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace hopnav
