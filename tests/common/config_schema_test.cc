// common/config_schema.h and its YAML reader (common/internal/config_schema_yaml.h):
// nested keys, enums by name, fixed-size vectors, 64-bit integers, strings that need
// quoting, and a schema known only at run time (a filter's settings in a map).
#include "safedock/common/config_schema.h"

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <map>
#include <stdexcept>
#include <string>

#include "safedock/common/internal/config_schema_yaml.h"

namespace safedock::config {
namespace {

using Catch::Contains;

enum class Scheme { kRk4, kDopri5 };

// A scenario-like config: nested maps, an enum, a fixed-size vector, 64-bit integers.
struct Sample {
  double horizon = 60.0;
  Scheme scheme = Scheme::kDopri5;
  double rtol = 1e-6;
  std::int64_t max_steps = 5'000'000'000;
  Eigen::Vector3d x0 = Eigen::Vector3d(0.5, -1.0, 2.0);
  std::string note = "plain/path.yaml";
  double phi_r0 = 1.0;
  bool enabled = true;
};

const FieldTable<Sample>& SampleFields() {
  static const FieldTable<Sample> table = {
      Bind<Sample>(
          {.key = "horizon", .range = FieldRange().Above(0).Below(kInfinity), .units = "s", .doc = "episode length"},
          &Sample::horizon),
      BindChoice<Sample>(
          {.key = "integrator.scheme", .doc = "the method"}, &Sample::scheme,
          std::vector<std::pair<std::string, Scheme>>{{"rk4", Scheme::kRk4}, {"dopri5", Scheme::kDopri5}}),
      Bind<Sample>({.key = "integrator.rtol", .range = FieldRange().Above(0).AtMost(1), .doc = "relative tolerance"},
                   &Sample::rtol),
      Bind<Sample>({.key = "integrator.max_steps", .range = FieldRange().AtLeast(1), .doc = "step budget"},
                   &Sample::max_steps),
      Bind<Sample>({.key = "x0", .range = FieldRange().AtLeast(-10).AtMost(10), .units = "m", .doc = "initial state"},
                   &Sample::x0),
      Bind<Sample>({.key = "note", .doc = "free text"}, &Sample::note),
      Bind<Sample>({.key = "funnel.phi.r0", .range = FieldRange().Above(0), .doc = "initial radius"}, &Sample::phi_r0),
      Bind<Sample>({.key = "funnel.enabled", .doc = "guarded"}, &Sample::enabled),
  };
  return table;
}

Sample Read(const std::string& yaml) {
  internal::YamlDocument document("t.yaml", "the sample");
  internal::YamlMapReader root = document.Root(yaml);
  internal::FieldReader reader(&root);
  Sample s;
  internal::ReadFields(reader, SampleFields(), &s);
  reader.RefuseUnknownKeys();
  return s;
}

std::string Error(const std::string& yaml) {
  try {
    Read(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("Config schema: nested keys are written as nested maps, commented, and read back") {
  Sample s;
  s.scheme = Scheme::kRk4;
  s.rtol = 1.0 / 3.0;
  s.max_steps = -1;  // written as is (the range is the reader's business)
  s.x0 = Eigen::Vector3d(0.1, 0.2, 0.3);
  const std::string yaml = FieldsToYaml(SampleFields(), s, {"a sample"});
  CHECK(yaml ==
        "# a sample\n"
        "horizon: 60.0               # episode length [s]; 0 < horizon < inf\n"
        "integrator:\n"
        "  scheme: rk4               # the method; rk4 or dopri5\n"
        "  rtol: 0.3333333333333333  # relative tolerance; 0 < integrator.rtol <= 1\n"
        "  max_steps: -1             # step budget; integrator.max_steps >= 1\n"
        "x0: [0.1, 0.2, 0.3]         # initial state [m]; 3 numbers, each -10 <= x0 <= 10\n"
        "note: plain/path.yaml       # free text\n"
        "funnel:\n"
        "  phi:\n"
        "    r0: 1.0                 # initial radius; funnel.phi.r0 > 0\n"
        "  enabled: true             # guarded\n");
  // A layout: the maps' lines commented, each comment two spaces after its value.
  const YamlLayout layout{.map_comments = {{"integrator", "how"}, {"funnel.phi", "the funnel function"}},
                          .align_comments = false};
  CHECK(WriteYamlFields(Specs(SampleFields()), Values(SampleFields(), s), {}, layout) ==
        "horizon: 60.0  # episode length [s]; 0 < horizon < inf\n"
        "integrator:  # how\n"
        "  scheme: rk4  # the method; rk4 or dopri5\n"
        "  rtol: 0.3333333333333333  # relative tolerance; 0 < integrator.rtol <= 1\n"
        "  max_steps: -1  # step budget; integrator.max_steps >= 1\n"
        "x0: [0.1, 0.2, 0.3]  # initial state [m]; 3 numbers, each -10 <= x0 <= 10\n"
        "note: plain/path.yaml  # free text\n"
        "funnel:\n"
        "  phi:  # the funnel function\n"
        "    r0: 1.0  # initial radius; funnel.phi.r0 > 0\n"
        "  enabled: true  # guarded\n");
  s.max_steps = 7'000'000'000;
  const Sample back = Read(FieldsToYaml(SampleFields(), s, {}));
  CHECK(Values(SampleFields(), back) == Values(SampleFields(), s));
  CHECK(back.x0 == s.x0);
  CHECK(back.scheme == Scheme::kRk4);
  CHECK(back.max_steps == 7'000'000'000);
}

TEST_CASE("Config schema: nested maps refuse unknown keys, values and elements out of range at their lines") {
  CHECK(Error("integrator:\n  rtol: 0.1\n  rtoll: 0.2\n") ==
        "t.yaml:3: unknown key 'integrator.rtoll'; expected one of scheme, rtol, max_steps");
  CHECK(Error("integrator:\n  rtol: 0\n") ==
        "t.yaml:2: integrator.rtol = 0.0 is out of range, expected 0 < integrator.rtol <= 1");
  CHECK(Error("integrator:\n  max_steps: 0\n") ==
        "t.yaml:2: integrator.max_steps = 0 is out of range, expected integrator.max_steps >= 1");
  CHECK(Error("integrator: {scheme: euler}\n") ==
        "t.yaml:1: integrator.scheme = 'euler' is not a valid scheme, expected rk4 or dopri5");
  CHECK(Error("funnel:\n  phi: {r0: -1}\n") ==
        "t.yaml:2: funnel.phi.r0 = -1.0 is out of range, expected funnel.phi.r0 > 0");
  CHECK(Error("x0: [1, 2]\n") == "t.yaml:1: x0 has 2 entries, expected 3");
  CHECK(Error("x0:\n  - 1\n  - 11\n  - 0\n") == "t.yaml:3: x0 = 11.0 is out of range, expected -10 <= x0 <= 10");
  CHECK(Error("funnel: 3\n") == "t.yaml:1: funnel is a scalar ('3'), expected a map with keys phi, enabled");
  CHECK(Error("integrator:\n  rtol: 0.1\n  rtol: 0.2\n") ==
        "t.yaml:3: duplicate key 'integrator.rtol' (first given at line 2)");
  CHECK(Error("horizon: .nan\n") == "t.yaml:1: horizon = .nan is out of range, expected 0 < horizon < inf");
}

TEST_CASE("Config schema: strings are written plain when safe, else quoted, and read back exactly") {
  for (const std::string text : {"", "null", "~", "a b", "x: y", "#hash", " lead", "tab\there", "line\nbreak",
                                 "quote\"back\\slash", "true", "1.5", "-x", "ünïcode", "\x01"}) {
    INFO(text);
    Sample s;
    s.note = text;
    CHECK(Read(FieldsToYaml(SampleFields(), s, {})).note == text);
  }
  Sample s;
  s.note = "a b";
  CHECK_THAT(FieldsToYaml(SampleFields(), s, {}), Contains("note: \"a b\""));
}

TEST_CASE("Config schema: an in-memory value is checked with the reader's messages") {
  const FieldSpec& rtol = FindField(SampleFields(), "integrator.rtol")->spec;
  CHECK(CheckFieldValue(rtol, 0.5) == std::nullopt);
  CHECK(CheckFieldValue(rtol, 1.5) == "integrator.rtol = 1.5 is out of range, expected 0 < integrator.rtol <= 1");
  CHECK(CheckFieldValue(rtol, true) == "integrator.rtol holds a bool, expected a number");
  Sample s;
  s.x0[1] = 20.0;
  std::string message;
  ValidateFields(SampleFields(), s, [&](const std::string& key, const std::string& m) { message = key + ": " + m; });
  CHECK(message == "x0: x0 = 20.0 is out of range, expected -10 <= x0 <= 10");
  FieldSpec list{.key = "widths", .kind = FieldKind::kIntList, .range = FieldRange().AtLeast(1).Count(1, 2)};
  CHECK(CheckFieldValue(list, std::vector<std::int64_t>{1, 2, 3}) == "widths has 3 entries, expected 1 to 2");
  CHECK(CheckFieldValue(list, std::vector<std::int64_t>{1, 3000000000}) ==
        "widths = 3000000000 is beyond the range of an int");
  CHECK(DescribeRange(list) == "1 to 2 entries, each widths >= 1");
  FieldSpec seed{.key = "seed", .kind = FieldKind::kUint64, .range = FieldRange().AtMost(10)};
  CHECK(CheckFieldValue(seed, std::uint64_t{18446744073709551615u}) ==
        "seed = 18446744073709551615 is out of range, expected seed <= 10");
}

TEST_CASE("Config schema: fields of one map must be contiguous") {
  const std::vector<FieldSpec> specs = {{.key = "a.x"}, {.key = "b"}, {.key = "a.y"}};
  CHECK_THROWS_WITH(WriteYamlFields(specs, {1.0, 2.0, 3.0}, {}),
                    "the fields of map 'a' are not contiguous (at 'a.y')");
}

// A schema known at run time: a registered filter's settings, numbers in a map.
TEST_CASE("Config schema: a run-time schema reads, checks, writes and tables a map of numbers") {
  const std::vector<FieldSpec> specs = {
      {.key = "safety_filter.gain", .range = FieldRange().Above(0), .units = "1/s", .doc = "CBF gain"},
      {.key = "safety_filter.margin",
       .range = FieldRange().AtLeast(0).Below(1),
       .units = "m",
       .doc = "distance margin"}};
  std::map<std::string, double> settings = {{"safety_filter.gain", 2.0}, {"safety_filter.margin", 0.1}};
  auto read = [&](const std::string& yaml) {
    internal::YamlDocument document("f.yaml", "the scenario");
    internal::YamlMapReader root = document.Root(yaml);
    internal::FieldReader reader(&root);
    root.Find("name");  // a key read by hand
    for (const FieldSpec& spec : specs) {
      if (const auto value = reader.Read(spec)) settings[spec.key] = std::get<double>(*value);
    }
    reader.RefuseUnknownKeys();
  };
  read("name: cbf\nsafety_filter:\n  gain: 5\n");
  CHECK(settings["safety_filter.gain"] == 5.0);
  CHECK_THROWS_WITH(read("safety_filter:\n  margin: 1\n"),
                    "f.yaml:2: safety_filter.margin = 1.0 is out of range, expected 0 <= safety_filter.margin < 1");
  CHECK_THROWS_WITH(read("safety_filter:\n  gian: 1\n"),
                    "f.yaml:2: unknown key 'safety_filter.gian'; expected one of gain, margin");
  const std::vector<FieldValue> values = {settings["safety_filter.gain"], settings["safety_filter.margin"]};
  CHECK(WriteYamlFields(specs, values, {}) ==
        "safety_filter:\n"
        "  gain: 5.0    # CBF gain [1/s]; safety_filter.gain > 0\n"
        "  margin: 0.1  # distance margin [m]; 0 <= safety_filter.margin < 1\n");
  CHECK(RenderMarkdownTable(specs, values) ==
        "| key | default | range | units | meaning |\n"
        "|---|---|---|---|---|\n"
        "| `safety_filter.gain` | `5.0` | safety_filter.gain > 0 | 1/s | CBF gain |\n"
        "| `safety_filter.margin` | `0.1` | 0 <= safety_filter.margin < 1 | m | distance margin |\n");
}

// The same settings as fields of a config (the filter's specs bound at run time to a map member).
struct Guarded {
  std::string filter = "cbf";
  std::map<std::string, double> settings = {{"gain", 2.0}, {"margin", 0.1}};
};

TEST_CASE("Config schema: a run-time schema's entries bind into a config's table beside its fixed fields") {
  const std::vector<FieldSpec> filter_specs = {  // as a registered filter would supply them
      {.key = "gain", .range = FieldRange().Above(0), .units = "1/s", .doc = "CBF gain"},
      {.key = "margin", .range = FieldRange().AtLeast(0).Below(1), .units = "m", .doc = "distance margin"}};
  FieldTable<Guarded> table = {Bind<Guarded>({.key = "filter", .doc = "the filter"}, &Guarded::filter)};
  for (FieldSpec spec : filter_specs) {
    const std::string name = spec.key;
    spec.key = "safety_filter." + name;
    table.push_back(BindMapEntry<Guarded>(spec, &Guarded::settings, name));
  }
  internal::YamlDocument document("g.yaml", "the scenario");
  internal::YamlMapReader root = document.Root("filter: cbf\nsafety_filter: {margin: 0.25}\n");
  internal::FieldReader reader(&root);
  Guarded g;
  internal::ReadFields(reader, table, &g);
  reader.RefuseUnknownKeys();
  CHECK(g.settings == std::map<std::string, double>{{"gain", 2.0}, {"margin", 0.25}});
  g.settings["gain"] = -1.0;
  std::string message;
  ValidateFields(table, g, [&](const std::string&, const std::string& m) { message = m; });
  CHECK(message == "safety_filter.gain = -1.0 is out of range, expected safety_filter.gain > 0");
  g.settings.erase("gain");
  CHECK_THROWS_WITH(Values(table, g), "no setting 'gain'");
}

}  // namespace
}  // namespace safedock::config
