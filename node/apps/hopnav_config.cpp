// hopnav-config: the configuration, checked and explained.
//   hopnav-config check FILE              validates FILE and prints it resolved (every key)
//   hopnav-config reference               prints the table of every key (docs/configuration.md)
//   hopnav-config reference --update DOC  rewrites DOC's generated section
#include <fstream>
#include <iostream>
#include <sstream>

#include "config_reference.hpp"
#include "hopnav/cli/args.hpp"
#include "hopnav/core/error.hpp"
#include "node_config.hpp"

namespace {

const char* kUsage = R"(usage: hopnav-config check FILE
       hopnav-config reference [--update DOC]

check: validates a configuration file (unknown keys, wrong types and
out-of-range values are errors naming the key) and prints it resolved, with
every key and the default of each key the file leaves out.
reference: prints the Markdown table of every key (type, default, the paper
preset's value, range, meaning), generated from the option structs; with
--update, writes it into DOC between its marker lines (docs/configuration.md).
)";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw hopnav::Error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(int argc, char** argv) {
  const std::string command = argc > 1 ? argv[1] : "";
  if (command == "check" && argc == 3) {
    std::cout << hopnav::NodeConfig::load(argv[2]).to_json().dump(2) << "\n";
    return 0;
  }
  if (command == "reference") {
    const hopnav::cli::Args args(argc - 1, argv + 1, {"update"});
    const std::string table = hopnav::configuration_reference_table();
    if (!args.has("update")) {
      std::cout << table;
      return 0;
    }
    const std::string doc = args.one("update");
    const std::string updated = hopnav::with_reference_table(read_text(doc), table);
    std::ofstream(doc) << updated;
    std::cout << "hopnav-config: " << doc << " updated (" << hopnav::configuration_keys().size() << " keys)\n";
    return 0;
  }
  std::cerr << kUsage;
  return command == "--help" ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hopnav-config", argc, argv, run); }
