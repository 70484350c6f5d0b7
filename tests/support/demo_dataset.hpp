#pragma once
// The demo scenario rendered once per test program into a temporary folder
// (removed at exit), for the tests that need a whole dataset.
#include <string>

#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/simulator.hpp"
#include "support/temporary_folder.hpp"
#include "support/test_data.hpp"

namespace hopnav::test {

inline const Dataset& demo_dataset() {
  static const TemporaryFolder folder("hopnav_demo_dataset");
  static const Dataset d = [] {
    simulate(Scenario::load(repo_path("config/scenarios/demo.json")), folder.path(), nullptr);
    return read_dataset(folder.path());
  }();
  return d;
}

}  // namespace hopnav::test
