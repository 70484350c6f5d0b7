// hop-sim as a user runs it: the scenario's seed, or another draw of the same
// flight with --seed (scripts/evaluate-draws.sh renders its seeds so).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/command_run.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

using CliRun = hopnav::test::CommandRun;

CliRun run(const std::string& args) { return hopnav::test::run_command(std::string(HOP_SIM_BIN) + " " + args); }

class HopSimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hopnav_sim_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Renders the demo scenario into dir_/name with `options`.
  CliRun render(const std::string& name, const std::string& options = "") const {
    return run(hopnav::test::repo_path("config/scenarios/demo.json") + " " + (dir_ / name).string() + " " + options);
  }
  nlohmann::json meta(const std::string& name) const {
    return nlohmann::json::parse(hopnav::test::text_of((dir_ / name / "meta.json").string()));
  }
  std::string imu(const std::string& name) const { return hopnav::test::text_of((dir_ / name / "imu0/data.csv").string()); }
  fs::path dir_;
};

TEST_F(HopSimCli, ASeedDrawsTheSameFlightsNoiseAnew) {
  ASSERT_EQ(render("own").exit_code, 0);
  ASSERT_EQ(render("again").exit_code, 0);
  const CliRun seven = render("seven", "--seed 7");
  ASSERT_EQ(seven.exit_code, 0) << seven.out;
  EXPECT_NE(seven.out.find("seed 7"), std::string::npos) << seven.out;
  const unsigned own_seed = meta("own").at("seed").get<unsigned>();
  EXPECT_NE(own_seed, 7u) << "the demo scenario must have a seed of its own for this test";
  EXPECT_EQ(meta("seven").at("seed").get<unsigned>(), 7u);
  // The same flight (frames, times) with other sensor errors.
  EXPECT_EQ(meta("seven").at("summary").at("frames"), meta("own").at("summary").at("frames"));
  EXPECT_EQ(imu("own"), imu("again")) << "same scenario and seed, same dataset";
  EXPECT_NE(imu("seven"), imu("own"));
}

TEST_F(HopSimCli, ABadSeedOrOptionIsAClearError) {
  const CliRun negative = render("bad", "--seed -1");
  EXPECT_EQ(negative.exit_code, 1);
  EXPECT_NE(negative.out.find("--seed must be within"), std::string::npos) << negative.out;
  const CliRun words = render("bad", "--seed many");
  EXPECT_EQ(words.exit_code, 1);
  EXPECT_NE(words.out.find("seed"), std::string::npos) << words.out;
  const CliRun unknown = render("bad", "--sead 3");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.out.find("unknown option '--sead'"), std::string::npos) << unknown.out;
}

}  // namespace
