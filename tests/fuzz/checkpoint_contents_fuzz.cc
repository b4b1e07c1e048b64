// Fuzz target: what reads a training checkpoint's sections once its checksum holds:
// ReadTrainedDockingPolicy (config, scenario, model, learner: `safedock evaluate
// --policy`) and PpoTrainer::RestoreFromCheckpoint (learner, model, both Adam states:
// `safedock train --resume`). The input is a checkpoint whose trailer ("crc32 ...",
// "end") is replaced by the right one for the mutated body, so mutations get past the
// checksum. Checks: std::runtime_error or std::invalid_argument only.
#include <cstdio>
#include <numeric>

#include "safedock/common/crc32.h"
#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/learning/docking/docking_training_config.h"
#include "safedock/learning/docking/learned_policy.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/ppo_trainer.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

// `bytes` up to its last "crc32 " line (all of it if there is none), with the
// trailer of that body.
std::string WithValidChecksum(const std::string& bytes) {
  const size_t trailer = bytes.rfind("crc32 ");
  const std::string body = bytes.substr(0, trailer == std::string::npos ? bytes.size() : trailer);
  char crc[9];
  std::snprintf(crc, sizeof crc, "%08x", static_cast<unsigned>(safedock::Crc32(body)));
  return body + "crc32 " + crc + "\nend\n";
}

// Restores a trainer of the checkpoint's own configuration (small networks only:
// the seeds' networks are tiny, and a mutated width must not cost seconds).
void RestoreTrainer(const safedock::rl::Checkpoint& checkpoint) {
  using namespace safedock;
  const rl::DockingTrainingConfig config = rl::ParseDockingTrainingConfig(checkpoint.Get("config"), "<config>", "");
  const auto& hidden = config.ppo.model.hidden;
  if (hidden.size() > 4 || std::accumulate(hidden.begin(), hidden.end(), 0L) > 64) return;
  rl::PpoTrainer trainer(config.ppo, DockingDiagram::ObservationSize(config.observation), 9);
  trainer.RestoreFromCheckpoint(checkpoint);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safedock;
  fuzz::ExpectOnlyDocumentedRejections([&] {
    const rl::Checkpoint checkpoint = rl::Checkpoint::Parse(WithValidChecksum(fuzz::AsText(data, size)), "<fuzz>");
    fuzz::ExpectOnlyDocumentedRejections([&] { rl::ReadTrainedDockingPolicy(checkpoint); });
    RestoreTrainer(checkpoint);
  });
  return 0;
}
