#include "cli_args.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "hopnav/core/error.hpp"

namespace hopnav::cli {

Args::Args(int argc, char** argv, const std::vector<std::string>& known) {
  std::string current;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.rfind("--", 0) == 0) {
      current = word.substr(2);
      if (std::find(known.begin(), known.end(), current) == known.end()) {
        throw Error("unknown option '" + word + "' (see --help)");
      }
      values_[current];
    } else if (current.empty()) {
      throw Error("unexpected argument '" + word + "' (see --help)");
    } else {
      values_[current].push_back(word);
    }
  }
}

std::vector<std::string> Args::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::one(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  if (it->second.size() != 1) throw Error("--" + name + " takes exactly one value");
  return it->second.front();
}

double Args::number(const std::string& name, double fallback) const {
  if (!has(name)) return fallback;
  const std::string text = one(name);
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw Error("");
    return v;
  } catch (...) {
    throw Error("--" + name + " expects a number, got '" + text + "'");
  }
}

int run_main(const char* name, int argc, char** argv, const std::function<int(int, char**)>& body,
             int error_exit) {
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return error_exit;
  }
}

}  // namespace hopnav::cli
