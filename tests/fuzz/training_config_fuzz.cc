// Fuzz target: ParseDockingTrainingConfig (the training config of `safedock train
// --config`). Checks: a bad config is refused with std::invalid_argument or
// std::runtime_error only; an accepted one without a scenario file writes YAML
// (DockingTrainingConfigToYaml) that reads back to the same YAML. Relative scenario
// paths resolve under a folder that does not exist.
#include "safedock/learning/docking/docking_training_config.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safedock;
  const std::string base_dir = "/nonexistent-safedock-fuzz";
  fuzz::ExpectOnlyDocumentedRejections([&] {
    const rl::DockingTrainingConfig config = rl::ParseDockingTrainingConfig(fuzz::AsText(data, size), "<fuzz>", base_dir);
    if (!config.scenario_file.empty()) return;
    const std::string yaml = rl::DockingTrainingConfigToYaml(config);
    fuzz::Require(rl::DockingTrainingConfigToYaml(rl::ParseDockingTrainingConfig(yaml, "<written>", base_dir)) == yaml,
                  "DockingTrainingConfigToYaml reads back identically");
  });
  return 0;
}
