#include "hopnav/config/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
const nlohmann::json& empty_object() {
  static const nlohmann::json empty = nlohmann::json::object();
  return empty;
}

thread_local JsonReader::Recording* recording = nullptr;

std::string range_text(double min, double max) {
  std::ostringstream r;
  r << "[" << min << ", " << max << "]";
  return r.str();
}
}  // namespace

JsonReader::Recording::Recording() : outer_(recording) { recording = this; }
JsonReader::Recording::~Recording() { recording = outer_; }

void JsonReader::record(const std::string& key, std::string type, nlohmann::json value, std::string range,
                        const char* meaning) const {
  if (recording == nullptr) return;
  recording->records.push_back({key_path(key), std::move(type), std::move(value), std::move(range), meaning});
}

JsonReader::JsonReader(const nlohmann::json& object, std::string path)
    : object_(object.is_null() ? empty_object() : object), path_(std::move(path)) {
  if (!object_.is_object()) {
    throw Error("config: '" + (path_.empty() ? std::string("(top level)") : path_) +
                "' must be a JSON object");
  }
}

std::string JsonReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool JsonReader::has(const std::string& key) const { return object_.contains(key); }

const nlohmann::json* JsonReader::find(const std::string& key) {
  used_.insert(key);
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

double JsonReader::number(const std::string& key, double current, double min, double max, const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "number", current, range_text(min, max), meaning);
    return current;
  }
  if (!value->is_number()) throw Error("config: '" + key_path(key) + "' must be a number");
  const double v = value->get<double>();
  if (!std::isfinite(v) || v < min || v > max) {
    std::ostringstream msg;
    msg << "config: '" << key_path(key) << "' = " << v << " is out of range [" << min << ", "
        << max << "]";
    throw Error(msg.str());
  }
  return v;
}

std::optional<double> JsonReader::optional_number(const std::string& key,
                                                 std::optional<double> current, double min,
                                                 double max, const char* meaning) {
  auto it = object_.find(key);
  if (it == object_.end()) {
    record(key, "number or null", current ? nlohmann::json(*current) : nlohmann::json(nullptr), range_text(min, max),
           meaning);
  }
  if (it != object_.end() && it->is_null()) {
    used_.insert(key);
    return std::nullopt;
  }
  if (it == object_.end()) {
    used_.insert(key);
    return current;
  }
  return number(key, 0.0, min, max);
}

int JsonReader::integer(const std::string& key, int current, int min, int max, const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "integer", current, range_text(min, max), meaning);
    return current;
  }
  if (!value->is_number_integer()) {
    throw Error("config: '" + key_path(key) + "' must be an integer");
  }
  const long long v = value->get<long long>();
  if (v < min || v > max) {
    std::ostringstream msg;
    msg << "config: '" << key_path(key) << "' = " << v << " is out of range [" << min << ", "
        << max << "]";
    throw Error(msg.str());
  }
  return static_cast<int>(v);
}

std::array<double, 2> JsonReader::number_pair(const std::string& key, std::array<double, 2> current,
                                              double min, double max, const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "[number, number]", current, range_text(min, max), meaning);
    return current;
  }
  if (!value->is_array() || value->size() != 2 || !(*value)[0].is_number() || !(*value)[1].is_number()) {
    throw Error("config: '" + key_path(key) + "' must be [low, high]");
  }
  const std::array<double, 2> v{(*value)[0].get<double>(), (*value)[1].get<double>()};
  if (!(v[0] >= min && v[0] <= v[1] && v[1] <= max)) {
    std::ostringstream msg;
    msg << "config: '" << key_path(key) << "' = [" << v[0] << ", " << v[1] << "] must satisfy " << min
        << " <= low <= high <= " << max;
    throw Error(msg.str());
  }
  return v;
}

bool JsonReader::boolean(const std::string& key, bool current, const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "boolean", current, "", meaning);
    return current;
  }
  if (!value->is_boolean()) throw Error("config: '" + key_path(key) + "' must be true or false");
  return value->get<bool>();
}

std::string JsonReader::text(const std::string& key, const std::string& current, const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "string", current, "", meaning);
    return current;
  }
  if (!value->is_string()) throw Error("config: '" + key_path(key) + "' must be a string");
  return value->get<std::string>();
}

std::string JsonReader::choice(const std::string& key, const std::string& current,
                               const std::vector<std::string>& allowed, const char* meaning) {
  if (!has(key)) {
    std::string names;
    for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
    record(key, "choice", current, names, meaning);
    used_.insert(key);
    return current;
  }
  const std::string v = text(key, current);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw Error("config: '" + key_path(key) + "' = \"" + v + "\" is not one of: " + list);
}

std::vector<std::string> JsonReader::texts(const std::string& key,
                                           const std::vector<std::string>& current, const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "strings", current, "", meaning);
    return current;
  }
  if (!value->is_array()) throw Error("config: '" + key_path(key) + "' must be an array of strings");
  std::vector<std::string> out;
  for (const auto& item : *value) {
    if (!item.is_string()) throw Error("config: '" + key_path(key) + "' must be an array of strings");
    out.push_back(item.get<std::string>());
  }
  return out;
}

std::vector<int> JsonReader::integers(const std::string& key, const std::vector<int>& current, int min, int max,
                                      const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "integers", current, range_text(min, max), meaning);
    return current;
  }
  const std::string wanted = "config: '" + key_path(key) + "' must be an array of integers in " + range_text(min, max);
  if (!value->is_array()) throw Error(wanted);
  std::vector<int> out;
  for (const auto& item : *value) {
    if (!item.is_number_integer()) throw Error(wanted);
    const auto v = item.get<long long>();
    if (v < min || v > max) throw Error(wanted);
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<double> JsonReader::numbers(const std::string& key, const std::vector<double>& current, double min,
                                        double max, const char* meaning) {
  const nlohmann::json* value = find(key);
  if (value == nullptr) {
    record(key, "numbers", current, range_text(min, max), meaning);
    return current;
  }
  const std::string wanted = "config: '" + key_path(key) + "' must be an array of numbers in " + range_text(min, max);
  if (!value->is_array()) throw Error(wanted);
  std::vector<double> out;
  for (const auto& item : *value) {
    if (!item.is_number()) throw Error(wanted);
    const auto v = item.get<double>();
    if (!std::isfinite(v) || v < min || v > max) throw Error(wanted);
    out.push_back(v);
  }
  return out;
}

JsonReader JsonReader::child(const std::string& key) {
  const nlohmann::json* value = find(key);
  return JsonReader(value == nullptr ? empty_object() : *value, key_path(key));
}

void JsonReader::finish() const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    if (used_.count(it.key()) == 0) {
      throw Error("config: unknown key '" + key_path(it.key()) + "'");
    }
  }
}

nlohmann::json read_json_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error("config: cannot open '" + file + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // Not only a syntax error (parse_error): a number too large for a double
    // (out_of_range 406, "1E929126") is one too.
    throw Error("config: '" + file + "' is not valid JSON: " + e.what());
  }
}

}  // namespace hopnav
