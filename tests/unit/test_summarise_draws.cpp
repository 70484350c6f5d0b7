// scripts/summarise-draws.py as evaluate-draws.sh runs it: hop-eval reports of
// several draws side by side, their median and worst, and the draws on which
// a method ends worse than optical flow alone.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/command_run.hpp"
#include "support/temporary_folder.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

class SummariseDraws : public ::testing::Test {
 protected:
  SummariseDraws() { fs::create_directories(dir_.path()); }
  // A hop-eval report of one draw: HOP's and flow alone's headline figures.
  std::string report(const std::string& seed, double hop_rmse, double hop_failures, double hop_wrong,
                     double of_only_rmse) const {
    const nlohmann::json methods = {
        {"hop",
         {{"rmse_m", hop_rmse},
          {"failure_rate", hop_failures},
          {"wrong_fix_rate", hop_wrong},
          {"first_fix_s", 40.0},
          {"covariance", {{"within_95", 0.96}, {"nees_mean", 1.8}}}}},
        {"of_only", {{"rmse_m", of_only_rmse}, {"failure_rate", 1.0}, {"wrong_fix_rate", 0.0}}}};
    fs::create_directories(dir_ / seed);
    const fs::path path = dir_ / seed / "report.json";
    std::ofstream(path) << nlohmann::json{{"methods", methods}}.dump();
    return path.string();
  }
  hopnav::test::CommandRun summarise(const std::string& args) const {
    return hopnav::test::run_command("python3 " + hopnav::test::repo_path("scripts/summarise-draws.py") + " " + args);
  }
  // The line of `out` that starts (after its indent) with `heading`.
  static std::string line_of(const std::string& out, const std::string& heading, size_t from = 0) {
    const size_t at = out.find("  " + heading, from);
    if (at == std::string::npos) return "";
    return out.substr(at, out.find('\n', at) - at);
  }
  const hopnav::test::TemporaryFolder dir_{"hopnav_summarise_draws"};
};

TEST_F(SummariseDraws, EachDrawSideBySideWithTheMedianAndTheWorst) {
  const std::string one = report("seed-1", 2.82, 0.446, 0.001, 16.0);
  const std::string two = report("seed-2", 13.17, 0.705, 0.002, 12.5);
  const std::string three = report("seed-3", 3.68, 0.479, 0.0, 15.1);
  const hopnav::test::CommandRun r = summarise(one + " " + two + " " + three);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("3 draws: seed-1, seed-2, seed-3"), std::string::npos) << r.out;
  const size_t hop = r.out.find("hop:");
  ASSERT_NE(hop, std::string::npos) << r.out;
  // Per draw in order, then the median and the worst (the largest).
  EXPECT_EQ(line_of(r.out, "RMSE m", hop),
            "  RMSE m                    2.82   13.17    3.68    3.68   13.17");
  EXPECT_EQ(line_of(r.out, "failures %", hop),
            "  failures %               44.60   70.50   47.90   47.90   70.50");
  EXPECT_EQ(line_of(r.out, "wrong fixes %", hop),
            "  wrong fixes %             0.10    0.20    0.00    0.10    0.20");
  // HOP above flow alone on the second draw only.
  EXPECT_NE(r.out.find("worse than of_only on: seed-2\n"), std::string::npos) << r.out;
  // A figure a report does not have is shown as missing, not as zero.
  const size_t of_only = r.out.find("of_only:");
  ASSERT_NE(of_only, std::string::npos) << r.out;
  EXPECT_EQ(line_of(r.out, "NEES mean", of_only),
            "  NEES mean                    -       -       -       -        ");
}

TEST_F(SummariseDraws, AMissingOrForeignReportIsAClearError) {
  const hopnav::test::CommandRun missing = summarise((dir_ / "none.json").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.out.find("none.json: No such file or directory"), std::string::npos) << missing.out;
  std::ofstream(dir_ / "other.json") << R"({"frames": []})";
  const hopnav::test::CommandRun foreign = summarise((dir_ / "other.json").string());
  EXPECT_EQ(foreign.exit_code, 1);
  EXPECT_NE(foreign.out.find("no 'methods' in it"), std::string::npos) << foreign.out;
  std::ofstream(dir_ / "broken.json") << "{\"methods\": ";
  const hopnav::test::CommandRun broken = summarise((dir_ / "broken.json").string());
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.out.find("not JSON"), std::string::npos) << broken.out;
}

}  // namespace
