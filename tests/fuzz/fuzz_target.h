#pragma once
// What every fuzz target shares: the libFuzzer entry point and the rule that a
// reader may reject an input only with its documented exceptions.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

/// The entry point of one target (libFuzzer's, also called by mutation_driver.cc).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace safedock::fuzz {

/// The input as the text of a file.
inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `read`: std::invalid_argument and std::runtime_error (and what derives from
/// them, e.g. yaml-cpp's exceptions) are a correct rejection of a bad input; any other
/// exception leaves the target, which libFuzzer and the mutation driver report.
template <typename Read>
void ExpectOnlyDocumentedRejections(Read&& read) {
  try {
    read();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

/// Aborts (a finding) with `what` if `ok` is false: a property an accepted input must have.
inline void Require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz target: property violated: %s\n", what);
    std::abort();
  }
}

}  // namespace safedock::fuzz
