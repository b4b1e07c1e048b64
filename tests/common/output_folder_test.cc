#include "safedock/common/output_folder.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "safedock/common/atomic_file.h"
#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

namespace fs = std::filesystem;
using testing::ReadAll;

struct TempFolder : testing::TempFolder {
  TempFolder() : testing::TempFolder("safedock_output_folder_test") {}
};

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("OutputFolder: the results appear on Commit, in the folder named, with nothing beside it") {
  TempFolder dir;
  const std::string run = (dir.path / "run").string();
  OutputFolder out = OutputFolder::Folder(run);
  CHECK(out.path() == run + ".tmp." + std::to_string(::getpid()));
  CHECK(out.final_path() == run);
  WriteFileAtomically(out.File("summary.json"), "{}\n");
  CHECK_FALSE(fs::exists(run));
  out.Commit();
  CHECK(ReadAll(run + "/summary.json") == "{}\n");
  CHECK(Entries(run) == std::vector<std::string>{OutputFolder::kMarker, "summary.json"});
  CHECK(Entries(dir.path) == std::vector<std::string>{"run", "run.lock"});  // the lock until destruction
}

TEST_CASE("OutputFolder: a failure (no Commit) leaves no folder, no temporary sibling, no lock file") {
  TempFolder dir;
  const std::string run = (dir.path / "deep" / "run").string();
  try {
    OutputFolder out = OutputFolder::Folder(run);
    WriteFileAtomically(out.File("episode_000.csv"), "t\n0\n");
    throw std::runtime_error("the command failed");
  } catch (const std::runtime_error&) {
  }
  CHECK(Entries(dir.path).empty());  // "deep", created for it, is gone too
}

TEST_CASE("OutputFolder: earlier results are replaced whole on success, kept on failure") {
  TempFolder dir;
  const std::string run = (dir.path / "run").string();
  auto write = [&](const std::vector<std::string>& files, bool commit) {
    OutputFolder out = OutputFolder::Folder(run);
    for (const std::string& f : files) WriteFileAtomically(out.File(f), f);
    if (commit) out.Commit();
  };
  write({"episode_000.csv", "episode_001.csv"}, true);
  write({"episode_000.csv", "broken"}, false);
  CHECK(Entries(run) == std::vector<std::string>{OutputFolder::kMarker, "episode_000.csv", "episode_001.csv"});
  write({"episode_000.csv"}, true);
  CHECK(Entries(run) == std::vector<std::string>{OutputFolder::kMarker, "episode_000.csv"});  // no stale episode
  CHECK(Entries(dir.path) == std::vector<std::string>{"run"});
}

TEST_CASE("OutputFolder: a folder that does not hold safedock results is never replaced") {
  TempFolder dir;
  const fs::path training = dir.path / "training";
  fs::create_directories(training / "checkpoints");
  std::ofstream(training / "checkpoints" / "latest.ckpt") << "weeks of training";
  CHECK(ErrorOf([&] { OutputFolder::Folder(training.string()); }) ==
        "'" + training.string() + "' exists and does not hold safedock results (no .safedock-results file), so it is "
        "not replaced: remove it or choose another folder");
  CHECK(ReadAll(training / "checkpoints" / "latest.ckpt") == "weeks of training");
  std::ofstream(dir.path / "file") << "x";
  CHECK(ErrorOf([&] { OutputFolder::Folder((dir.path / "file").string()); }) ==
        "'" + (dir.path / "file").string() + "' exists and is not a folder");
  fs::create_directories(dir.path / "empty");
  CHECK(ErrorOf([&] { OutputFolder::Folder((dir.path / "empty").string(), ExistingOutput::kRefuse); }) ==
        "'" + (dir.path / "empty").string() + "' exists; choose another folder");
  OutputFolder empty = OutputFolder::Folder((dir.path / "empty").string());  // an empty folder may be replaced
  empty.Commit();
  CHECK(Entries(dir.path / "empty") == std::vector<std::string>{OutputFolder::kMarker});
  CHECK(Entries(dir.path) == std::vector<std::string>{"empty", "empty.lock", "file", "training"});
}

TEST_CASE("OutputFolder: a second one on the same folder is refused while the first is in use") {
  TempFolder dir;
  const std::string run = (dir.path / "run").string();
  OutputFolder first = OutputFolder::Folder(run);
  CHECK_THAT(ErrorOf([&] { OutputFolder::Folder(run); }),
             Catch::Contains("the output folder '" + run + "' is in use by process " + std::to_string(::getpid())));
  CHECK(fs::is_directory(first.path()));  // the refused one did not touch the first's folder
}

TEST_CASE("OutputFolder: the temporary folder of a killed run is removed by the next one") {
  TempFolder dir;
  const std::string run = (dir.path / "run").string();
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    OutputFolder* leaked = new OutputFolder(OutputFolder::Folder(run));  // never destroyed
    WriteFileAtomically(leaked->File("episode_000.csv"), "t\n");
    ::_exit(0);  // as if killed: no destructor runs
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(fs::is_directory(run + ".tmp." + std::to_string(child)));
  {
    OutputFolder out = OutputFolder::Folder(run);
    CHECK_FALSE(fs::exists(run + ".tmp." + std::to_string(child)));
  }
  CHECK(Entries(dir.path).empty());
}

TEST_CASE("OutputFolder::FilesBeside: all files or none, the main file last, and a folder is refused") {
  TempFolder dir;
  const std::string ref = (dir.path / "ref.yaml").string();
  {
    OutputFolder out = OutputFolder::FilesBeside(ref);
    WriteFileAtomically(out.File("ref.csv"), "csv");
    WriteFileAtomically(out.File("ref.yaml"), "yaml");
    WriteFileAtomically(out.File("ref_joints.png"), "png");
    CHECK(Entries(dir.path) == std::vector<std::string>{"ref.yaml.lock", "ref.yaml.tmp." + std::to_string(::getpid())});
    out.Commit();
  }
  CHECK(Entries(dir.path) == std::vector<std::string>{"ref.csv", "ref.yaml", "ref_joints.png"});
  CHECK(ReadAll(ref) == "yaml");
  {
    OutputFolder out = OutputFolder::FilesBeside(ref);
    WriteFileAtomically(out.File("ref.csv"), "new csv");
  }  // failed: the earlier files stay as they were
  CHECK(ReadAll(dir.path / "ref.csv") == "csv");
  CHECK(Entries(dir.path) == std::vector<std::string>{"ref.csv", "ref.yaml", "ref_joints.png"});
  fs::create_directories(dir.path / "folder.yaml");
  CHECK(ErrorOf([&] { OutputFolder::FilesBeside((dir.path / "folder.yaml").string()); }) ==
        "'" + (dir.path / "folder.yaml").string() + "' is a folder, expected the name of a file to write");
}

}  // namespace
}  // namespace safedock
