// Fuzz target: ParseReferenceFile (a planned reference, `safedock plan`'s REF.yaml,
// a scenario's `reference:`). Checks: a bad file is refused with std::invalid_argument
// or std::runtime_error only; an accepted spline evaluates to finite values at its
// ends and writes a file (ReferenceFileYaml) that reads back to the same file.
#include <cmath>

#include "safedock/common/trajectories/reference_file.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace safedock;
  fuzz::ExpectOnlyDocumentedRejections([&] {
    const auto spline = ParseReferenceFile(fuzz::AsText(data, size), "<fuzz>");
    fuzz::Require(spline != nullptr, "an accepted reference is not null");
    Eigen::VectorXd y(spline->size()), dy(spline->size()), ddy(spline->size());
    for (const double t : {spline->start_time(), spline->end_time()}) {
      spline->Evaluate(t, y, dy, ddy);
      fuzz::Require(y.allFinite(), "an accepted reference is finite at its ends");
    }
    const std::string yaml = ReferenceFileYaml(*spline);
    fuzz::Require(ReferenceFileYaml(*ParseReferenceFile(yaml, "<written>")) == yaml,
                  "ReferenceFileYaml reads back identically");
  });
  return 0;
}
