#include "safedock/diagrams/docking/docking_scenario.h"
#include "tests/support/doc_section.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/systems/control/control_barrier_filter.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "safedock/systems/control/sampled_policy.h"

namespace safedock {
namespace {

using Catch::Contains;

// Field-by-field equality of two scenarios (exact: the YAML must round-trip bits).
void CheckEqual(const DockingScenario& a, const DockingScenario& b) {
  CHECK(a.safety_filter.kind == b.safety_filter.kind);
  // The writer writes every setting of the kind (defaults included): compare resolved.
  CHECK(ResolveSafetyFilterSettings(a.safety_filter).entries() == ResolveSafetyFilterSettings(b.safety_filter).entries());
  CHECK(a.funnel.kind == b.funnel.kind);
  CHECK(a.funnel.phi == b.funnel.phi);
  CHECK(a.funnel.r0 == b.funnel.r0);
  CHECK(a.funnel.r_inf == b.funnel.r_inf);
  CHECK(a.funnel.c == b.funnel.c);
  REQUIRE((a.funnel.profile == nullptr) == (b.funnel.profile == nullptr));
  if (a.funnel.profile) {
    CHECK(a.funnel.profile->times() == b.funnel.profile->times());
    CHECK(a.funnel.profile->phis() == b.funnel.profile->phis());
  }
  CHECK(a.lambda == b.lambda);
  CHECK(a.dwell_time == b.dwell_time);
  CHECK(a.policy_period == b.policy_period);
  CHECK(a.horizon == b.horizon);
  CHECK(a.action_lower == b.action_lower);
  CHECK(a.action_upper == b.action_upper);
  CHECK(a.reference == b.reference);
  CHECK(a.initial_state == b.initial_state);
  CHECK(a.integrator.integrator == b.integrator.integrator);
  CHECK(a.integrator.rtol == b.integrator.rtol);
  CHECK(a.integrator.atol == b.integrator.atol);
  CHECK(a.integrator.max_step == b.integrator.max_step);
  CHECK(a.integrator.min_step == b.integrator.min_step);
  CHECK(a.integrator.fixed_step == b.integrator.fixed_step);
  CHECK(a.integrator.witness_tolerance == b.integrator.witness_tolerance);
  CHECK(a.log_period == b.log_period);
  CHECK(a.plant.body_mass == b.plant.body_mass);
  CHECK(a.plant.body_length == b.plant.body_length);
  CHECK(a.plant.body_width == b.plant.body_width);
  CHECK(a.plant.body_height == b.plant.body_height);
  CHECK(a.plant.link1_mass == b.plant.link1_mass);
  CHECK(a.plant.link2_mass == b.plant.link2_mass);
  CHECK(a.plant.link_radius == b.plant.link_radius);
  CHECK(a.plant.link1_length == b.plant.link1_length);
  CHECK(a.plant.link2_length == b.plant.link2_length);
  CHECK(a.plant.shoulder == b.plant.shoulder);
  CHECK(a.input_limit == b.input_limit);
  CHECK(a.measurement_noise.y_sigma == b.measurement_noise.y_sigma);
  CHECK(a.measurement_noise.y_dot_sigma == b.measurement_noise.y_dot_sigma);
  CHECK(a.measurement_noise.period == b.measurement_noise.period);
}

// The message of ParseDockingScenario(yaml, "scenario.yaml"), or "" if it succeeds.
std::string ParseError(const std::string& yaml) {
  try {
    ParseDockingScenario(yaml, "scenario.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Parsing `yaml` fails on `line` with a message containing `key` and `what`.
void CheckError(const std::string& yaml, int line, const std::string& key, const std::string& what = "") {
  const std::string message = ParseError(yaml);
  INFO("YAML:\n" << yaml << "message: " << message);
  CHECK_THAT(message, Catch::StartsWith("scenario.yaml:" + std::to_string(line) + ": "));
  CHECK_THAT(message, Contains(key));
  CHECK_THAT(message, Contains(what));
}

// A scenario unlike the default in every field, with awkward doubles.
DockingScenario OddScenario() {
  DockingScenario s;
  s.safety_filter = SafetyFilterChoice("cbf");
  s.safety_filter.settings = {{"k0", 1.0 / 3.0}, {"k1", 7.0 / 9.0}, {"margin", 0.1 / 3.0}};
  s.funnel.kind = FunnelSpec::Kind::kExponential;
  s.funnel.phi = 1.0 / 3.0;
  s.funnel.r0 = 0.1 + 0.2;
  s.funnel.r_inf = 1e-3 / 7.0;
  s.funnel.c = 0.0;
  s.lambda = std::nextafter(0.8, 1.0);
  s.dwell_time = 2.0 / 3.0;
  s.policy_period = 0.25;
  s.horizon = 123.456789012345678;
  for (int i = 0; i < 9; ++i) {
    s.action_lower[i] = -1.0 / (i + 3.0);
    s.action_upper[i] = std::sqrt(i + 2.0) * 1e10;
  }
  s.reference = "plans/ref #1: \"a\\b\"\t.csv";
  for (int i = 0; i < 18; ++i) s.initial_state[i] = 1e-3 * std::sin(i + 1.0);
  s.initial_state[16] += std::numbers::pi / 40;  // psi1_dot follows the reference
  s.integrator.integrator = IntegratorScheme::kRk4;
  s.integrator.rtol = 1.0 / 9e7;
  s.integrator.atol = 5e-300;
  s.integrator.max_step = 0.0;
  s.integrator.min_step = 0.0;
  s.integrator.fixed_step = 1e-4 / 3.0;
  s.integrator.witness_tolerance = 1e-14;
  s.log_period = 0.01;
  s.plant.body_mass = 300.0 * 1.1;
  s.plant.body_length = 1.0 / 3.0;
  s.plant.body_width = 0.5 * 0.9;
  s.plant.body_height = 0.7;
  s.plant.link1_mass = 1.0 + 1e-12;
  s.plant.link2_mass = 0.8;
  s.plant.link_radius = 0.1 / 7.0;
  s.plant.link1_length = 1.2;
  s.plant.link2_length = 0.85;
  s.plant.shoulder = Eigen::Vector3d(0.4 * 1.2, -1e-3, 0.25 / 3.0);
  s.input_limit = 6.5;
  s.measurement_noise = {1.0 / 3e3, 2.0 / 3e3, 0.01};
  return s;
}

TEST_CASE("The default scenario is the seed paper's") {
  const DockingScenario s;
  CHECK(s.safety_filter.kind == "dwell_time_funnel");
  CHECK(s.funnel.kind == FunnelSpec::Kind::kConstant);
  CHECK(s.funnel.phi == 8.0 / std::numbers::pi);
  CHECK(s.lambda == 0.8);
  CHECK(s.dwell_time == 1.0);
  CHECK(s.policy_period == 1.0);
  CHECK(s.horizon == 60.0);
  const auto [lower, upper] = SampledPolicy::SeedActionBounds();
  CHECK(Eigen::VectorXd(s.action_lower) == lower);
  CHECK(Eigen::VectorXd(s.action_upper) == upper);
  CHECK(s.action_upper[0] == 0.75);
  CHECK(s.action_upper[5] == 0.75);
  CHECK(s.action_lower[6] == -0.15);
  CHECK(s.action_lower[8] == -0.15);
  CHECK(s.reference == "paper");
  CHECK(s.initial_state.isZero(0.0));
  CHECK(s.integrator.integrator == IntegratorScheme::kDopri5);
  CHECK(s.integrator.rtol == 1e-6);
  CHECK(s.integrator.atol == 1e-8);
  CHECK(s.integrator.max_step == 0.05);
  const SimulatorConfig config;
  CHECK(s.integrator.min_step == config.min_step);
  CHECK(s.integrator.fixed_step == config.fixed_step);
  CHECK(s.integrator.witness_tolerance == config.witness_tolerance);
  CHECK(s.log_period == 0.1);
  CHECK_NOTHROW(ValidateDockingScenario(s));
}

TEST_CASE("Empty or comment-only YAML gives the default scenario") {
  CheckEqual(ParseDockingScenario(""), DockingScenario());
  CheckEqual(ParseDockingScenario("# nothing here\n"), DockingScenario());
  CheckEqual(ParseDockingScenario("funnel:\nintegrator:\n"), DockingScenario());
}

TEST_CASE("DockingScenarioToYaml reads back identically") {
  SECTION("the default") {
    const std::string yaml = DockingScenarioToYaml(DockingScenario());
    INFO(yaml);
    CHECK_THAT(yaml, Contains("value: 2.5464790894703255"));
    CHECK_THAT(yaml, Contains("lambda: 0.8  #"));
    CHECK_THAT(yaml, Contains("horizon: 60.0  #"));
    CHECK_THAT(yaml, Contains("rtol: 1.0e-06  #"));
    CHECK_THAT(yaml, Contains("scheme: dopri5  #"));
    CheckEqual(ParseDockingScenario(yaml), DockingScenario());
  }
  SECTION("every field changed") {
    const DockingScenario s = OddScenario();
    REQUIRE_NOTHROW(ValidateDockingScenario(s));
    const std::string yaml = DockingScenarioToYaml(s);
    INFO(yaml);
    CheckEqual(ParseDockingScenario(yaml), s);
    for (const std::string& kind : SafetyLayerRegistry::Global().Names()) {
      DockingScenario other = s;
      other.safety_filter = SafetyFilterChoice(kind);
      CheckEqual(ParseDockingScenario(DockingScenarioToYaml(other)), other);
    }
  }
  SECTION("every scheme and funnel type") {
    for (auto scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams, IntegratorScheme::kArkodeErk,
                        IntegratorScheme::kRk4}) {
      for (auto kind : {FunnelSpec::Kind::kConstant, FunnelSpec::Kind::kExponential}) {
        DockingScenario s;
        s.integrator.integrator = scheme;
        s.funnel.kind = kind;
        CheckEqual(ParseDockingScenario(DockingScenarioToYaml(s)), s);
      }
    }
  }
  SECTION("every key has a comment") {
    std::istringstream lines(DockingScenarioToYaml(OddScenario()));
    int keys = 0;
    for (std::string line; std::getline(lines, line);) {
      INFO(line);
      const auto first = line.find_first_not_of(' ');
      REQUIRE(first != std::string::npos);
      if (line[first] == '#') continue;
      ++keys;
      CHECK(line.find(":") < line.find("  # "));
      CHECK(line.find("  # ") != std::string::npos);
    }
    CHECK(keys == 48);  // safety_filter: kind and the CBF's three settings
  }
}

TEST_CASE("A profile funnel reads, evaluates and round-trips, and bad knots are refused with the line") {
  const std::string yaml = "funnel:\n  phi:\n    type: profile\n    times: [0, 2.5, 10]\n    values: [3, 30, 0.1]\n";
  const DockingScenario s = ParseDockingScenario(yaml, "scenario.yaml");
  REQUIRE(s.funnel.kind == FunnelSpec::Kind::kProfile);
  REQUIRE(s.funnel.profile);
  const FunnelFunction f = FunnelFromSpec(s.funnel);
  CHECK(f.phi(0.0) == 3.0);
  CHECK(f.phi(2.5) == 30.0);
  CHECK(f.phi(20.0) == 0.1);
  CHECK(f.phi(1.25) == Approx(16.5));  // the smootherstep's midpoint
  DockingScenario odd = s;
  odd.funnel.profile = std::make_shared<const FunnelProfile>(std::vector<double>{0.1, 1.0 / 3.0, 7.0},
                                                             std::vector<double>{std::numbers::pi, 2.0 / 7.0, 1e-3});
  CheckEqual(ParseDockingScenario(DockingScenarioToYaml(odd)), odd);
  CheckError("funnel:\n  phi:\n    type: profile\n", 3, "funnel.phi.type = profile needs funnel.phi.times");
  CheckError("funnel:\n  phi:\n    type: profile\n    times: [0, 1]\n", 2, "needs both times and values");
  CheckError("funnel:\n  phi:\n    type: profile\n    times: [0, 1, 1]\n    values: [1, 2, 3]\n", 4,
             "time[2] = 1 does not exceed time[1] = 1");
  CheckError("funnel:\n  phi:\n    type: profile\n    times: [0, 1]\n    values: [1, -2]\n", 4,
             "phi[1] = -2 is invalid");
  CheckError("funnel:\n  phi:\n    type: profile\n    times: [0, 1]\n    values: [1]\n", 4,
             "2 knot times but 1 values");
  CheckError("funnel:\n  phi:\n    type: profile\n    times: [0, .nan]\n    values: [1, 2]\n", 4,
             "funnel.phi.times[1]");
  CheckError("funnel:\n  phi:\n    type: spline\n", 3, "funnel.phi.type", "constant, exponential or profile");
}

TEST_CASE("A partial YAML overrides only the keys it names") {
  const DockingScenario s = ParseDockingScenario(
      "activation:\n"
      "  lambda: 0.5\n"
      "integrator: {scheme: rk4, fixed_step: 2e-3}\n"
      "funnel:\n"
      "  phi: {type: exponential, r0: 0.6}\n"
      "reference: plans/approach.csv\n");
  DockingScenario expected;
  expected.lambda = 0.5;
  expected.integrator.integrator = IntegratorScheme::kRk4;
  expected.integrator.fixed_step = 2e-3;
  expected.funnel.kind = FunnelSpec::Kind::kExponential;
  expected.funnel.r0 = 0.6;
  expected.reference = "plans/approach.csv";
  CheckEqual(s, expected);

  const DockingScenario t = ParseDockingScenario(
      "initial_state:\n"
      "  [0.01, 0, 0, 0, 0, 0, 0.1, -0.1, 0.05, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n"
      "horizon: +20\n"
      "log_period: .5\n"
      "funnel: {enabled: false}\n");
  DockingScenario expected_t;
  expected_t.initial_state[0] = 0.01;
  expected_t.initial_state[6] = 0.1;
  expected_t.initial_state[7] = -0.1;
  expected_t.initial_state[8] = 0.05;
  expected_t.horizon = 20.0;
  expected_t.log_period = 0.5;
  expected_t.safety_filter = SafetyFilterChoice("none");
  CheckEqual(t, expected_t);
}

TEST_CASE("Unknown and duplicate keys are reported with their path and line") {
  CheckError("horizon: 60\nhorizn: 5\n", 2, "unknown key 'horizn'",
             "expected one of funnel, safety_filter, activation, policy, horizon, reference, initial_state, integrator, log_period");
  CheckError("funnel:\n  enabled: true\n  phy: 3\n", 3, "unknown key 'funnel.phy'", "expected one of enabled, phi");
  CheckError("funnel:\n  phi:\n    type: constant\n    vale: 3\n", 4, "unknown key 'funnel.phi.vale'",
             "expected one of type, value, r0, r_inf, c");
  CheckError("integrator: {scheme: rk4, step: 0.1}\n", 1, "unknown key 'integrator.step'");
  CheckError("activation:\n  lambda: 0.5\n  lambda: 0.6\n", 3, "duplicate key 'activation.lambda'", "line 2");
  // Duplicates are refused at every level, also when the second would be valid.
  CheckError("horizon: 60\npolicy: {period: 1}\nhorizon: 30\n", 3, "duplicate key 'horizon'", "line 1");
  CheckError("funnel:\n  phi:\n    type: constant\n    value: 3\n    value: -3\n", 5,
             "duplicate key 'funnel.phi.value'", "line 4");
}

TEST_CASE("Wrong types are reported with their path, value and line") {
  CheckError("horizon: 60\npolicy:\n  action_lower: [-1, -1, -1, -1, -1, -1, -1, -1, -1]\n\n  period: abc\n", 5,
             "policy.period = 'abc' is not a number");
  CheckError("funnel:\n  enabled: maybe\n", 2, "funnel.enabled = 'maybe' is not a boolean");
  CheckError("activation: 3\n", 1, "activation is a scalar ('3'), expected a map with keys lambda, dwell_time");
  CheckError("horizon: 1e400\n", 1, "horizon = '1e400' is beyond the range of a double");
  CheckError("horizon: 60 s\n", 1, "horizon = '60 s' is not a number");
  CheckError("horizon: [1, 2]\n", 1, "horizon is a sequence, expected a number");
  CheckError("log_period: 0.1\nhorizon:\n", 2, "horizon has no value, expected a number");
  CheckError("initial_state: 0\n", 1, "initial_state is a scalar ('0'), expected a sequence of 18 numbers");
  CheckError("reference: [a, b]\n", 1, "reference is a sequence, expected a string");
  CheckError("funnel:\n  phi: {type: linear}\n", 2, "funnel.phi.type = 'linear' is not a valid type",
             "expected constant, exponential or profile");
  CheckError("- 1\n- 2\n", 1, "the scenario is a sequence, expected a map");
  std::string block = "initial_state:\n  - 0\n  - 0\n  - x\n";
  for (int i = 3; i < 18; ++i) block += "  - 0\n";
  CheckError(block, 4, "initial_state[2] = 'x' is not a number");
}

TEST_CASE("Out-of-range values are reported with their path, value, range and line") {
  CheckError("horizon: 60\n\n\n\n\nactivation:\n  lambda: 1.5\n", 7, "activation.lambda = 1.5 is out of range",
             "expected 0 < lambda < 1");
  CheckError("activation: {lambda: 0}\n", 1, "activation.lambda = 0 is out of range");
  CheckError("activation:\n  dwell_time: 0\n", 2, "activation.dwell_time = 0 is out of range",
             "expected 0 < dwell_time < inf");
  CheckError("funnel:\n  phi:\n    value: -1\n", 3, "funnel.phi.value = -1 is out of range");
  CheckError("funnel:\n  phi:\n    type: exponential\n    r0: 0.05\n", 4, "funnel.phi.r0 = 0.05 is out of range",
             "expected r_inf (0.1) <= r0");
  CheckError("funnel:\n  phi:\n    type: exponential\n    r_inf: 0\n", 4, "funnel.phi.r_inf = 0 is out of range");
  CheckError("funnel:\n  phi:\n    type: exponential\n    c: -0.1\n", 4, "funnel.phi.c = -0.1 is out of range",
             "expected 0 <= c < inf");
  CheckError("policy:\n  period: 0\n", 2, "policy.period = 0 is out of range");
  CheckError("policy:\n  period: .inf\n", 2, "policy.period = inf is out of range");
  CheckError("horizon: -5\n", 1, "horizon = -5 is out of range");
  CheckError(
      "policy:\n  action_lower: [-1, -1, 0.5, -1, -1, -1, -1, -1, -1]\n  action_upper: [1, 1, 0.1, 1, 1, 1, 1, 1, 1]\n",
      2, "policy.action_lower[2] = 0.5 is above policy.action_upper[2] = 0.1");
  CheckError("policy:\n  action_upper: [1, 1, 1, 1, 1, 1, 1, 1, -1]\n", 2, "policy.action_lower[8] = -0.15 is above");
  CheckError("reference: ''\n", 1, "reference is empty");
  CheckError("initial_state: [0, 0, 0, .nan, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n", 1,
             "initial_state[3] = nan is not finite");
  CheckError("integrator:\n  rtol: 0\n", 2, "integrator.rtol = 0 is out of range");
  CheckError("integrator:\n  atol: -1e-8\n", 2, "integrator.atol = -1e-08 is out of range");
  CheckError("integrator:\n  max_step: -1\n", 2, "integrator.max_step = -1 is out of range", "0 <= max_step");
  CheckError("integrator:\n  min_step: -1\n", 2, "integrator.min_step = -1 is out of range", "0 <= min_step");
  CheckError("integrator:\n  min_step: 0.1\n", 2, "integrator.min_step = 0.1 is out of range", "max_step (0.05)");
  CheckError("integrator:\n  fixed_step: 0\n", 2, "integrator.fixed_step = 0 is out of range");
  CheckError("integrator:\n  witness_tolerance: 0\n", 2, "integrator.witness_tolerance = 0 is out of range");
  CheckError("log_period: -0.1\n", 1, "log_period = -0.1 is out of range");
  CheckError("horizon: 60\nplant:\n  link1_mass: 2\n  body_mass: -300\n", 4, "plant.body_mass = -300 is out of range",
             "expected 0 < body_mass < inf");
  CheckError("plant:\n  shoulder: [0.4, .nan, 0.25]\n", 2, "plant.shoulder[1] = nan is not finite");
  CheckError("actuators:\n  input_limit: -2\n", 2, "actuators.input_limit = -2 is out of range");
  CheckError("measurement_noise:\n  y_sigma: -1e-3\n", 2, "measurement_noise.y_sigma = -0.001 is out of range");
  CheckError("measurement_noise:\n  y_dot_sigma: .inf\n", 2, "measurement_noise.y_dot_sigma = inf is out of range");
  CheckError("measurement_noise:\n  period: 0\n", 2, "measurement_noise.period = 0 is out of range");
  CheckError("plant:\n  mass: 3\n", 2, "plant.mass");
}

TEST_CASE("Arrays of the wrong length are reported with their entry count") {
  CheckError("horizon: 1\ninitial_state: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n", 2,
             "initial_state has 17 entries, expected 18");
  CheckError("policy:\n  action_lower: [-1, -1, -1, -1, -1, -1, -1, -1]\n", 2,
             "policy.action_lower has 8 entries, expected 9");
  CheckError("policy:\n  action_upper:\n    - 1\n    - 1\n", 2, "policy.action_upper has 2 entries, expected 9");
}

TEST_CASE("Malformed YAML is reported with its line") {
  CheckError("horizon: 60\nactivation: {lambda: 0.8\nlog_period: 0.1\n", 3, "YAML syntax error");
  CheckError("funnel:\n  enabled: true\n   phi: 3\n", 3, "YAML syntax error");
  CheckError("horizon: 1\n---\nhorizon: 2\n", 3, "2 YAML documents, expected one");
}

TEST_CASE("A bad integrator scheme lists the valid ones") {
  CheckError("integrator:\n  rtol: 1e-6\n  scheme: euler\n", 3, "integrator.scheme = 'euler' is not a valid scheme",
             "cvode-bdf, cvode-adams, arkode-erk, rk4");
}

TEST_CASE("An initial state outside the funnel breaks the theorem's precondition") {
  const std::string arm_error =
      "initial_state: [0, 0, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n";  // theta1(0) = 0.5 rad
  SECTION("|e1(0)| = 8/pi * 0.5") {
    CheckError("horizon: 60\n" + arm_error, 2, "initial_state breaks the funnel precondition: |e1(0)| = 1.27",
               "(needs < 1)");
  }
  SECTION("also with the funnel off") {
    CheckError("funnel: {enabled: false}\n" + arm_error, 2, "initial_state breaks the funnel precondition");
  }
  SECTION("|e2(0)| from the initial velocity") {
    // e1 = 0, e2 = phi * e_dot = 8/pi * 0.45.
    CheckError("initial_state: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.45, 0, 0, 0, 0.07853981633974483, 0]\n", 1,
               "|e2(0)| = 1.14", "(needs < 1)");
  }
  SECTION("a narrow funnel and the default state: the reference's psi1 speed pi/40") {
    // phi(0) = 1/r0 = 20: e2 = 20 * pi/40 = 1.57. No initial_state in the file: the funnel's line.
    CheckError("horizon: 60\nfunnel:\n  phi: {type: exponential, r0: 0.05, r_inf: 0.01}\n", 3, "|e2(0)| = 1.57");
  }
  SECTION("inside the funnel") {
    CHECK_NOTHROW(ParseDockingScenario("initial_state: [0, 0, 0, 0, 0, 0, 0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n"));
  }
  SECTION("a planned reference is checked elsewhere") {
    const DockingScenario s = ParseDockingScenario("reference: plans/ref.csv\n" + arm_error);
    CHECK(s.reference == "plans/ref.csv");
    CHECK(s.initial_state[6] == 0.5);
  }
}

TEST_CASE("ValidateDockingScenario checks a programmatic scenario") {
  DockingScenario s;
  CHECK_NOTHROW(ValidateDockingScenario(s));
  s.lambda = 1.5;
  CHECK_THROWS_AS(ValidateDockingScenario(s), std::invalid_argument);
  CHECK_THROWS_WITH(ValidateDockingScenario(s),
                    "DockingScenario: activation.lambda = 1.5 is out of range, expected 0 < lambda < 1");
  s = DockingScenario();
  s.action_lower[4] = 1.0;
  CHECK_THROWS_WITH(ValidateDockingScenario(s), Contains("policy.action_lower[4] = 1 is above"));
  s = DockingScenario();
  s.initial_state[6] = 0.5;
  CHECK_THROWS_WITH(ValidateDockingScenario(s), Contains("|e1(0)| = 1.27"));
  s = DockingScenario();
  s.integrator.integrator = static_cast<IntegratorScheme>(42);
  CHECK_THROWS_WITH(ValidateDockingScenario(s), Contains("integrator.scheme = 42 is not a valid scheme"));
  s = DockingScenario();
  s.funnel.kind = FunnelSpec::Kind::kExponential;
  s.funnel.r_inf = std::nan("");
  CHECK_THROWS_WITH(ValidateDockingScenario(s), Contains("funnel.phi.r_inf = nan is out of range"));
}

TEST_CASE("A horizon of more policy periods than an episode may last is refused with the key, line and value") {
  CHECK(ParseError("horizon: 1e9\n") ==
        "scenario.yaml:1: horizon = 1e+09 s is 1e+09 policy periods of 1 s, expected at most 1e+07 "
        "(horizon <= 1e+07 s)");
  CHECK(ParseError("horizon: 1e6\n").empty());
}

TEST_CASE("LoadDockingScenario reads a file and names it in messages") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("docking_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "scenario.yaml";

  SECTION("a missing file") {
    const std::string missing = (dir / "no_such_scenario.yaml").string();
    CHECK_THROWS_AS(LoadDockingScenario(missing), std::invalid_argument);
    CHECK_THROWS_WITH(LoadDockingScenario(missing), Contains(missing));
    CHECK_THROWS_WITH(LoadDockingScenario(dir.string()), Contains(dir.string()));
  }
  SECTION("a written scenario") {
    DockingScenario s = OddScenario();
    std::ofstream(file) << DockingScenarioToYaml(s);
    const DockingScenario loaded = LoadDockingScenario(file.string());
    // The relative reference is the file's folder's, made absolute.
    CHECK(loaded.reference == (std::filesystem::absolute(dir) / s.reference).lexically_normal().string());
    s.reference = loaded.reference;
    CheckEqual(loaded, s);
  }
  SECTION("a reference relative to the scenario file, from any working directory; absolute and paper as written") {
    std::filesystem::create_directories(dir / "sub");
    std::ofstream(dir / "sub" / "s.yaml") << "reference: ../plans/ref.yaml\n";
    const auto cwd = std::filesystem::current_path();
    std::filesystem::current_path(dir / "sub");
    const DockingScenario relative = LoadDockingScenario("s.yaml");
    std::filesystem::current_path(cwd);
    CHECK(relative.reference == (std::filesystem::absolute(dir) / "plans" / "ref.yaml").lexically_normal().string());
    std::ofstream(file) << "reference: /elsewhere/ref.yaml\n";
    CHECK(LoadDockingScenario(file.string()).reference == "/elsewhere/ref.yaml");
    std::ofstream(file) << "reference: paper\n";
    CHECK(LoadDockingScenario(file.string()).reference == "paper");
    // A string has no folder: its relative path stays the working directory's.
    CHECK(ParseDockingScenario("reference: plans/ref.yaml\n").reference == "plans/ref.yaml");
  }
  SECTION("an error names the file and line") {
    std::ofstream(file) << "horizon: 60\nactivation:\n  lambda: 2\n";
    CHECK_THROWS_WITH(LoadDockingScenario(file.string()), Catch::StartsWith(file.string() + ":3: activation.lambda"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("The safety filter is chosen in the scenario, and contradictions and bad kinds are refused") {
  const DockingScenario cbf = ParseDockingScenario("safety_filter:\n  kind: cbf\n  k0: 2.5\n  k1: 4\n", "s.yaml");
  CHECK(cbf.safety_filter.kind == "cbf");
  CHECK(ResolveSafetyFilterSettings(cbf.safety_filter).Get("k0") == 2.5);
  CHECK(ResolveSafetyFilterSettings(cbf.safety_filter).Get("k1") == 4.0);
  CHECK(ResolveSafetyFilterSettings(cbf.safety_filter).Get("margin") == ControlBarrierGains().margin);
  const DockingScenario always = ParseDockingScenario("safety_filter: {kind: funnel}\n");
  CHECK(always.safety_filter.kind == "funnel");
  const DockingScenario none = ParseDockingScenario("safety_filter: {kind: none}\n");
  CHECK_FALSE(none.safety_filter.guarded());
  CHECK_FALSE(ParseDockingScenario("funnel: {enabled: false}\nsafety_filter: {kind: none}\n").safety_filter.guarded());
  CHECK_THROWS_WITH(ParseDockingScenario("funnel: {enabled: true}\nsafety_filter: {kind: none}\n", "s.yaml"),
                    Contains("s.yaml:") && Contains("contradicts funnel.enabled = true"));
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  kind: shield\n", "s.yaml"),
                    Contains("s.yaml:2") && Contains("'shield' is not a registered safety filter") &&
                        Contains("dwell_time_funnel, funnel, cbf or none"));
  // A setting out of range, or one the filter does not have, names the key, the line and the range.
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  kind: cbf\n  margin: 1\n", "s.yaml"),
                    Contains("s.yaml:3") && Contains("safety_filter.margin = 1 is out of range, expected 0 <= margin < 1"));
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  kind: cbf\n  k0: 0\n", "s.yaml"),
                    Contains("s.yaml:3") && Contains("expected 0 < k0 < inf"));
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  kind: funnel\n  k0: 1\n", "s.yaml"),
                    Contains("s.yaml:3") && Contains("unknown key 'safety_filter.k0'"));
  DockingScenario bad;
  bad.safety_filter = SafetyFilterChoice("cbf");
  bad.safety_filter.settings["gain"] = 1.0;
  CHECK_THROWS_WITH(ValidateDockingScenario(bad), Contains("safety_filter.gain is not a setting of the safety filter "
                                                           "'cbf', expected k0, k1, margin"));
  bad.safety_filter = SafetyFilterChoice("shield");
  CHECK_THROWS_WITH(ValidateDockingScenario(bad), Contains("'shield' is not a registered safety filter"));
}

TEST_CASE("Scenario files from before the filter registry load with the same meaning") {
  // funnel.enabled was the on/off switch, and a filter's settings sat in a map named
  // after it, written for every kind.
  const DockingScenario off = ParseDockingScenario("funnel: {enabled: false}\nsafety_filter: {kind: cbf}\n");
  CHECK(off.safety_filter.kind == "none");
  const DockingScenario on = ParseDockingScenario("funnel: {enabled: true}\nsafety_filter: {kind: funnel}\n");
  CHECK(on.safety_filter.kind == "funnel");
  const DockingScenario legacy =
      ParseDockingScenario("safety_filter:\n  kind: cbf\n  cbf: {k0: 2.5, k1: 4, margin: 0.1}\n", "s.yaml");
  const SafetyFilterValues v = ResolveSafetyFilterSettings(legacy.safety_filter);
  CHECK(v.Get("k0") == 2.5);
  CHECK(v.Get("k1") == 4.0);
  CHECK(v.Get("margin") == 0.1);
  // The old writer's cbf map beside another kind: read, checked, and unused.
  const DockingScenario dwell =
      ParseDockingScenario("safety_filter:\n  kind: dwell_time_funnel\n  cbf: {k0: 2.5, k1: 4, margin: 0.1}\n");
  CHECK(dwell.safety_filter.kind == "dwell_time_funnel");
  CHECK(dwell.safety_filter.settings.empty());
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  cbf: {k0: -1}\n", "s.yaml"),
                    Contains("s.yaml:2") && Contains("safety_filter.cbf.k0 = -1 is out of range"));
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  kind: cbf\n  k0: 2\n  cbf: {k0: 3}\n", "s.yaml"),
                    Contains("given twice"));
  // What the old writer wrote for the paper's scenario (its first lines, verbatim).
  const DockingScenario written = ParseDockingScenario(
      "funnel:  # funnel controller\n"
      "  enabled: true  # true: funnel-guarded loop; false: pure RL, u = u_RL\n"
      "safety_filter:  # what guards u_RL when funnel.enabled (docs/control.md)\n"
      "  kind: dwell_time_funnel  # dwell_time_funnel (the seed's) | funnel (always on) | cbf | none\n"
      "  cbf:  # exponential CBF\n"
      "    k0: 1  # [1/s^2], > 0\n"
      "    k1: 2  # [1/s], > 0\n"
      "    margin: 0.05  # in [0, 1)\n");
  CheckEqual(written, DockingScenario());
}

TEST_CASE("The settings table of docs/control.md is the scenario field table's rendering, byte for byte") {
  const std::string table = DockingScenarioSettingsTable();
  INFO("docs/control.md's table should read (between the two markers):\n" << table);
  CHECK(test::DocSection("docs/control.md", "<!-- scenario settings: generated by DockingScenarioSettingsTable() -->\n", "<!-- end of the scenario settings -->") == table);
}

TEST_CASE("The field table is the scenario's schema: its keys are the YAML's, its defaults the paper's") {
  const config::FieldTable<DockingScenario>& table = DockingScenarioFields();
  const std::string yaml = DockingScenarioToYaml(OddScenario());
  for (const config::Field<DockingScenario>& field : table) {
    INFO(field.spec.key);
    // Each key's last segment is written once at its depth, with the field's value.
    const std::size_t dots = static_cast<std::size_t>(std::count(field.spec.key.begin(), field.spec.key.end(), '.'));
    const std::string leaf = field.spec.key.substr(field.spec.key.rfind('.') + 1);
    const std::string line = "\n" + std::string(2 * dots, ' ') + leaf + ": " +
                             config::FormatFieldValue(field.spec, field.get(OddScenario())) + "  # ";
    CHECK_THAT(yaml, Contains(line));
    CHECK_FALSE(field.spec.doc.empty());
  }
  CHECK(table.size() == 35);
  // Every field of a read-back scenario equals the written one's, bit for bit.
  CHECK(config::Values(table, ParseDockingScenario(yaml)) == config::Values(table, OddScenario()));
  CHECK(config::Values(table, DockingScenario()) == config::Values(table, ParseDockingScenario("")));
}

}  // namespace
}  // namespace safedock
