#include "safedock/diagrams/docking/safety_layer_registry.h"

#include <catch2/catch.hpp>
#include <limits>
#include <memory>

#include "examples/user_filter/joint_pd_filter.h"
#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/control/zero_policy.h"

namespace safedock {
namespace {

using Catch::Contains;

constexpr double kInf = std::numeric_limits<double>::infinity();

SafetyFilterSetting Setting(std::string key, double value, double lower, double upper, bool lower_inclusive = true,
                            bool upper_inclusive = false) {
  return {std::move(key), value, lower, upper, lower_inclusive, upper_inclusive, "", "a test setting"};
}

SafetyLayerRegistry::Entry NoOp(std::string name, std::vector<SafetyFilterSetting> settings = {}) {
  return {std::move(name), "test", std::move(settings),
          [](const DockingScenario& s, const SafetyFilterValues&) { return MakeSafetyLayer(s); }};
}

TEST_CASE("The registry holds the paper's filter and the built-in ones, in order, each with its contract") {
  const SafetyLayerRegistry& registry = SafetyLayerRegistry::Global();
  const std::vector<std::string> names = registry.Names();
  REQUIRE(names.size() >= 4);
  CHECK(std::vector<std::string>(names.begin(), names.begin() + 4) ==
        std::vector<std::string>{"dwell_time_funnel", "funnel", "cbf", "none"});
  CHECK(SafetyFilterChoice().kind == "dwell_time_funnel");  // the paper's is the default
  CHECK(DockingScenario().safety_filter.kind == "dwell_time_funnel");
  // The contracts as docs/control.md tables them.
  for (const char* name : {"dwell_time_funnel", "funnel", "cbf", "none"}) {
    DockingScenario s;
    s.safety_filter = SafetyFilterChoice(name);
    const DockingDiagram d = MakeDockingDiagram(s, std::make_shared<ZeroPolicy>(18, 9));
    INFO(name);
    CHECK(d.filter_name() == name);
    const SafetyContract c = d.contract();
    const std::string n = name;
    CHECK(c.guarded == (n != "none"));
    CHECK(c.bounds_e1 == (n != "none"));
    CHECK(c.bounds_e2 == (n == "dwell_time_funnel" || n == "funnel"));
    CHECK(c.singular_at_boundary == c.bounds_e2);
    CHECK((d.monitor == nullptr) == c.bounds_e2);  // a layer without a funnel controller gets the monitor
    CHECK_FALSE(c.assumptions.empty());
    CHECK_FALSE(c.intervention.empty());
  }
  CHECK_THROWS_WITH(registry.Get("shield"),
                    Contains("safety filter 'shield' is not registered, expected dwell_time_funnel, funnel, cbf"));
}

TEST_CASE("Registering a filter refuses bad names, taken names, bad settings and missing factories") {
  SafetyLayerRegistry r;  // a private registry: the global one stays as the process has it
  r.Add(NoOp("mine"));
  CHECK(r.Names() == std::vector<std::string>{"mine"});
  CHECK(r.NamesText() == "mine");
  CHECK_THROWS_WITH(r.Add(NoOp("mine")), Contains("a filter named 'mine' is registered already"));
  CHECK_THROWS_WITH(r.Add(NoOp("My Filter")), Contains("a name is [a-z0-9_]+"));
  CHECK_THROWS_WITH(r.Add(NoOp("")), Contains("a name is [a-z0-9_]+"));
  CHECK_THROWS_WITH(r.Add(NoOp("k", {Setting("kind", 1.0, 0.0, 2.0)})), Contains("setting 'kind' is not a key"));
  CHECK_THROWS_WITH(r.Add(NoOp("k", {Setting("a", 1.0, 0.0, 2.0), Setting("a", 1.0, 0.0, 2.0)})), Contains("'a' given twice"));
  CHECK_THROWS_WITH(r.Add(NoOp("k", {Setting("a", 3.0, 0.0, 2.0, true, true)})),
                    Contains("the default a = 3 is outside its range 0 <= a <= 2"));
  SafetyLayerRegistry::Entry no_factory = NoOp("f");
  no_factory.make = nullptr;
  CHECK_THROWS_WITH(r.Add(no_factory), Contains("has no factory"));
  r.Add(NoOp("other"));
  r.Add(NoOp("third"));
  CHECK(r.NamesText() == "mine, other or third");
}

TEST_CASE("A setting's range is checked at both ends, open or closed") {
  const SafetyFilterSetting open = Setting("k", 1.0, 0.0, kInf, false, false);
  CHECK_FALSE(open.Contains(0.0));
  CHECK(open.Contains(1e-300));
  CHECK(open.Contains(1e300));
  CHECK_FALSE(open.Contains(kInf));
  CHECK_FALSE(open.Contains(std::numeric_limits<double>::quiet_NaN()));
  CHECK(open.RangeText() == "0 < k < inf");
  const SafetyFilterSetting closed = Setting("m", 0.5, 0.0, 1.0, true, true);
  CHECK(closed.Contains(0.0));
  CHECK(closed.Contains(1.0));
  CHECK_FALSE(closed.Contains(std::nextafter(1.0, 2.0)));
  CHECK_FALSE(closed.Contains(-0.0 - 1e-300));
  CHECK(closed.RangeText() == "0 <= m <= 1");
}

TEST_CASE("The CBF's settings reach its filter: a tighter margin keeps the error further inside") {
  DockingScenario s;
  s.log_period = 0.0;
  s.safety_filter = SafetyFilterChoice("cbf");
  auto policy = std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper);
  const double loose = RunDockingEpisode(MakeDockingDiagram(s, policy), 0).max_e1_norm;
  s.safety_filter.settings["margin"] = 0.3;
  const double tight = RunDockingEpisode(MakeDockingDiagram(s, policy), 0).max_e1_norm;
  // The barrier holds |e1| <= 1 - margin up to the integrator's error.
  CHECK(loose <= 1.0 - 0.05 + 1e-3);
  CHECK(tight <= 1.0 - 0.3 + 1e-3);
  CHECK(tight < loose - 0.2);
  s.safety_filter.settings["margin"] = 1.0;
  CHECK_THROWS_WITH(MakeDockingDiagram(s, policy),
                    Contains("safety_filter.margin = 1 is out of range, expected 0 <= margin < 1"));
}

TEST_CASE("A user's filter, registered once, is chosen by name in a scenario file and runs in the loop") {
  example::RegisterJointPdFilter();
  CHECK_THROWS_WITH(example::RegisterJointPdFilter(), Contains("'joint_pd' is registered already"));
  const DockingScenario s =
      ParseDockingScenario("safety_filter:\n  kind: joint_pd\n  kp: 9\n  kd: 6\nlog_period: 0\n", "user.yaml");
  CHECK(s.safety_filter.kind == "joint_pd");
  const SafetyFilterValues v = ResolveSafetyFilterSettings(s.safety_filter);
  CHECK(v.Get("kp") == 9.0);
  CHECK(v.Get("kd") == 6.0);
  auto policy = std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper);
  const DockingDiagram by_name = MakeDockingDiagram(s, policy);
  CHECK(by_name.filter_name() == "joint_pd");
  CHECK(by_name.contract().guarded);
  CHECK_FALSE(by_name.contract().bounds_e1);  // it promises nothing
  // The same filter handed to the loop directly gives the same episode, bit for bit.
  DockingLoopOptions options;
  options.filter = std::make_shared<example::JointPdFilter>(MakeScenarioFunnel(s), 9.0, 6.0);
  const DockingDiagram direct = MakeDockingDiagram(s, policy, options);
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const DockingEpisodeResult a = RunDockingEpisode(by_name, seed), b = RunDockingEpisode(direct, seed);
    CHECK(a.filter == "joint_pd");
    CHECK(a.episode_return == b.episode_return);
    CHECK(a.max_e1_norm == b.max_e1_norm);
    CHECK(a.onsets == b.onsets);
    CHECK(a.intervention_cost == b.intervention_cost);
    CHECK(a.onsets.size() >= 1);
  }
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  kind: joint_pd\n  kp: 0\n", "user.yaml"),
                    Contains("user.yaml:3: safety_filter.kp = 0 is out of range, expected 0 < kp < inf"));
  CHECK_THROWS_WITH(ParseDockingScenario("safety_filter:\n  kind: joint_pd\n  k0: 1\n", "user.yaml"),
                    Contains("user.yaml:3: unknown key 'safety_filter.k0'") && Contains("kp, kd"));
}

}  // namespace
}  // namespace safedock
