// RequireRegularFile (every file reader's check) and DefaultThreadCount (every
// command's --threads default), against what the kernel and the environment say.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <catch2/catch.hpp>

#include "safedock/common/available_cores.h"
#include "safedock/common/input_file.h"
#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

TEST_CASE("RequireRegularFile refuses directories, FIFOs and devices, naming the path, while files and missing paths pass") {
  testing::TempFolder dir("safedock_input_checks_test");
  const std::string file = (dir.path / "a.yaml").string(), fifo = (dir.path / "pipe").string();
  std::ofstream(file) << "x: 1\n";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_NOTHROW(RequireRegularFile(file, "scenario file"));
  CHECK_NOTHROW(RequireRegularFile((dir.path / "missing").string(), "scenario file"));
  CHECK_THROWS_WITH(RequireRegularFile(fifo, "scenario file"),
                    "scenario file '" + fifo + "' is a FIFO (named pipe), expected a file");
  CHECK_THROWS_WITH(RequireRegularFile(dir.path.string(), "scene file"),
                    "scene file '" + dir.path.string() + "' is a directory, expected a file");
  CHECK_THROWS_WITH(RequireRegularFile("/dev/null", "checkpoint"), "checkpoint '/dev/null' is a device, expected a file");
  // A symbolic link is judged by what it names.
  const std::string link = (dir.path / "link").string();
  std::filesystem::create_symlink(fifo, link);
  CHECK_THROWS_AS(RequireRegularFile(link, "CSV file"), std::invalid_argument);
}

TEST_CASE("DefaultThreadCount: the cores divided among the node's MPI ranks, at least one") {
  CHECK(DefaultThreadCount(8, nullptr) == 8);
  CHECK(DefaultThreadCount(8, "2") == 4);
  CHECK(DefaultThreadCount(8, "3") == 2);
  CHECK(DefaultThreadCount(2, "4") == 1);
  CHECK(DefaultThreadCount(0, nullptr) == 1);
  // A value that is not a positive count is ignored.
  CHECK(DefaultThreadCount(6, "") == 6);
  CHECK(DefaultThreadCount(6, "two") == 6);
  CHECK(DefaultThreadCount(6, "0") == 6);
  CHECK(DefaultThreadCount(6, "2x") == 6);
  // The affinity mask: never more than the machine has, at least one.
  CHECK(AvailableCores() >= 1);
  CHECK(AvailableCores() <= static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

}  // namespace
}  // namespace safedock
