// Fuzz target: what reads a training checkpoint's sections once its checksum holds:
// ReadTrainedDockingPolicy (config, scenario, model, learner: `safedock evaluate
// --policy`) and PpoTrainer::RestoreFromCheckpoint (learner, model, both Adam states:
// `safedock train --resume`). The input is a checkpoint whose section lengths and
// trailer ("crc32 ...", "end") the target rewrites to match the mutated body, so
// mutations get past the framing and the checksum. Checks: std::runtime_error or
// std::invalid_argument only.
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "safedock/common/crc32.h"
#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/learning/docking/docking_training_config.h"
#include "safedock/learning/docking/learned_policy.h"
#include "safedock/learning/rl/checkpoint.h"
#include "safedock/learning/rl/ppo_trainer.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

// The lines "section <name> <length>" of `body` with each length set to the bytes up
// to the next such line (or the end), less the payload's closing '\n'.
std::string WithSectionLengths(const std::string& body) {
  std::vector<size_t> headers;
  for (size_t at = 0; (at = body.find("section ", at)) != std::string::npos; at += 8) {
    if (at == 0 || body[at - 1] == '\n') headers.push_back(at);
  }
  std::string out = body.substr(0, headers.empty() ? body.size() : headers.front());
  for (size_t i = 0; i < headers.size(); ++i) {
    const size_t end = i + 1 < headers.size() ? headers[i + 1] : body.size();
    const size_t newline = body.find('\n', headers[i]);
    if (newline == std::string::npos || newline >= end) {
      out += body.substr(headers[i], end - headers[i]);
      continue;
    }
    const std::string line = body.substr(headers[i], newline - headers[i]);
    const size_t name_end = line.find(' ', 8);
    const size_t payload = end - newline - 1;
    out += line.substr(0, name_end) + " " + std::to_string(payload == 0 ? 0 : payload - 1) + "\n";
    out += body.substr(newline + 1, end - newline - 1);
  }
  return out;
}

// `bytes` up to its last "crc32 " line (all of it if there is none), its section
// lengths made right, with the trailer of that body: the semantic readers see
// every mutation that keeps the container's shape.
std::string WithValidFraming(const std::string& bytes) {
  const size_t trailer = bytes.rfind("crc32 ");
  const std::string body = WithSectionLengths(bytes.substr(0, trailer == std::string::npos ? bytes.size() : trailer));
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
    const rl::Checkpoint checkpoint = rl::Checkpoint::Parse(WithValidFraming(fuzz::AsText(data, size)), "<fuzz>");
    fuzz::ExpectOnlyDocumentedRejections([&] { rl::ReadTrainedDockingPolicy(checkpoint); });
    RestoreTrainer(checkpoint);
  });
  return 0;
}
