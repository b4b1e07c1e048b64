#include "safedock/common/atomic_file.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

namespace fs = std::filesystem;

using testing::ReadAll;
// A fresh folder for this test's files.
struct TempFolder : testing::TempFolder {
  TempFolder() : testing::TempFolder("safedock_atomic_file_test") {}
};

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  return names;
}

TEST_CASE("WriteFileAtomically writes and replaces a file and leaves no temporary file") {
  TempFolder dir;
  const std::string path = (dir.path / "out.txt").string();
  const std::string binary("a\0b\nc\xff", 6);
  WriteFileAtomically(path, binary);
  CHECK(ReadAll(path) == binary);
  WriteFileAtomically(path, "second");
  CHECK(ReadAll(path) == "second");
  CHECK(Entries(dir.path) == std::vector<std::string>{"out.txt"});
  CHECK((fs::status(path).permissions() & fs::perms::all) == (fs::perms::owner_read | fs::perms::owner_write |
                                                               fs::perms::group_read | fs::perms::others_read));
}

TEST_CASE("WriteFileAtomically accepts a path without a folder (the current one)") {
  TempFolder dir;
  const fs::path previous = fs::current_path();
  fs::current_path(dir.path);
  WriteFileAtomically("here.txt", "x");
  fs::current_path(previous);
  CHECK(ReadAll(dir.path / "here.txt") == "x");
  CHECK(Entries(dir.path) == std::vector<std::string>{"here.txt"});
}

TEST_CASE("WriteFileAtomically names the path when it cannot write") {
  TempFolder dir;
  const std::string path = (dir.path / "missing" / "out.txt").string();
  CHECK_THROWS_WITH(WriteFileAtomically(path, "x"), Catch::Contains(path));
  CHECK(Entries(dir.path).empty());
}

// A process id that names no running process: a child that has exited and been reaped.
long DeadPid() {
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  return child;
}

TEST_CASE("WriteFileAtomically reports a failed write (the file-size limit) with the path and reason, and leaves nothing") {
  TempFolder dir;
  const std::string path = (dir.path / "big.ckpt").string();
  // A write beyond RLIMIT_FSIZE fails with EFBIG, as a full disk fails with ENOSPC.
  struct rlimit saved {};
  REQUIRE(::getrlimit(RLIMIT_FSIZE, &saved) == 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = saved;
  small.rlim_cur = 4096;
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
  std::string message;
  try {
    WriteFileAtomically(path, std::string(100000, 'x'));
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  REQUIRE(::setrlimit(RLIMIT_FSIZE, &saved) == 0);
  ::signal(SIGXFSZ, old_handler);
  CHECK(message == "cannot write '" + path + "': " + std::strerror(EFBIG));
  CHECK(Entries(dir.path).empty());
}

TEST_CASE("RemoveStaleTemporaryFiles removes the temporaries of dead processes, and nothing else") {
  TempFolder dir;
  fs::create_directories(dir.path / "checkpoints");
  const std::string dead = std::to_string(DeadPid()), live = std::to_string(::getpid());
  const fs::path stale = dir.path / "checkpoints" / ("latest.ckpt.tmp." + dead + ".Ab12Cd");
  const fs::path legacy = dir.path / "checkpoints" / "iteration_000001.ckpt.tmp.Xy34Zw";
  const fs::path in_flight = dir.path / ("progress.csv.tmp." + live + ".Qw12Er");
  const fs::path others[] = {dir.path / "notes.tmp.backup", dir.path / "data.csv.tmp.Ab12Cd",
                             dir.path / ("x.tmp." + dead + ".toolong"), dir.path / "checkpoints" / "latest.ckpt"};
  for (const fs::path& p : {stale, legacy, in_flight}) std::ofstream(p) << "partial checkpoint";
  for (const fs::path& p : others) std::ofstream(p) << "kept";
  std::vector<std::string> removed = RemoveStaleTemporaryFiles(dir.path.string());
  std::sort(removed.begin(), removed.end());
  CHECK(removed == std::vector<std::string>{legacy.string(), stale.string()});
  CHECK_FALSE(fs::exists(stale));
  CHECK_FALSE(fs::exists(legacy));
  CHECK(fs::exists(in_flight));
  for (const fs::path& p : others) CHECK(fs::exists(p));
  CHECK(RemoveStaleTemporaryFiles((dir.path / "missing").string()).empty());
}

}  // namespace
}  // namespace safedock
