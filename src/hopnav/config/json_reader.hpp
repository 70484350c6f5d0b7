#pragma once
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace hopnav {

// One key as a reader was asked for it: what the configuration reference
// (docs/configuration.md, `hopnav-config reference`) is generated from.
struct OptionRecord {
  std::string key;        // full path, e.g. "search.particles"
  std::string type;       // number, integer, boolean, string, choice, strings, [number, number], number or null
  nlohmann::json value;   // the value the reader returned (the default when the key was absent)
  std::string range;      // "[min, max]", the allowed choices, or empty
  std::string meaning;
};

// Reads one JSON object of options with validation. Every getter takes the
// current (default) value, which stays when the key is absent, and what the
// key means (for the reference). A wrong type, an out-of-range value or (on
// finish()) a key nobody asked for raises hopnav::Error naming the full key,
// e.g. "search.particles".
class JsonReader {
 public:
  JsonReader(const nlohmann::json& object, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key, double current, double min, double max, const char* meaning = "");
  // Like number(), but JSON null clears the value.
  std::optional<double> optional_number(const std::string& key, std::optional<double> current,
                                        double min, double max, const char* meaning = "");
  int integer(const std::string& key, int current, int min, int max, const char* meaning = "");
  // [low, high] with min <= low <= high <= max.
  std::array<double, 2> number_pair(const std::string& key, std::array<double, 2> current,
                                    double min, double max, const char* meaning = "");
  bool boolean(const std::string& key, bool current, const char* meaning = "");
  std::string choice(const std::string& key, const std::string& current,
                     const std::vector<std::string>& allowed, const char* meaning = "");
  std::string text(const std::string& key, const std::string& current, const char* meaning = "");
  std::vector<std::string> texts(const std::string& key, const std::vector<std::string>& current,
                                 const char* meaning = "");
  // An array of integers, each in [min, max].
  std::vector<int> integers(const std::string& key, const std::vector<int>& current, int min, int max,
                            const char* meaning = "");
  // An array of finite numbers, each in [min, max].
  std::vector<double> numbers(const std::string& key, const std::vector<double>& current, double min, double max,
                              const char* meaning = "");

  // While a Recording is alive, every reader on its thread appends each key
  // it is asked for (the reference reads an empty configuration).
  class Recording {
   public:
    Recording();
    ~Recording();
    Recording(const Recording&) = delete;
    Recording& operator=(const Recording&) = delete;
    std::vector<OptionRecord> records;

   private:
    Recording* outer_;
  };
  // A nested object; absent keys give an empty object.
  JsonReader child(const std::string& key);

  // Rejects keys that no getter asked for: a typo must not pass silently.
  void finish() const;

  std::string key_path(const std::string& key) const;

 private:
  const nlohmann::json* find(const std::string& key);
  void record(const std::string& key, std::string type, nlohmann::json value, std::string range,
              const char* meaning) const;

  const nlohmann::json& object_;
  std::string path_;
  std::set<std::string> used_;
};

// Parses a JSON file, with the file name and position in any syntax error.
nlohmann::json read_json_file(const std::string& file);

}  // namespace hopnav
