// The YAML reading helper every safedock file parser uses: values, lists, maps,
// duplicate and unknown keys, each error naming the file, line, key and value.
#include "safedock/common/internal/yaml_reader.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace safedock::internal {
namespace {

using Catch::Contains;
using Catch::StartsWith;

// The message of running `read` on the root of `yaml` (file "f.yaml"), "" if none.
template <class Read>
std::string Error(const std::string& yaml, Read read) {
  try {
    YamlDocument document("f.yaml", "the file");
    YamlMapReader root = document.Root(yaml);
    read(root);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("YamlMapReader: required and optional values of every type") {
  YamlDocument document("f.yaml", "the file");
  YamlMapReader r = document.Root("a: 1.5\nb: -3\nc: yes\nd: some text\ne: 18446744073709551615\nf: +.inf\n");
  CHECK(r.Required<double>("a") == 1.5);
  CHECK(r.Required<int>("b") == -3);
  CHECK(r.Required<bool>("c"));
  CHECK(r.Required<std::string>("d") == "some text");
  CHECK(r.Required<std::uint64_t>("e") == UINT64_MAX);
  CHECK(std::isinf(r.Required<double>("f")));
  CHECK(r.Optional("missing", 7) == 7);
  CHECK(r.Optional("a", 0.0) == 1.5);
  CHECK(r.OptionalFinite("missing", 2.0) == 2.0);
  CHECK_NOTHROW(r.RefuseUnknownKeys());
  // Numbers read exactly (std::from_chars, not a stream).
  YamlDocument exact("f.yaml", "the file");
  CHECK(exact.Root("x: 0.1").Required<double>("x") == 0.1);
}

TEST_CASE("YamlMapReader: wrong values name the file, line, key and text") {
  CHECK(Error("a: 1\nb: abc\n", [](YamlMapReader& r) { r.Required<double>("b"); }) ==
        "f.yaml:2: b = 'abc' is not a number");
  CHECK(Error("a: .nan\n", [](YamlMapReader& r) { r.OptionalFinite("a", 0.0); }) ==
        "f.yaml:1: a = '.nan' is not finite, expected a finite number");
  CHECK(Error("a: 1e400\n", [](YamlMapReader& r) { r.Required<double>("a"); }) ==
        "f.yaml:1: a = '1e400' is beyond the range of a double");
  CHECK(Error("a: 2.5\n", [](YamlMapReader& r) { r.Required<int>("a"); }) == "f.yaml:1: a = '2.5' is not an integer");
  CHECK(Error("a: 3000000000\n", [](YamlMapReader& r) { r.Required<int>("a"); }) ==
        "f.yaml:1: a = '3000000000' is beyond the range of an int");
  CHECK(Error("a: -1\n", [](YamlMapReader& r) { r.Required<std::uint64_t>("a"); }) ==
        "f.yaml:1: a = '-1' is not an integer >= 0");
  CHECK(Error("a: maybe\n", [](YamlMapReader& r) { r.Required<bool>("a"); }) ==
        "f.yaml:1: a = 'maybe' is not a boolean, expected true or false");
  CHECK(Error("a: [1]\n", [](YamlMapReader& r) { r.Required<std::string>("a"); }) ==
        "f.yaml:1: a is a sequence, expected a string");
  CHECK(Error("x: 1\na:\n", [](YamlMapReader& r) { r.Required<double>("a"); }) ==
        "f.yaml:2: a has no value, expected a number");
  CHECK(Error("x: 1\n", [](YamlMapReader& r) { r.Required<double>("a"); }) ==
        "f.yaml:1: a is missing, expected a number");
  CHECK(Error("kind: round\n",
              [](YamlMapReader& r) {
                r.Get("kind", "a or b").Choice<int>({{"a", 1}, {"b", 2}}, "kind", "a or b");
              }) == "f.yaml:1: kind = 'round' is not a valid kind, expected a or b");
}

TEST_CASE("YamlMapReader: lists of N numbers and lists of any length") {
  YamlDocument document("f.yaml", "the file");
  YamlMapReader r = document.Root("v: [1, 2, 3]\nw:\n  - 4\n  - 5\n");
  std::array<double, 3> v{};
  CHECK(r.OptionalNumbers("v", &v, Finiteness::kFinite));
  CHECK(v == std::array<double, 3>{1.0, 2.0, 3.0});
  std::array<double, 2> none{9.0, 9.0};
  CHECK_FALSE(r.OptionalNumbers("none", &none));
  CHECK(none[0] == 9.0);
  const std::vector<YamlValue> w = r.Get("w", "a list").Elements("a list");
  REQUIRE(w.size() == 2);
  CHECK(w[1].path() == "w[1]");
  CHECK(w[1].Int() == 5);
  CHECK(document.Line("w[1]") == 4);

  std::array<double, 3> three{};
  CHECK(Error("v: [1, 2]\n", [&](YamlMapReader& m) { m.OptionalNumbers("v", &three); }) ==
        "f.yaml:1: v has 2 entries, expected 3");
  CHECK(Error("v: 1\n", [&](YamlMapReader& m) { m.OptionalNumbers("v", &three); }) ==
        "f.yaml:1: v is a scalar ('1'), expected a sequence of 3 numbers");
  CHECK(Error("v:\n  - 1\n  - x\n  - 3\n", [&](YamlMapReader& m) { m.OptionalNumbers("v", &three); }) ==
        "f.yaml:3: v[1] = 'x' is not a number");
  CHECK(Error("v: [1, -.inf, 3]\n", [&](YamlMapReader& m) { m.OptionalNumbers("v", &three, Finiteness::kFinite); }) ==
        "f.yaml:1: v[1] = '-.inf' is not finite, expected a finite number");
}

TEST_CASE("YamlMapReader: duplicate keys are refused in every map, nested ones too") {
  const auto read_all = [](YamlMapReader& r) {
    r.Optional("a", 0.0);
    YamlMapReader inner = r.Map("m");
    inner.Optional("x", 0.0);
    inner.RefuseUnknownKeys();
    r.RefuseUnknownKeys();
  };
  CHECK(Error("a: 0.35\nm: {x: 1}\na: -5\n", read_all) == "f.yaml:3: duplicate key 'a' (first given at line 1)");
  CHECK(Error("m:\n  x: 1\n  x: 2\n", read_all) == "f.yaml:3: duplicate key 'm.x' (first given at line 2)");
  CHECK(Error("m: {x: 1, x: 1}\n", read_all) == "f.yaml:1: duplicate key 'm.x' (first given at line 1)");
  // A list of maps: each element is a map of its own.
  CHECK_THAT(Error("l:\n  - {k: 1}\n  - {k: 1, k: 2}\n",
                   [](YamlMapReader& r) {
                     for (const YamlValue& e : r.Get("l", "a list").Elements("a list")) e.Map();
                   }),
             StartsWith("f.yaml:3: duplicate key 'l[1].k'"));
}

TEST_CASE("YamlValue::RefuseDuplicateKeys: a block kept whole is checked at every depth") {
  const auto check = [](YamlMapReader& r) { r.Get("info", "a map").RefuseDuplicateKeys(); };
  CHECK(Error("info: {a: 1, b: [{c: 1}, {d: 1}]}\n", check).empty());
  CHECK(Error("info:\n  a: 1\n  b:\n    - {c: 1, c: 2}\n", check) ==
        "f.yaml:4: duplicate key 'info.b[0].c' (first given at line 4)");
  CHECK(Error("info:\n  a:\n    x: 1\n    x: 1\n", check) == "f.yaml:4: duplicate key 'info.a.x' (first given at line 3)");
}

TEST_CASE("YamlMapReader: unknown keys and maps of the wrong kind list the known keys") {
  const auto read = [](YamlMapReader& r) {
    r.Optional("alpha", 0.0);
    YamlMapReader inner = r.Map("inner");
    inner.Optional("x", 0.0);
    inner.Optional("y", 0.0);
    inner.RefuseUnknownKeys();
    r.RefuseUnknownKeys();
  };
  CHECK(Error("alpha: 1\nbeta: 2\n", read) == "f.yaml:2: unknown key 'beta'; expected one of alpha, inner");
  CHECK(Error("inner:\n  z: 1\n", read) == "f.yaml:2: unknown key 'inner.z'; expected one of x, y");
  CHECK(Error("inner: 3\n", read) == "f.yaml:1: inner is a scalar ('3'), expected a map with keys x, y");
  CHECK(Error("- 1\n", read) == "f.yaml:1: the file is a sequence, expected a map with keys alpha, inner");
  CHECK(Error("? [a, b]\n: 1\n", read) == "f.yaml:1: a key of the file is not a string");
  CHECK(Error("", read).empty());
  CHECK(Error("# only a comment\n", read).empty());
}

TEST_CASE("YamlDocument: syntax errors, several documents and lines for later checks") {
  CHECK_THAT(Error("a: [1, 2\nb: 3\n", [](YamlMapReader&) {}), StartsWith("f.yaml:") && Contains("YAML syntax error"));
  CHECK(Error("a: 1\n---\na: 2\n", [](YamlMapReader&) {}) == "f.yaml:3: the file holds 2 YAML documents, expected one");

  YamlDocument document("f.yaml", "the file");
  YamlMapReader r = document.Root("a: 1\nm:\n  x: 2\n");
  r.Map("m").Optional("x", 0.0);
  CHECK(document.Line("m.x") == 3);
  CHECK(document.Line("nothing") == 0);
  // A check after reading names the key's line, else the nearest enclosing key's.
  CHECK_THROWS_WITH(document.Fail({"m.x"}, "x is too big"), "f.yaml:3: x is too big");
  CHECK_THROWS_WITH(document.Fail({"m.y"}, "y is missing"), "f.yaml:2: y is missing");
  CHECK_THROWS_WITH(document.Fail({"z"}, "z is wrong"), "f.yaml: z is wrong");
}

// Found by tests/fuzz: yaml-cpp 0.7's LoadAll never returns on a ',' at the top level
// (it adds null documents until memory runs out; yaml-cpp issue 1040).
TEST_CASE("YamlDocument: a ',' at the top level is a syntax error, not a hang") {
  for (const std::string yaml : {",", ",iterations: 2\n", "a: 1\n...\n,\n", ",\n,\n"}) {
    INFO(yaml);
    CHECK_THAT(Error(yaml, [](YamlMapReader&) {}),
               StartsWith("f.yaml:") && Contains("YAML syntax error") && Contains("unexpected ','"));
  }
  // Commas where YAML allows them still read.
  YamlDocument document("f.yaml", "the file");
  CHECK(document.Root("a: [1, 2]\nb: {c: 3, d: 4}\ne: x, y\n").Required<std::string>("e") == "x, y");
}

}  // namespace
}  // namespace safedock::internal
