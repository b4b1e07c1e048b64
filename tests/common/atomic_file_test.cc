#include "safedock/common/atomic_file.h"

#include <cstdlib>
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

}  // namespace
}  // namespace safedock
