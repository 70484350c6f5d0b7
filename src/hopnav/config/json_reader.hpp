#pragma once
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace hopnav {

// Reads one JSON object of options with validation. Every getter takes the
// current (default) value, which stays when the key is absent. A wrong type,
// an out-of-range value or (on finish()) a key nobody asked for raises
// hopnav::Error naming the full key, e.g. "search.particles".
class JsonReader {
 public:
  JsonReader(const nlohmann::json& object, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key, double current, double min, double max);
  // Like number(), but JSON null clears the value.
  std::optional<double> optional_number(const std::string& key, std::optional<double> current,
                                        double min, double max);
  int integer(const std::string& key, int current, int min, int max);
  // [low, high] with min <= low <= high <= max.
  std::array<double, 2> number_pair(const std::string& key, std::array<double, 2> current,
                                    double min, double max);
  bool boolean(const std::string& key, bool current);
  std::string choice(const std::string& key, const std::string& current,
                     const std::vector<std::string>& allowed);
  std::string text(const std::string& key, const std::string& current);
  std::vector<std::string> texts(const std::string& key, const std::vector<std::string>& current);
  // A nested object; absent keys give an empty object.
  JsonReader child(const std::string& key);

  // Rejects keys that no getter asked for: a typo must not pass silently.
  void finish() const;

  std::string key_path(const std::string& key) const;

 private:
  const nlohmann::json* find(const std::string& key);

  const nlohmann::json& object_;
  std::string path_;
  std::set<std::string> used_;
};

// Parses a JSON file, with the file name and position in any syntax error.
nlohmann::json read_json_file(const std::string& file);

}  // namespace hopnav
