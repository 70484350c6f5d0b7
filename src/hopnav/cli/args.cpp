#include "hopnav/cli/args.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include "hopnav/cli/huge_pages.hpp"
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

double parse_number(const std::string& text, const std::string& what) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
    // Reported below with the option's name.
  }
  throw Error(what + " expects a number, got '" + text + "'");
}

double Args::number(const std::string& name, double fallback) const {
  return has(name) ? parse_number(one(name), "--" + name) : fallback;
}

double Args::number(const std::string& name, double fallback, double min, double max) const {
  const double v = number(name, fallback);
  if (!(v >= min && v <= max)) {
    std::ostringstream range;
    range << "--" << name << " must be within [" << min << ", " << max << "], got " << v;
    throw Error(range.str());
  }
  return v;
}

std::int64_t Args::integer(const std::string& name, std::int64_t fallback, std::int64_t min, std::int64_t max) const {
  if (!has(name)) return fallback;
  const double v = number(name, 0.0, static_cast<double>(min), static_cast<double>(max));
  if (v != std::floor(v)) throw Error("--" + name + " expects a whole number, got '" + one(name) + "'");
  return static_cast<std::int64_t>(v);
}

std::vector<std::string> Args::list(const std::string& name, const std::string& fallback,
                                    const std::vector<std::string>& allowed) const {
  const std::vector<std::string> words = has(name) ? all(name) : std::vector<std::string>{fallback};
  std::vector<std::string> items;
  for (const auto& word : words) {
    std::istringstream in(word);
    for (std::string item; std::getline(in, item, ',');) {
      if (item.empty()) throw Error("--" + name + " has an empty item in '" + word + "'");
      if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), item) == allowed.end()) {
        std::string names;
        for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
        throw Error("--" + name + ": '" + item + "' is not one of: " + names);
      }
      items.push_back(item);
    }
  }
  if (items.empty()) throw Error("--" + name + " needs at least one item");
  return items;
}

std::vector<double> Args::numbers(const std::string& name, size_t count) const {
  const std::vector<std::string> items = list(name, "");
  if (items.size() != count) {
    throw Error("--" + name + " expects " + std::to_string(count) + " comma-separated numbers, got '" + one(name) + "'");
  }
  std::vector<double> v;
  for (const auto& item : items) v.push_back(parse_number(item, "--" + name));
  return v;
}

int run_main(const char* name, int argc, char** argv, const std::function<int(int, char**)>& body,
             int error_exit) {
  run_with_huge_pages(argv);
  try {
    return body(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return error_exit;
  }
}

}  // namespace hopnav::cli
