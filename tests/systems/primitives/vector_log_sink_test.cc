#include "safedock/systems/primitives/vector_log_sink.h"

#include <unistd.h>

#include <string>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "safedock/common/csv.h"

namespace safedock {
namespace {

TEST_CASE("VectorLog writes CSV with a header that reads back exactly") {
  VectorLog log(2);
  log.Add(0.0, Eigen::Vector2d(1.0 / 3.0, -2.0));
  log.Add(0.1, Eigen::Vector2d(1e-300, 5.5));
  CHECK_THROWS_WITH(log.Add(0.2, Eigen::Vector3d(1, 2, 3)), Catch::Contains("expected 2"));
  const auto path = 
      (std::filesystem::temp_directory_path() / ("safedock_vector_log_test_" + std::to_string(::getpid()) + ".csv")).string();
  log.WriteCsv(path, {"a", "b"});
  const NumericCsv csv = ReadNumericCsv(path, {"t", "a", "b"});
  REQUIRE(csv.rows.size() == 2);
  CHECK(csv.rows[0][1] == 1.0 / 3.0);
  CHECK(csv.rows[1][0] == 0.1);
  CHECK(csv.rows[1][1] == 1e-300);
  CHECK_THROWS_WITH(log.ToCsv({"only_one"}), Catch::Contains("1 column names for 2 values"));
  std::filesystem::remove(path);
}

TEST_CASE("A log lives in its context: two contexts log independently") {
  VectorLogSink sink(1, 0.0, "sink");
  auto a = sink.CreateDefaultContext();
  auto b = sink.CreateDefaultContext();
  sink.GetMutableLog(a.get()).Add(1.0, Eigen::VectorXd::Constant(1, 2.0));
  CHECK(sink.GetLog(*a).num_samples() == 1);
  CHECK(sink.GetLog(*b).num_samples() == 0);
  CHECK(sink.GetLog(*a->Clone()).num_samples() == 1);
}

}  // namespace
}  // namespace safedock
