// Fuzz target: Checkpoint::Parse, the container of every checkpoint file (magic,
// version, kind, sections, CRC-32, end). Checks: a bad file is refused with
// std::runtime_error or std::invalid_argument only; the format is exact, so an
// accepted file serializes back to the same bytes. Random bytes mostly fail at the
// checksum: checkpoint_contents_fuzz.cc fuzzes what lies behind it.
#include "safedock/learning/rl/checkpoint.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safedock;
  const std::string bytes = fuzz::AsText(data, size);
  fuzz::ExpectOnlyDocumentedRejections([&] {
    const rl::Checkpoint checkpoint = rl::Checkpoint::Parse(bytes, "<fuzz>");
    fuzz::Require(checkpoint.Serialize() == bytes, "an accepted checkpoint serializes to its own bytes");
  });
  return 0;
}
