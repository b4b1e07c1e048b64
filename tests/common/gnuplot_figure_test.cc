#include "safedock/common/gnuplot_figure.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "tests/support/temp_folder.h"

namespace safedock {
namespace {

// Whether the gnuplot program can be run here (the figures need it; the tests of the
// writing skip with a message without it).
bool HaveGnuplot() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

TEST_CASE("GnuplotQuote doubles single quotes inside a gnuplot string literal") {
  CHECK(GnuplotQuote("plain") == "'plain'");
  CHECK(GnuplotQuote("it's") == "'it''s'");
  CHECK(GnuplotQuote("") == "''");
}

TEST_CASE("RunGnuplot writes a whole PNG figure, also to a path with a quote in it") {
  if (!HaveGnuplot()) {
    WARN("gnuplot is not installed: RunGnuplot's PNG writing not checked");
    return;
  }
  testing::TempFolder dir("safedock_gnuplot_figure_test");
  const std::string png = (dir.path / "a 'quoted' figure.png").string();
  RunGnuplot("set terminal pngcairo size 300,200\nset output " + GnuplotQuote(png) + "\nplot sin(x) notitle\n",
             "the test figure");
  REQUIRE(std::filesystem::exists(png));
  const std::string bytes = testing::ReadAll(png);
  REQUIRE(bytes.size() > 12);
  CHECK(bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  CHECK(bytes.compare(bytes.size() - 8, 4, "IEND") == 0);
}

TEST_CASE("RunGnuplot reports gnuplot's messages when the script fails") {
  if (!HaveGnuplot()) {
    WARN("gnuplot is not installed: RunGnuplot's failure message not checked");
    return;
  }
  CHECK_THROWS_WITH(RunGnuplot("this is not gnuplot\n", "the broken figure"),
                    Catch::Contains("gnuplot failed") && Catch::Contains("while drawing the broken figure"));
}

}  // namespace
}  // namespace safedock
