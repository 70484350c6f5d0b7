#include "dds/dds_security.hpp"

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <utility>
#include <vector>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/config/paths.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav::dds {
namespace {

// The files in the order of the configuration, with their keys (const or
// not, as `s` is).
template <typename Options>
auto files_of(Options& s) {
  using Path = decltype(&s.identity_ca);
  return std::vector<std::pair<const char*, Path>>{{"identity_ca", &s.identity_ca},
                                                    {"identity_certificate", &s.identity_certificate},
                                                    {"private_key", &s.private_key},
                                                    {"permissions_ca", &s.permissions_ca},
                                                    {"governance", &s.governance},
                                                    {"permissions", &s.permissions}};
}

// What each file is (the configuration reference).
const char* meaning_of_file(const std::string& key) {
  if (key == "identity_ca") return "identity CA certificate (PEM)";
  if (key == "identity_certificate") return "this participant's certificate (PEM)";
  if (key == "private_key") return "this participant's private key (PEM)";
  if (key == "permissions_ca") return "permissions CA certificate (PEM)";
  if (key == "governance") return "signed governance document";
  return "signed permissions document";
}

// Fast DDS takes the files as URIs.
std::string file_uri(const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); }

}  // namespace

void SecurityOptions::read(JsonReader& in, const std::string& base_dir) {
  enabled = in.boolean("enabled", enabled, "DDS Security: authentication, access control, encryption");
  for (auto& [key, value] : files_of(*this)) {
    *value = resolve_path(in.text(key, *value, meaning_of_file(key)), base_dir);
  }
  if (!enabled) return;
  for (const auto& [key, value] : files_of(*this)) {
    if (value->empty()) throw Error("config: " + in.key_path(key) + " must be set when security is enabled");
  }
}

nlohmann::json SecurityOptions::to_json() const {
  nlohmann::json j = {{"enabled", enabled}};
  for (const auto& [key, value] : files_of(*this)) j[key] = *value;
  return j;
}

void SecurityOptions::apply(eprosima::fastdds::dds::DomainParticipantQos& qos) const {
  if (!enabled) return;
  for (const auto& [key, value] : files_of(*this)) {
    if (!std::filesystem::is_regular_file(*value)) {
      throw Error(std::string("dds: security: ") + key + " '" + *value + "' does not exist");
    }
  }
  auto& properties = qos.properties().properties();
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  properties.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  properties.emplace_back(auth + "identity_ca", file_uri(identity_ca));
  properties.emplace_back(auth + "identity_certificate", file_uri(identity_certificate));
  properties.emplace_back(auth + "private_key", file_uri(private_key));
  properties.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  properties.emplace_back(access + "permissions_ca", file_uri(permissions_ca));
  properties.emplace_back(access + "governance", file_uri(governance));
  properties.emplace_back(access + "permissions", file_uri(permissions));
  properties.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace hopnav::dds
