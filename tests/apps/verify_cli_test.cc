// `safedock verify` and `safedock simulate --replay`, run as processes.
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/support/run_cli.h"
#include "tests/support/temp_folder.h"

namespace {

namespace fs = std::filesystem;
using safedock::testing::ReadAll;
using safedock::testing::RunCli;
using safedock::testing::TempFolder;

TEST_CASE("verify writes a valid summary.json, report.md, figures and replayable worst episodes") {
  TempFolder tmp("verify_cli");
  const fs::path out = tmp.path / "run";
  const auto run = RunCli("verify --episodes 9 --classes random,greedy,saturation,noise --threads 2 --out " + out.string());
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK(run.output.find("verify: saturation 9/9 episodes") != std::string::npos);  // progress lines
  const nlohmann::json summary = nlohmann::json::parse(ReadAll(out / "summary.json"));  // throws if not JSON
  REQUIRE(summary["classes"].size() == 4);
  for (const auto& c : summary["classes"]) {
    CHECK(c["episodes"] == 9);
    CHECK(c["max_e2_norm_quantiles"].size() == 5);
    CHECK(c["worst"].size() == 3);
  }
  CHECK(summary["classes"][0]["violations"] == 0);  // the seed's filter against random actions
  for (const char* file : {"report.md", "episodes.csv", "levels.csv", "max_e2_cdf.png", "levels.png"}) {
    CHECK(fs::file_size(out / file) > 0);
  }
  const std::string report = ReadAll(out / "report.md");
  CHECK(report.find("| greedy | 9 |") != std::string::npos);
  CHECK(report.find("safedock simulate --replay") != std::string::npos);
  for (const char* worst : {"random_1", "greedy_1", "saturation_1", "noise_1"}) {
    const auto replay = RunCli("simulate --replay " + (out / "worst" / worst).string() + " --out " +
                               (tmp.path / (std::string("replay_") + worst)).string());
    INFO(replay.output);
    CHECK(replay.exit_code == 0);
    CHECK(replay.output.find("bit for bit") != std::string::npos);
    CHECK(fs::file_size(tmp.path / (std::string("replay_") + worst) / "episode_000.csv") > 0);
  }
}

TEST_CASE("simulate --replay refuses a tampered record and options that do not apply") {
  TempFolder tmp("verify_cli_tamper");
  const fs::path out = tmp.path / "run";
  REQUIRE(RunCli("verify --episodes 2 --classes random --out " + out.string()).exit_code == 0);
  const fs::path episode = out / "worst" / "random_1" / "episode.yaml";
  std::string text = ReadAll(episode);
  const auto at = text.find("max_e2_norm: ");
  REQUIRE(at != std::string::npos);
  text.replace(at + 13, text.find('\n', at) - at - 13, "0.5");  // a different recorded max |e2|
  std::ofstream(episode, std::ios::binary) << text;
  const auto tampered = RunCli("simulate --replay " + (out / "worst" / "random_1").string() + " --out " +
                               (tmp.path / "r").string());
  CHECK(tampered.exit_code == 1);
  CHECK(tampered.output.find("did not reproduce the recorded episode") != std::string::npos);
  CHECK(tampered.output.find("max_e2_norm: recorded") != std::string::npos);
  const auto mixed = RunCli("simulate --replay " + (out / "worst" / "random_2").string() + " --policy zero");
  CHECK(mixed.exit_code == 2);
  CHECK(mixed.output.find("do not apply") != std::string::npos);
}

TEST_CASE("verify refuses bad input before writing anything") {
  TempFolder tmp("verify_cli_bad");
  const fs::path out = tmp.path / "never";
  for (const std::string args : {"--classes random,adversary", "--episodes 0", "--episodes 2000000", "--threads 0",
                                 "--filter ekf", "--classes ''"}) {
    const auto run = RunCli("verify " + args + " --out " + out.string());
    INFO(args << "\n" << run.output);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find("error") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    CHECK(fs::is_empty(tmp.path));  // no temporary sibling, no lock file
  }
}

}  // namespace
