// Fuzz target: ParseScene (the planning scene of `safedock plan --scene`). Checks: a
// bad scene is refused with std::invalid_argument or std::runtime_error only; an
// accepted one writes YAML (SceneToYaml) that reads back to the same YAML.
#include "safedock/planning/scene.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safedock;
  fuzz::ExpectOnlyDocumentedRejections([&] {
    const std::string yaml = SceneToYaml(ParseScene(fuzz::AsText(data, size), "<fuzz>"));
    fuzz::Require(SceneToYaml(ParseScene(yaml, "<written>")) == yaml, "SceneToYaml reads back identically");
  });
  return 0;
}
