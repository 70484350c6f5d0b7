#include "config_reference.hpp"

#include <map>
#include <sstream>

#include "hopnav/core/error.hpp"
#include "node_config.hpp"

namespace hopnav {
namespace {

std::vector<OptionRecord> read_defaults(const nlohmann::json& file) {
  JsonReader::Recording recording;
  NodeConfig::from_json(file, ".");
  return recording.records;
}

// A value as the table shows it: JSON, with strings unquoted when plain.
std::string cell(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>().empty() ? "\"\"" : v.get<std::string>();
  if (v.is_number_float()) {
    std::ostringstream s;
    s << v.get<double>();
    return s.str();
  }
  return v.dump();
}

// A Markdown table cell holds no pipe or newline.
std::string escaped(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::vector<ConfigKey> configuration_keys() {
  const std::vector<OptionRecord> hopnav = read_defaults(nlohmann::json::object());
  const std::vector<OptionRecord> paper = read_defaults({{"preset", "paper"}});
  std::map<std::string, nlohmann::json> paper_value;
  for (const auto& r : paper) paper_value[r.key] = r.value;
  std::vector<ConfigKey> keys;
  for (const auto& r : hopnav) {
    if (r.key == "preset") continue;  // described in the text above the table
    const auto it = paper_value.find(r.key);
    keys.push_back({r, it == paper_value.end() ? nlohmann::json(nullptr) : it->second});
  }
  return keys;
}

std::string configuration_reference_table() {
  std::ostringstream t;
  t << "| key | type | default | `paper` | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : configuration_keys()) {
    const std::string def = cell(k.option.value), paper = cell(k.paper);
    t << "| `" << k.option.key << "` | " << k.option.type << " | " << escaped(def) << " | "
      << (paper == def ? "" : escaped(paper)) << " | " << escaped(k.option.range) << " | " << escaped(k.option.meaning)
      << " |\n";
  }
  return t.str();
}

std::string with_reference_table(const std::string& document, const std::string& table) {
  const size_t begin = document.find(kReferenceBegin);
  const size_t end = document.find(kReferenceEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) {
    throw Error("configuration reference: the document has no generated section (its marker lines are missing)");
  }
  const size_t after_begin = document.find('\n', begin);
  return document.substr(0, after_begin + 1) + table + document.substr(end);
}

}  // namespace hopnav
