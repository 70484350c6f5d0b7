#pragma once
#include "hopnav/cli/args.hpp"
#include "node_config.hpp"

namespace hopnav::cli {

// The configuration the node's programs share: --config FILE (default: the
// repository's config/default.json), overridden by --domain N and --ns NS.
inline NodeConfig node_config_from(const Args& args) {
  NodeConfig config = NodeConfig::load(args.one("config", source_dir() + "/config/default.json"));
  config.node.domain_id = static_cast<int>(args.integer("domain", config.node.domain_id, 0, kMaxDomainId));
  config.node.vehicle_namespace = args.one("ns", config.node.vehicle_namespace);
  return config;
}

}  // namespace hopnav::cli
