// Fuzz target: ParseDockingScenario (the scenario YAML of --config, `safedock config`).
// Checks: a bad scenario is refused with std::invalid_argument/std::runtime_error
// only; an accepted one writes YAML (DockingScenarioToYaml) that reads back to the
// same YAML.
#include "safedock/diagrams/docking/docking_scenario.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safedock;
  fuzz::ExpectOnlyDocumentedRejections([&] {
    const std::string yaml = DockingScenarioToYaml(ParseDockingScenario(fuzz::AsText(data, size), "<fuzz>"));
    fuzz::Require(DockingScenarioToYaml(ParseDockingScenario(yaml, "<written>")) == yaml,
                  "DockingScenarioToYaml reads back identically");
  });
  return 0;
}
