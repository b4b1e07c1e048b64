#include "safedock/common/output_lock.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

namespace fs = std::filesystem;

// The message of the exception `f` throws ("" if none).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string InUse(const std::string& folder, long pid) {
  return "the output folder '" + folder + "' is in use by process " + std::to_string(pid) + " (lock file '" + folder +
         ".lock'); wait for it to end or choose another folder";
}

TEST_CASE("OutputLock: a second lock on a folder is refused, naming the folder and the holder's pid") {
  testing::TempFolder dir("safedock_output_lock_test");
  const std::string run = (dir.path / "run").string();
  {
    OutputLock lock(run);
    CHECK(lock.lock_file() == run + ".lock");
    CHECK(testing::ReadAll(run + ".lock") == std::to_string(::getpid()) + "\n");
    CHECK(ErrorOf([&] { OutputLock again(run); }) == InUse(run, ::getpid()));
    CHECK(ErrorOf([&] { OutputLock again(run + "/"); }) == InUse(run, ::getpid()));  // the same folder
    CHECK_FALSE(fs::exists(run));  // the folder itself is not created
  }
  CHECK_FALSE(fs::exists(run + ".lock"));  // released and removed
  OutputLock after(run);
  CHECK(after.folder() == run);
}

TEST_CASE("OutputLock: held by another process it is refused with that pid, and a killed holder does not block") {
  testing::TempFolder dir("safedock_output_lock_test");
  const std::string run = (dir.path / "run").string();
  int ready[2];
  REQUIRE(::pipe(ready) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    try {
      OutputLock lock(run);
      if (::write(ready[1], "x", 1) != 1) ::_exit(2);
      ::pause();
    } catch (...) {
    }
    ::_exit(1);
  }
  char byte = 0;
  REQUIRE(::read(ready[0], &byte, 1) == 1);
  CHECK(ErrorOf([&] { OutputLock mine(run); }) == InUse(run, child));
  REQUIRE(::kill(child, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  ::close(ready[0]);
  ::close(ready[1]);
  CHECK(fs::exists(run + ".lock"));  // the killed holder could not remove it: it no longer locks
  OutputLock mine(run);
  CHECK(testing::ReadAll(run + ".lock") == std::to_string(::getpid()) + "\n");
}

TEST_CASE("OutputLock: creates the missing folders above, and removes them again if they stay empty") {
  testing::TempFolder dir("safedock_output_lock_test");
  const std::string run = (dir.path / "a" / "b" / "run").string();
  {
    OutputLock lock(run);
    CHECK(fs::is_directory(dir.path / "a" / "b"));
  }
  CHECK_FALSE(fs::exists(dir.path / "a"));
  {
    OutputLock lock(run);
    fs::create_directories(run);  // results: the folders above stay
  }
  CHECK(fs::is_directory(run));
  CHECK_FALSE(fs::exists(run + ".lock"));
}

TEST_CASE("OutputLock: the lock file is a sibling even for '.', and the root is refused") {
  testing::TempFolder dir("safedock_output_lock_test");
  const fs::path previous = fs::current_path();
  fs::current_path(dir.path / ".");
  {
    OutputLock lock(".");
    CHECK(lock.folder() == fs::current_path().string());
    CHECK(fs::exists(fs::current_path().string() + ".lock"));
  }
  fs::current_path(previous);
  CHECK(ErrorOf([] { OutputLock root("/"); }) == "the file-system root '/' cannot be an output folder");
  CHECK(ErrorOf([] { OutputLock none(""); }) == "an output folder must have a name, got an empty path");
}

}  // namespace
}  // namespace safedock
