// common/format.h: round-trip text for files, JSON without infinities, message text.
#include "safedock/common/format.h"

#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace safedock {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Read(const std::string& text) {
  double v = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

TEST_CASE("FormatDouble: the shortest text that reads back exactly") {
  CHECK(FormatDouble(0.1) == "0.1");
  CHECK(FormatDouble(60.0) == "60");
  CHECK(FormatDouble(1e-6) == "1e-06");
  CHECK(FormatDouble(-kInf) == "-inf");
  for (double v : {1.0 / 3.0, 0.1 + 0.2, 5e-324, std::numeric_limits<double>::max(), -2.5e-17}) {
    CHECK(Read(FormatDouble(v)) == v);
  }
}

TEST_CASE("FormatYamlDouble: always a YAML float") {
  CHECK(FormatYamlDouble(60.0) == "60.0");
  CHECK(FormatYamlDouble(1e-6) == "1.0e-06");
  CHECK(FormatYamlDouble(0.8) == "0.8");
  CHECK(FormatYamlDouble(kInf) == ".inf");
  CHECK(FormatYamlDouble(-kInf) == "-.inf");
  CHECK(FormatYamlDouble(kNaN) == ".nan");
}

TEST_CASE("FormatJsonNumber: null for what JSON cannot hold") {
  CHECK(FormatJsonNumber(0.25) == "0.25");
  CHECK(FormatJsonNumber(1.0 / 3.0) == "0.3333333333333333");
  CHECK(FormatJsonNumber(-kInf) == "null");
  CHECK(FormatJsonNumber(kInf) == "null");
  CHECK(FormatJsonNumber(kNaN) == "null");
}

TEST_CASE("FormatForMessage and FormatFixed: short text for people") {
  CHECK(FormatForMessage(1.2732395447351628) == "1.27324");
  CHECK(FormatForMessage(1.2732395447351628, 3) == "1.27");
  CHECK(FormatForMessage(2.5e-7) == "2.5e-07");
  CHECK(FormatForMessage(kInf) == "inf");
  CHECK(FormatFixed(0.25, 3) == "0.250");
  CHECK(FormatFixed(0.25, 3, true) == "0.25");
  CHECK(FormatFixed(2.0, 3, true) == "2");
  CHECK(FormatFixed(1234.5678, 1) == "1234.6");
  CHECK_THROWS_AS(FormatFixed(1.0, -1), std::invalid_argument);
}

}  // namespace
}  // namespace safedock
