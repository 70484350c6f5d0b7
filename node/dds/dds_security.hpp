#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace hopnav {
class JsonReader;

namespace dds {

// DDS Security ("node.security"): Fast DDS's builtin plugins of the OMG
// DDS-Security 1.1 specification, which Debian's libfastrtps is built with.
// On, a participant authenticates every remote one by its certificate
// (builtin.PKI-DH: X.509 identities signed by `identity_ca`), admits only
// what the CA-signed permissions grant on the domains the signed governance
// protects (builtin.Access-Permissions), and encrypts and signs what the
// governance says (builtin.AES-GCM-GMAC). scripts/dds-security.sh makes a CA,
// an identity and the two signed documents. Off by default: a vehicle's
// keys are its operator's to issue, and ROS 2 tools without them could not
// listen any more.
struct SecurityOptions {
  bool enabled = false;
  std::string identity_ca;           // PEM: the CA that signed every participant's identity
  std::string identity_certificate;  // PEM: this participant's identity, signed by identity_ca
  std::string private_key;           // PEM: its private key
  std::string permissions_ca;        // PEM: the CA that signed the two documents
  std::string governance;            // S/MIME-signed governance XML (.p7s)
  std::string permissions;           // S/MIME-signed permissions XML (.p7s), a grant for this identity

  // Relative paths resolve from base_dir (the config file's folder); on,
  // every file must be named.
  void read(JsonReader& in, const std::string& base_dir);
  nlohmann::json to_json() const;
  // Adds the plugins' properties to `qos`; a missing file is an Error naming
  // it (before Fast DDS would fail with a less clear log line).
  void apply(eprosima::fastdds::dds::DomainParticipantQos& qos) const;
};

}  // namespace dds
}  // namespace hopnav
